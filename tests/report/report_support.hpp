#pragma once
// Shared by the reproduction's Python-layer tests (test_figures.cpp, test_report.cpp,
// test_reproduce.cpp): a shell that captures output, Debian's python3 (GRANMD_PYTHON) on a
// script or a granmd module, the tiny run's overrides and the figure names, and the Report
// fixture (one class, so gtest sees one test suite across the files): a temporary directory per
// test, kept when it fails, with the tiny run and a summary.json editor.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace granmd_report {

namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string output;  // stdout and stderr
};

inline Result shell(const std::string& cmd) {
  Result r;
  const std::string full = "OMP_NUM_THREADS=1 MPLBACKEND=Agg " + cmd + " 2>&1";
  FILE* p = ::popen(full.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string q(const fs::path& p) { return fmt::format("'{}'", p.string()); }

inline const fs::path kSource = GRANMD_SOURCE_DIR;
inline const fs::path kPackage = kSource / "python" / "granmd";
inline const char* const kPlot = "granmd.plot";
inline const char* const kReproduce = "granmd.reproduce";
inline const fs::path kCheck = kSource / "tests" / "report" / "check_report_numbers.py";

inline Result python(const fs::path& script, const std::string& args) {
  return shell(fmt::format("{} {} {}", GRANMD_PYTHON, q(script), args));
}

// python3 -m granmd.<module> ARGS with the source tree's package
inline Result python(const char* module, const std::string& args) {
  return shell(
      fmt::format("PYTHONPATH={} {} -m {} {}", q(kSource / "python"), GRANMD_PYTHON, module, args));
}

inline std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The tiny run of the figure and report tests: N = 3000 at sigma = 0.30, mu = 0.20, elastic stage
// 3, then t up to 30, trajectory frames at the four plot times.
inline const char* const kRunOverrides =
    "--set system.n_particles=3000 --set initial.relax_time=3 --set run.duration=30 "
    "--set 'output.trajectory_times=[3,10,20,30]' --set 'analysis.distribution_times=[3,10,20,30]' "
    "--set output.checkpoint_every=10 --set output.progress=never";

inline const std::vector<std::string> kFigures = {"fig1_density",     "fig2_velocity_field",
                                                  "fig3_temperature", "fig4_velocity_distribution",
                                                  "fig5_L_psi",       "fig6_psi_scaling",
                                                  "fig7_L_u",         "fig8_u_scaling",
                                                  "energy_budget",    "vortices",
                                                  "clusters"};

class Report : public ::testing::Test {
 protected:
  fs::path root;
  fs::path run_dir;

  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root = fs::temp_directory_path() /
           fmt::format("granmd_report_{}_{}", info->name(), static_cast<long>(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    run_dir = root / "run";
  }
  void TearDown() override {
    if (!HasFailure())
      fs::remove_all(root);
    else
      std::fprintf(stderr, "test files kept in %s\n", root.string().c_str());
  }

  void make_run() {
    const Result r =
        shell(fmt::format("{} run {} --out {} --threads 1 {}", GRANMD_BINARY,
                          q(kSource / "configs" / "demo.toml"), q(run_dir), kRunOverrides));
    ASSERT_EQ(r.rc, 0) << r.output;
    const Result a = shell(fmt::format("{} analyze {}", GRANMD_BINARY, q(run_dir)));
    ASSERT_EQ(a.rc, 0) << a.output;
    ASSERT_TRUE(fs::exists(run_dir / "summary.json"));
  }

  // Sets summary.json values of a directory with Python's json module: {"a.b": value}.
  void edit_summary(const fs::path& dir, const std::string& assignments) {
    const fs::path script = root / "edit.py";
    std::ofstream(script) << "import json, sys\n"
                             "p = sys.argv[1]\n"
                             "s = json.load(open(p))\n"
                             "for path, v in "
                          << assignments
                          << ".items():\n"
                             "    o = s\n"
                             "    keys = path.split('/')\n"
                             "    for k in keys[:-1]:\n"
                             "        o = o[int(k)] if isinstance(o, list) else o[k]\n"
                             "    o[keys[-1]] = v\n"
                             "json.dump(s, open(p, 'w'), indent=1)\n";
    const Result r = python(script, q(dir / "summary.json"));
    ASSERT_EQ(r.rc, 0) << r.output;
  }
};

inline bool is_png(const std::string& bytes) {
  return bytes.size() > 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
}

}  // namespace granmd_report
