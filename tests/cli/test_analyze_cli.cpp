// `granmd analyze` on a real (tiny) run: the post-hoc analysis of the trajectory frames gives
// exactly the in-situ frame tables; broken inputs give a non-zero exit and a message naming the
// file.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli_support.hpp"
#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "tiny_run.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using testing::quoted;

struct Result {
  int rc = -1;
  std::string output;  // stdout and stderr
};

Result run(const std::string& args) {
  const std::string cmd = fmt::format("OMP_NUM_THREADS=1 {} {} 2>&1", GRANMD_BINARY, args);
  Result r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// One tiny run shared by the tests of this file (about a second at one thread).
class AnalyzeCli : public ::testing::Test {
 protected:
  static fs::path root() {
    return fs::temp_directory_path() /
           fmt::format("granmd_analyze_cli_{}", static_cast<long>(::getpid()));
  }
  static fs::path run_dir() { return root() / "run"; }

  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
    std::ofstream(root() / "tiny.toml") << testing::kTinyRunConfig;
    const Result r = run(fmt::format("run {} --out {} --threads 1", quoted(root() / "tiny.toml"),
                                     quoted(run_dir())));
    ASSERT_EQ(r.rc, 0) << r.output;
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root(), ec);
  }
};

bool same_double(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

void expect_same_tables(const analysis::AnalysisFileContent& a,
                        const analysis::AnalysisFileContent& b) {
  ASSERT_EQ(a.tables.size(), b.tables.size()) << a.file << " vs " << b.file;
  EXPECT_EQ(a.attributes, b.attributes);
  for (const analysis::Table& ta : a.tables) {
    const analysis::Table* tb = b.find(ta.name);
    ASSERT_NE(tb, nullptr) << ta.name;
    EXPECT_EQ(ta.definition, tb->definition);
    ASSERT_EQ(ta.columns.size(), tb->columns.size()) << ta.name;
    ASSERT_EQ(ta.scalars.size(), tb->scalars.size()) << ta.name;
    for (const auto& c : ta.columns) {
      const analysis::Column* cb = tb->find_column(c.name);
      ASSERT_NE(cb, nullptr) << ta.name << "/" << c.name;
      EXPECT_EQ(c.units, cb->units);
      ASSERT_EQ(c.values.size(), cb->values.size()) << ta.name << "/" << c.name;
      for (std::size_t i = 0; i < c.values.size(); ++i)
        EXPECT_TRUE(same_double(c.values[i], cb->values[i]))
            << ta.name << "/" << c.name << "[" << i << "]: " << c.values[i] << " vs "
            << cb->values[i];
    }
    for (const auto& s : ta.scalars) {
      const analysis::Scalar* sb = tb->find_scalar(s.name);
      ASSERT_NE(sb, nullptr) << ta.name << "/" << s.name;
      EXPECT_TRUE(same_double(s.value, sb->value))
          << ta.name << "/" << s.name << ": " << s.value << " vs " << sb->value;
    }
  }
}

TEST_F(AnalyzeCli, PostHocFramesEqualTheInSituFramesExactly) {
  const Result r = run("analyze --from-trajectory " + quoted(run_dir()));
  ASSERT_EQ(r.rc, 0) << r.output;
  const fs::path posthoc = run_dir() / "analysis_posthoc";
  const auto files = analysis::list_frame_files(posthoc / "analysis");
  ASSERT_EQ(files.size(), 4u);
  for (const fs::path& f : files) {
    const fs::path insitu = run_dir() / "analysis" / f.filename();
    ASSERT_TRUE(fs::exists(insitu)) << insitu;
    expect_same_tables(analysis::read_hdf5(insitu), analysis::read_hdf5(f));
  }
  EXPECT_TRUE(fs::exists(posthoc / "summary.json"));
  EXPECT_TRUE(fs::exists(posthoc / "analysis.h5"));
  EXPECT_TRUE(fs::exists(posthoc / "curves" / "velocity_000000020000.csv"));  // t = 10
}

TEST_F(AnalyzeCli, PostHocWithAnotherCoarseGraining) {
  // The frame-analysis keys may change only when the frames are analysed again, post hoc.
  const Result refused = run("analyze " + quoted(run_dir()) + " --set analysis.cell_side=14.25");
  EXPECT_EQ(refused.rc, 2) << refused.output;
  EXPECT_NE(refused.output.find("analysis.cell_side"), std::string::npos) << refused.output;
  const fs::path out = root() / "coarser";
  fs::remove_all(out);
  const Result r = run("analyze --from-trajectory " + quoted(run_dir()) + " --out " + quoted(out) +
                       " --set analysis.cell_side=14.25");
  ASSERT_EQ(r.rc, 0) << r.output;
  const auto coarse = analysis::list_frame_files(out / "analysis");
  ASSERT_EQ(coarse.size(), 4u);
  const fs::path fine = run_dir() / "analysis" / coarse.back().filename();
  // twice the box side: about half the lattice sites per side, so about half the shells of C(r)
  const auto n_fine = analysis::read_hdf5(fine).column("psi/correlation", "r").size();
  const auto n_coarse = analysis::read_hdf5(coarse.back()).column("psi/correlation", "r").size();
  EXPECT_LT(n_coarse, n_fine * 3 / 4) << n_coarse << " shells vs " << n_fine;
  EXPECT_GT(n_coarse, n_fine / 4) << n_coarse << " shells vs " << n_fine;
  // and the reduction says which lattice it used
  std::ifstream in(out / "summary.json");
  const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(summary.find("\"cell_side\": 14."), std::string::npos) << summary.substr(0, 600);
}

TEST_F(AnalyzeCli, ReducesTheRunItself) {
  // the run already reduced itself at its end; analyze redoes it from the frame files
  ASSERT_TRUE(fs::exists(run_dir() / "summary.json"));
  const auto before = fs::last_write_time(run_dir() / "summary.json");
  const Result r = run("analyze " + quoted(run_dir()));
  ASSERT_EQ(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find("tau (Haff)"), std::string::npos) << r.output;
  EXPECT_GE(fs::last_write_time(run_dir() / "summary.json"), before);
  const analysis::AnalysisFileContent h5 = analysis::read_hdf5(run_dir() / "analysis.h5");
  const auto& t = h5.column("lengths", "t");
  EXPECT_EQ(t.size(), analysis::list_frame_files(run_dir() / "analysis").size());
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 12.0);
  EXPECT_GT(h5.scalar("fits/haff", "tau"), 0.0);
  // a window changed after the run
  const Result w = run("analyze " + quoted(run_dir()) + " --set analysis.haff_end=3");
  ASSERT_EQ(w.rc, 0) << w.output;
  EXPECT_EQ(analysis::read_hdf5(run_dir() / "analysis.h5").scalar("fits/haff", "t_max"), 3.0);
}

TEST_F(AnalyzeCli, TruncatedTrajectoryAndMissingRunFailNamingTheFile) {
  const fs::path copy = root() / "truncated";
  fs::remove_all(copy);
  fs::create_directories(copy);
  for (const char* f : {"config.toml", "thermo.csv", "trajectory.h5"})
    fs::copy_file(run_dir() / f, copy / f);
  fs::resize_file(copy / "trajectory.h5", fs::file_size(copy / "trajectory.h5") / 2);
  Result r = run("analyze --from-trajectory " + quoted(copy));
  EXPECT_NE(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find((copy / "trajectory.h5").string()), std::string::npos) << r.output;
  // the plain path analyses the trajectory post hoc when there are no frame files: same error
  r = run("analyze " + quoted(copy));
  EXPECT_NE(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find("trajectory.h5"), std::string::npos) << r.output;

  const fs::path missing = root() / "no_such_run";
  r = run("analyze " + quoted(missing));
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.output.find(missing.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("no such file or directory"), std::string::npos) << r.output;
}

TEST_F(AnalyzeCli, EnsembleErrors) {
  // a copy of the run with another mu is a different configuration
  const fs::path other = root() / "other_mu";
  fs::remove_all(other);
  fs::copy(run_dir(), other, fs::copy_options::recursive);
  {
    std::ifstream in(other / "config.toml");
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const auto at = s.find("mu = 0.3");
    ASSERT_NE(at, std::string::npos);
    s.replace(at, 8, "mu = 0.2");
    s.replace(s.find("seed = 7"), 8, "seed = 8");
    std::ofstream(other / "config.toml") << s;
  }
  const fs::path out = root() / "ensemble";
  Result r =
      run(fmt::format("analyze {} {} --out {}", quoted(run_dir()), quoted(other), quoted(out)));
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_NE(r.output.find("friction.mu"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find((other / "config.toml").string()), std::string::npos) << r.output;
  // several runs without --out
  r = run(fmt::format("analyze {} {}", quoted(run_dir()), quoted(other)));
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  // the same run twice
  r = run(fmt::format("analyze {} {} --out {}", quoted(run_dir()), quoted(run_dir()), quoted(out)));
  EXPECT_NE(r.rc, 0);
  EXPECT_NE(r.output.find("initial.seed"), std::string::npos) << r.output;
  // with only the seed changed it is an ensemble
  {
    std::ifstream in(other / "config.toml");
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    s.replace(s.find("mu = 0.2"), 8, "mu = 0.3");
    std::ofstream(other / "config.toml") << s;
  }
  r = run(fmt::format("analyze {} {} --out {}", quoted(run_dir()), quoted(other), quoted(out)));
  EXPECT_EQ(r.rc, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_EQ(*analysis::read_hdf5(out / "analysis.h5").attribute("seeds"), "7,8");
}

}  // namespace
}  // namespace granmd
