// The memory estimate (run/memory_estimate.hpp) against a real engine, and check_memory's
// refusals. The estimate may be high (it budgets for clustering) but must not be far below what
// the engine really holds: estimate / real in [0.7, 1.5].
#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include "engine_fixtures.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/run/memory_estimate.hpp"

namespace granmd {
namespace {

// Sets an environment variable for the scope of a test, restoring it afterwards.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value, 1);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// A run of n disks at density 0.3 whose memory is the engine's: no analysis, no frames, a short
// thermo log.
Config engine_config(std::int64_t n) {
  Config c = default_config();
  c.system.n_particles = n;
  c.analysis.enabled = false;
  c.run.duration = 1.0;
  c.initial.relax_time = 0.0;
  validate(c);
  return c;
}

std::uint64_t term(const MemoryEstimate& e, const std::string& name) {
  for (const MemoryTerm& t : e.terms)
    if (t.name == name) return t.bytes;
  ADD_FAILURE() << "no term '" << name << "'";
  return 0;
}

template <class V>
double capacity_bytes(const V& v) {
  return static_cast<double>(v.capacity() * sizeof(typename V::value_type));
}

// Resident memory of this process, bytes (/proc/self/statm, second field, in pages).
double resident_bytes() {
  std::ifstream in("/proc/self/statm");
  double size = 0, resident = 0;
  in >> size >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE));
}

// The terms that the engine's public structures show, against the vectors' capacities, N = 20000.
TEST(MemoryEstimate, MatchesTheCapacitiesOfStateAndLists) {
  const std::int64_t n = 20000;
  const Config c = engine_config(n);
  Simulation sim(testing::gas(n, 0.3, 1), testing::setup_with(0.1, 5e-4, "cap", 2000));
  sim.advance(50);
  const ParticleState& s = sim.state();
  double state = 0;
  for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.fx, &s.fy}) state += capacity_bytes(*v);
  state += capacity_bytes(s.id) + capacity_bytes(s.image_x) + capacity_bytes(s.image_y);
  state += 16.0 * n;  // the Simulation's crossing reference positions (private: x and y, double)
  const NeighborList& outer = sim.neighbor_list();
  double lists = capacity_bytes(outer.offset) + capacity_bytes(outer.neighbors);
  for (const auto& b : outer.scratch) lists += capacity_bytes(b);
  const ContactList& inner = sim.contact_list();
  for (std::size_t b = 0; b < inner.blocks(); ++b)
    lists += capacity_bytes(inner.i[b]) + capacity_bytes(inner.j[b]);

  const MemoryEstimate e = estimate_run_memory(c, n);
  // The state term includes the sort's temporary array (one double per particle).
  const double est_state = static_cast<double>(term(e, "particle state"));
  EXPECT_NEAR(est_state, state + 8.0 * n, 1.0);
  const double est_lists =
      static_cast<double>(term(e, "outer neighbour list") + term(e, "contact list"));
  EXPECT_GE(est_lists, 0.7 * lists) << "real " << lists << " bytes";
  EXPECT_LE(est_lists, 1.5 * lists) << "real " << lists << " bytes";
}

// The whole estimate against the growth of the resident memory for building the state and the
// engine and running it (N = 200000, ~35 MB, far above the noise of the allocator).
TEST(MemoryEstimate, MatchesTheResidentMemoryOfAnEngine) {
  const std::int64_t n = 200000;
  const Config c = engine_config(n);
  const std::uint64_t estimate = estimate_run_bytes(c, n);
  malloc_trim(0);  // free heap pages of earlier tests go back, so they are not reused unseen
  const double before = resident_bytes();
  double grown = 0;
  {
    Simulation sim(testing::gas(n, 0.3, 2), testing::setup_with(0.1, 5e-4, "cap", 2000));
    sim.advance(50);
    grown = resident_bytes() - before;
  }
  ASSERT_GT(grown, 0);
  const double ratio = static_cast<double>(estimate) / grown;
  EXPECT_GE(ratio, 0.7) << "estimate " << estimate << " bytes, resident growth " << grown;
  EXPECT_LE(ratio, 1.5) << "estimate " << estimate << " bytes, resident growth " << grown;
}

TEST(MemoryEstimate, DiluteGasCountsTheNeighbourCells) {
  // 1000 disks at density 1e-5: L = 1e4, (L / 1.4)^2 = 5.1e7 cells of 8 bytes, no longer the
  // placement's 8.3e7 cells of side r2 (those would be 2 GB of vectors).
  Config c = engine_config(1000);
  c.system.number_density = 1e-5;
  validate(c);
  const MemoryEstimate e = estimate_run_memory(c, 1000);
  EXPECT_EQ(e.terms.front().name, "neighbour cells");
  EXPECT_GT(term(e, "neighbour cells"), 4e8);
  EXPECT_LT(term(e, "initial placement grid"), 100000u);
}

TEST(CheckMemory, RefusesTwoHundredMillionDisksInOneGigabyte) {
  const ScopedEnv limit("GRANMD_MEMORY_LIMIT_BYTES", "1e9");
  EXPECT_EQ(available_memory_bytes(), 1000000000u);
  Config c = default_config();
  c.system.n_particles = 200000000;
  validate(c);
  try {
    check_memory(c, c.system.n_particles);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    for (const char* part : {"system.n_particles", "200000000", "1 GB", "GB of memory",
                             "particle state", "GRANMD_MEMORY_LIMIT_BYTES"})
      EXPECT_NE(m.find(part), std::string::npos) << "'" << part << "' not in: " << m;
  }
}

TEST(CheckMemory, AcceptsTheDemo) {
  const ScopedEnv limit("GRANMD_MEMORY_LIMIT_BYTES", "1e9");
  const Config c = load_config(std::string(GRANMD_SOURCE_DIR) + "/configs/demo.toml");
  EXPECT_NO_THROW(check_memory(c, c.system.n_particles));
  EXPECT_LT(estimate_run_bytes(c, c.system.n_particles), 100000000u);  // N = 1e4: a few MB
}

TEST(CheckMemory, NamesTheLatticeWhenItDominates) {
  const ScopedEnv limit("GRANMD_MEMORY_LIMIT_BYTES", "1e8");
  Config c = default_config();
  c.system.n_particles = 1000000;
  c.analysis.cell_side = 1.01;  // M = 1808: 3.3e6 sites for 1e6 disks
  validate(c);
  try {
    check_memory(c, c.system.n_particles);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("analysis.cell_side"), std::string::npos) << m;
    EXPECT_NE(m.find("analysis lattice"), std::string::npos) << m;
  }
}

TEST(CheckMemory, NamesThermoEveryForAnEndlessLog) {
  const ScopedEnv limit("GRANMD_MEMORY_LIMIT_BYTES", "1e9");
  Config c = default_config();
  c.output.thermo_every = c.integrator.dt;
  c.run.duration = 1e5;  // 2e8 rows
  validate(c);
  EXPECT_THROW(
      {
        try {
          check_memory(c, c.system.n_particles);
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("output.thermo_every"), std::string::npos)
              << e.what();
          throw;
        }
      },
      InputError);
}

TEST(CheckMemory, ABadLimitVariableIsAnInputError) {
  const ScopedEnv limit("GRANMD_MEMORY_LIMIT_BYTES", "lots");
  EXPECT_THROW((void)available_memory_bytes(), InputError);
}

TEST(AvailableMemory, ReadsTheMachine) {
  ::unsetenv("GRANMD_MEMORY_LIMIT_BYTES");
  const std::uint64_t bytes = available_memory_bytes();
  EXPECT_GT(bytes, 1000000u);  // this test itself runs in more than 1 MB
}

}  // namespace
}  // namespace granmd
