// The memory estimate (run/memory_estimate.hpp) against a real engine, and check_memory's
// refusals. The estimate may be high (it budgets for clustering) but must not be far below what
// the engine really holds: estimate / real in [0.7, 1.5].
#include <gtest/gtest.h>
#include <malloc.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>

#include "engine_fixtures.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/neighbor/cell_list.hpp"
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
    if (old_)
      ::setenv(name_, old_->c_str(), 1);
    else
      ::unsetenv(name_);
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
  // The growth is the heap's: the estimate less the program's own resident memory.
  const std::uint64_t estimate =
      estimate_run_bytes(c, n) - static_cast<std::uint64_t>(kProgramBytes);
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

TEST(MemoryEstimate, DiluteGasCountsTheCappedNeighbourCells) {
  // 1000 disks at density 1e-5: L = 1e4, (L / 1.4)^2 = 5.1e7 cells by their side alone; the
  // engine caps the grid at max(64 N, 2^20) = 2^20 cells (1024^2), 8 bytes each, and the
  // placement grid at ~2 N cells.
  Config c = engine_config(1000);
  c.system.number_density = 1e-5;
  validate(c);
  const MemoryEstimate e = estimate_run_memory(c, 1000);
  EXPECT_EQ(e.terms.front().name, "neighbour cells");
  EXPECT_EQ(term(e, "neighbour cells"), 1000u * 8 + 1024u * 1024 * 8);
  EXPECT_LT(term(e, "initial placement grid"), 100000u);
}

// A 3D configuration of n spheres at number density `density` (N / L^3), engine only.
Config engine_config_3d(std::int64_t n, double density) {
  Config c = engine_config(n);
  c.system.dimension = 3;
  c.system.number_density = density;
  validate(c);
  return c;
}

TEST(MemoryEstimate, ThreeDimensionalCellsAreCubic) {
  // 2e5 spheres at n = 0.3: L = (N / n)^(1/3) = 87.36, floor(L / 1.4) = 62 cells per side, 62^3
  // of them (the 2D formula counted 62^2).
  const Config c = engine_config_3d(200000, 0.3);
  const double side = std::floor(c.box_length() / 1.4);
  ASSERT_EQ(side, 62.0);
  EXPECT_EQ(CellList::cells_per_side_for(c.box_length(), 1.4, 200000, 3), 62);
  EXPECT_EQ(term(estimate_run_memory(c, 200000), "neighbour cells"),
            static_cast<std::uint64_t>(200000 * 8 + side * side * side * 8));
}

TEST(MemoryEstimate, ThreeDimensionalListsScaleWithTheNumberDensity) {
  // The listed partners of a sphere are n (4 pi / 3) ((r2 + skin)^3 - r2^3): at fixed N the list
  // doubles with the number density; at fixed density every term is linear in N.
  const MemoryEstimate low = estimate_run_memory(engine_config_3d(100000, 0.15), 100000);
  const MemoryEstimate high = estimate_run_memory(engine_config_3d(100000, 0.30), 100000);
  const double per_pair = 4 * (1.75 + 1.5) + 8;  // outer list entry (with growth) + contact entry
  const double shell = 4.0 / 3.0 * std::numbers::pi * (std::pow(1.4, 3) - std::pow(1.1, 3));
  const double pairs_low = 100000 * 1.6 * 0.15 * shell;
  const double lists_low =
      static_cast<double>(term(low, "outer neighbour list") + term(low, "contact list"));
  const double lists_high =
      static_cast<double>(term(high, "outer neighbour list") + term(high, "contact list"));
  EXPECT_NEAR(lists_high - lists_low, pairs_low * per_pair, 16.0);
  const Config big = engine_config_3d(400000, 0.3);
  const double ratio =
      static_cast<double>(estimate_run_bytes(big, 400000) - kProgramBytes) /
      static_cast<double>(estimate_run_bytes(engine_config_3d(100000, 0.3), 100000) -
                          kProgramBytes);
  EXPECT_NEAR(ratio, 4.0, 0.05);
}

TEST(MemoryEstimate, TwentyMillionSpheresAreNotTwoHundredGigabytes) {
  // The 2D formulas gave 195 GB for 2e7 spheres at n = 0.3 (N / L^2 as the density: 122 for
  // 0.3); per sphere the 3D run holds its state (124 bytes), cells (8 + 8 / 0.3 / 1.4^3 ~ 18),
  // ~3.3 listed partners (4 x 3.25 + 8 bytes each) and the placement: ~0.25 kB, so ~5-6 GB.
  const Config c = engine_config_3d(20000000, 0.3);
  const double gb = static_cast<double>(estimate_run_bytes(c, 20000000)) / 1e9;
  EXPECT_GT(gb, 3.0);
  EXPECT_LT(gb, 12.0);
}

TEST(MemoryEstimate, ADilute3DGasHasACappedGrid) {
  // 5000 spheres at n = 1e-6: L = 1710, (L / 1.4)^3 = 1.8e9 cells (14.6 GB) by their side; the
  // engine's grid is capped at 2^20 cells (101^3 = 1030301 of them), so the run is ~30 MB.
  const Config c = engine_config_3d(5000, 1e-6);
  EXPECT_EQ(CellList::cells_per_side_for(c.box_length(), 1.4, 5000, 3), 101);
  const MemoryEstimate e = estimate_run_memory(c, 5000);
  EXPECT_EQ(term(e, "neighbour cells"), 5000u * 8 + 1030301u * 8);
  EXPECT_LT(e.total, 60000000u);
}

TEST(MemoryEstimate, ThreeDimensionalLatticeIsCubic) {
  // analysis.lattice = 200 in 3D (20000 spheres in L = 200): 8e6 sites (the 2D formula counted
  // 4e4); measured ~90 bytes a site (docs/benchmarks.md).
  Config c = engine_config_3d(20000, 2.5e-3);
  c.analysis.enabled = true;
  c.analysis.lattice = 200;
  c.analysis.cluster_cut = 1.1;
  validate(c);
  const MemoryEstimate e = estimate_run_memory(c, 20000);
  EXPECT_EQ(e.terms.front().name, "analysis lattice");
  EXPECT_GT(term(e, "analysis lattice"), 8e6 * 80);
  EXPECT_LT(term(e, "analysis lattice"), 8e6 * 200);
}

TEST(CellGrid, TheCapBindsOnlyInADiluteGas) {
  // The paper's 2D gas (N = 250000 at sigma = 0.3: L = 912.9, 652 cells a side, 1.7 a disk) and a
  // 3D gas at n = 0.3 keep the grid of their cell side; the cap binds below ~1 / (64 x 1.4^d).
  const double L2 = std::sqrt(250000 / 0.3);
  EXPECT_EQ(CellList::cells_per_side_for(L2, 1.4, 250000, 2),
            static_cast<int>(std::floor(L2 / 1.4)));
  const double L3 = std::cbrt(250000 / 0.3);
  EXPECT_EQ(CellList::cells_per_side_for(L3, 1.4, 250000, 3),
            static_cast<int>(std::floor(L3 / 1.4)));
  // 1e5 disks at sigma = 1e-4: L / 1.4 = 22588 a side, capped at 64 N = 6.4e6 cells: 2529^2.
  const int side = CellList::cells_per_side_for(std::sqrt(1e5 / 1e-4), 1.4, 100000, 2);
  EXPECT_EQ(side, 2529);
  EXPECT_LE(static_cast<double>(side) * side, 6.4e6);
  EXPECT_GT(static_cast<double>(side + 1) * (side + 1), 6.4e6);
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
