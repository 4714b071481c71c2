#pragma once
// Shared helpers of the io tests: a scratch directory per test, Python (h5py) fixtures, bitwise
// comparisons and InputError expectations.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "granmd/core/error.hpp"
#include "granmd/core/particle_state.hpp"

namespace granmd::test {

namespace fs = std::filesystem;

// A fresh directory per test (tests may run in parallel processes), removed afterwards.
class IoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("granmd-io-" + std::to_string(::getpid()) + "-" +
                                        info->test_suite_name() + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ignored;
    fs::remove_all(dir_, ignored);
  }

  fs::path file(const std::string& name) const { return dir_ / name; }

  // Names of the entries of the scratch directory, sorted.
  std::vector<std::string> listing() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) names.push_back(entry.path().filename());
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A text fixture's lines, and LAMMPS data-file sections parsed by hand (independently of the
// readers under test).
inline std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> lines;
  std::istringstream in(read_text(p));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The numbers after the id on an atom's line ("id v1 v2 ..."), and the id.
inline std::vector<double> numbers_after_id(const std::string& line, long& id) {
  std::istringstream words(line);
  words >> id;
  std::vector<double> values;
  for (double v; words >> v;) values.push_back(v);
  return values;
}

// The rows of a data file's section ("Atoms", "Velocities"): id -> the numbers after the id.
inline std::map<long, std::vector<double>> section_rows(const std::vector<std::string>& lines,
                                                        const std::string& name) {
  std::map<long, std::vector<double>> rows;
  std::size_t i = 0;
  while (i < lines.size() && lines[i].rfind(name, 0) != 0) ++i;
  for (++i; i < lines.size(); ++i) {
    if (lines[i].empty()) {
      if (!rows.empty()) break;
      continue;
    }
    long id = 0;
    std::vector<double> values = numbers_after_id(lines[i], id);
    rows[id] = std::move(values);
  }
  return rows;
}

// The line number (1-based) of the first line starting with `prefix`.
inline std::size_t line_of(const std::vector<std::string>& lines, const std::string& prefix) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(prefix, 0) == 0) return i + 1;
  ADD_FAILURE() << "no line starts with " << prefix;
  return 0;
}

// Frame k of the LAMMPS fixture tests/data/lammps/gas2d.dump (144 atoms, "id type x y z vx vy
// vz") parsed by hand, independently of the dump reader: id -> (x, y, vx, vy).
inline std::map<long, std::vector<double>> lammps_fixture_frame(std::size_t k) {
  std::istringstream in(read_text(fs::path(GRANMD_SOURCE_DIR) / "tests/data/lammps/gas2d.dump"));
  std::map<long, std::vector<double>> rows;
  std::size_t frame = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ITEM: ATOMS", 0) != 0) continue;
    for (int a = 0; a < 144 && std::getline(in, line); ++a) {
      if (frame != k) continue;
      std::istringstream w(line);
      long id, type;
      double x, y, z, vx, vy, vz;
      w >> id >> type >> x >> y >> z >> vx >> vy >> vz;
      rows[id] = {x, y, vx, vy};
    }
    ++frame;
  }
  return rows;
}

inline void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

struct PythonResult {
  int status = -1;
  std::string output;  // stdout and stderr
};

// Runs a Python script with GRANMD_PYTHON (Debian's python3 with h5py and numpy). A missing
// Python or h5py is a test failure, never a skip: the fixtures are part of what is tested.
inline PythonResult run_python(const fs::path& dir, const std::string& script,
                               const std::vector<std::string>& args, const std::string& env = "") {
  PythonResult result;
  if (!fs::exists(GRANMD_PYTHON)) {
    result.output = std::string(GRANMD_PYTHON) + " not found: the io tests need Python 3 with h5py";
    return result;
  }
  const fs::path script_path = dir / "fixture.py";
  const fs::path output_path = dir / "fixture.out";
  write_bytes(script_path, script);
  auto quote = [](const std::string& s) {
    std::string quoted(1, '\'');
    quoted.append(s).push_back('\'');
    return quoted;
  };
  std::string command = env;
  for (const std::string& word : {std::string(GRANMD_PYTHON), script_path.string()})
    command.append(" ").append(quote(word));
  for (const auto& a : args) command.append(" ").append(quote(a));
  command.append(" > ").append(quote(output_path.string())).append(" 2>&1");
  const int raw = std::system(command.c_str());
  result.status = (raw != -1 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  result.output = read_text(output_path);
  std::error_code ignored;
  fs::remove(script_path, ignored);
  fs::remove(output_path, ignored);
  return result;
}

#define EXPECT_PYTHON_OK(result) \
  EXPECT_EQ((result).status, 0) << "python fixture failed:\n" << (result).output

// Expects `f` to throw InputError whose message contains every one of `parts`.
inline void expect_input_error(const std::function<void()>& f,
                               const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no InputError was thrown";
  } catch (const InputError& e) {
    const std::string message = e.what();
    for (const auto& p : parts)
      EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
  }
}

inline std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x); }

inline void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b,
                             const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(bits(a[i]), bits(b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
}

// A state of n particles in a box of side `length`, stored in a shuffled memory order, with
// values that exercise the representation (not physics).
inline ParticleState shuffled_state(std::size_t n, double length, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  ParticleState s;
  s.box = Box(length);
  s.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.id[i] = static_cast<std::int64_t>(i);
    s.x[i] = length * unit(rng);
    s.y[i] = length * unit(rng);
    s.vx[i] = normal(rng);
    s.vy[i] = normal(rng);
    s.fx[i] = normal(rng);
    s.fy[i] = normal(rng);
    // Image counts of both signs, a few large ones (a long run's fast particles).
    s.image_x[i] = static_cast<std::int32_t>(i % 7) - 3;
    s.image_y[i] =
        i % 11 == 0 ? -2000000000 + static_cast<std::int32_t>(i) : static_cast<std::int32_t>(i % 5);
  }
  std::shuffle(s.id.begin(), s.id.end(), rng);
  return s;
}

// The state's arrays in id order.
struct IdOrdered {
  std::vector<double> x, y, vx, vy;
  std::vector<std::int32_t> image_x, image_y;
};
inline IdOrdered id_ordered(const ParticleState& s) {
  IdOrdered o;
  o.image_x.assign(s.size(), 0);
  o.image_y.assign(s.size(), 0);
  o.x.resize(s.size());
  o.y.resize(s.size());
  o.vx.resize(s.size());
  o.vy.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = static_cast<std::size_t>(s.id[i]);
    o.x[k] = s.x[i];
    o.y[k] = s.y[i];
    o.vx[k] = s.vx[i];
    o.vy[k] = s.vy[i];
    if (s.has_images()) {
      o.image_x[k] = s.image_x[i];
      o.image_y[k] = s.image_y[i];
    }
  }
  return o;
}

}  // namespace granmd::test
