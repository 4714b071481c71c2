// granmd.reproduce (python/granmd/reproduce.py) on presets of tiny real runs: a 3D preset gives a
// 3D report, and a rerun skips a finished run, continues an unfinished one from its checkpoint
// (bit for bit) and restarts one without a checkpoint. Scripts run with Debian's python3
// (GRANMD_PYTHON); each test makes its own tiny runs in its own temporary directory.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "report_support.hpp"

namespace {

namespace fs = std::filesystem;
using namespace granmd_report;  // the shell, Python and the Report fixture, from report_support.hpp

// ------------------------------------------------------------------------------------ 3D --
TEST_F(Report, Reproduce3DWritesA3DReport) {
  // A tiny 3D reproduction (3000 spheres at n = 0.45, 1 + 8 tau): every figure that applies is
  // drawn (Figs. 6 and 8 from S/L^3; the vortex figure is not drawn, not measured in 3D, and that
  // is no failure), the report says 3D and expects d + n, and report.json carries the dimension.
  const fs::path config = root / "c3d.toml";
  std::ofstream(config) << R"([system]
dimension = 3
n_particles = 3000
number_density = 0.45
[friction]
mu = 0.1
[initial]
seed = 1
relax_time = 1.0
[run]
duration = 8.0
[output]
thermo_every = 0.1
trajectory_times = [4.0, 8.0]
progress = "never"
[analysis]
enabled = true
cell_side = 2.0
first_time = 1.0
distribution_times = [4.0, 8.0]
)";
  const fs::path preset = root / "tiny3d.toml";
  std::ofstream(preset) << fmt::format(R"(name = "tiny3d"
primary = "n045"
[plot]
times = [4, 8]
[[sets]]
name = "n045"
config = "{}"
seeds = [1]
)",
                                       config.string());
  const fs::path runs = root / "runs";
  const Result r =
      python(kReproduce, fmt::format("{} --runs-dir {} --threads 1 --granmd {} --progress-every 0",
                                     q(preset), q(runs), GRANMD_BINARY));
  ASSERT_EQ(r.rc, 0) << r.output;
  const fs::path out = runs / "tiny3d" / "report";
  EXPECT_EQ(r.output.find("skipped"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("S_over_L2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vortices: not drawn: not measured in 3D: "), std::string::npos)
      << r.output;
  for (const std::string& f : kFigures) {
    const bool drawn = f != "vortices";
    EXPECT_EQ(is_png(read(out / (f + ".png"))), drawn) << f << ".png";
    EXPECT_EQ(fs::exists(out / (f + ".pdf")), drawn) << f << ".pdf";
  }
  const std::string md = read(out / "report.md");
  for (const char* text :
       {"n = 0.45 R1^-3, μ = 0.10 (3D, N = 3000, 1 run)", "lattice 9^3 (box side",
        "rows marked (2D claim)", "| Porod tail S_psi ~ k^-(d+1) = k^-4 in 3D | 4 |",
        "| generalised Porod tail S_u ~ k^-(d+n) = k^-6 in 3D (n = 3) | 6 |",
        "S_psi(kL)/L^3 collapses", "L_psi ~ t^1/3 (2D claim)", "not measured in 3D: vortices are",
        "not drawn, not measured in 3D", "a point per sphere", "](fig6_psi_scaling.png)",
        "](fig8_u_scaling.png)"})
    EXPECT_NE(md.find(text), std::string::npos) << "report.md lacks: " << text;
  for (const char* text :
       {"σ =", "lattice 9^2", "no vortex counts", "of inelastic disks", "](vortices.png)"})
    EXPECT_EQ(md.find(text), std::string::npos) << "report.md says: " << text;
  const std::string js = read(out / "report.json");
  EXPECT_NE(js.find("\"dimension\": 3"), std::string::npos) << js.substr(0, 400);
  const Result c = python(kCheck, fmt::format("{} --min-rows 10", q(out)));
  EXPECT_EQ(c.rc, 0) << c.output;
  const Result edges = python(kSource / "tests" / "report" / "check_figure_edges.py", q(out));
  EXPECT_EQ(edges.rc, 0) << edges.output;
}

// ---------------------------------------------------------------------------- reproduce --
TEST_F(Report, ReproduceSkipsFinishedRestartsUnfinishedAndRerunsUncheckpointed) {
  // a preset of one set with three tiny runs
  const fs::path preset = root / "tiny.toml";
  std::ofstream(preset) << fmt::format(R"(name = "tiny"
primary = "s"
overrides = ["system.n_particles=1500", "initial.relax_time=2", "run.duration=10",
             "output.trajectory_times=[5,10]", "analysis.distribution_times=[5,10]",
             "output.checkpoint_every=2.5", "output.progress=never"]
[plot]
times = [5, 10]
[[sets]]
name = "s"
config = "{}"
seeds = [1, 2, 3]
)",
                                       (kSource / "configs" / "demo.toml").string());
  const fs::path runs = root / "runs";
  const std::string args = fmt::format("{} --runs-dir {} --threads 1 --granmd {} --no-figures",
                                       q(preset), q(runs), GRANMD_BINARY);
  const Result first = python(kReproduce, args + " --progress-every 0.1");
  ASSERT_EQ(first.rc, 0) << first.output;
  // the progress of each run in progress, with its fraction and time (and an ETA once it moved)
  EXPECT_NE(first.output.find("granmd reproduce: [running] s/seed"), std::string::npos)
      << first.output;
  EXPECT_NE(first.output.find("% (t = "), std::string::npos) << first.output;
  EXPECT_NE(first.output.find(" of 10"), std::string::npos) << first.output;
  const fs::path base = runs / "tiny" / "s";
  for (int s = 1; s <= 3; ++s)
    ASSERT_TRUE(fs::exists(base / fmt::format("seed{}", s) / "timing.json"));
  const std::string report_path = (runs / "tiny" / "report" / "report.md").string();
  EXPECT_NE(first.output.find(report_path + "\n"), std::string::npos) << first.output;
  EXPECT_EQ(first.output.substr(first.output.size() - report_path.size() - 1), report_path + "\n");

  const std::string timing1 = read(base / "seed1" / "timing.json");
  const std::string thermo2 = read(base / "seed2" / "thermo.csv");
  const std::string thermo3 = read(base / "seed3" / "thermo.csv");

  // seed 2: killed at t = 5 (a checkpoint there, growing files still .partial, no timing.json)
  const fs::path d2 = base / "seed2";
  {
    const Result r =
        shell(fmt::format("{} run {} --out {} --force --threads 1 --set system.n_particles=1500 "
                          "--set initial.relax_time=2 "
                          "--set run.duration=5 --set 'output.trajectory_times=[5,10]' --set "
                          "'analysis.distribution_times=[5,10]' --set output.checkpoint_every=2.5 "
                          "--set output.progress=never "
                          "--set initial.seed=2",
                          GRANMD_BINARY, q(kSource / "configs" / "demo.toml"), q(d2)));
    ASSERT_EQ(r.rc, 0) << r.output;
    fs::remove(d2 / "timing.json");
    fs::rename(d2 / "thermo.csv", d2 / "thermo.csv.partial");
    fs::rename(d2 / "trajectory.h5", d2 / "trajectory.h5.partial");
    fs::remove(d2 / "summary.json");
  }
  // seed 3: killed before its first checkpoint
  const fs::path d3 = base / "seed3";
  fs::remove(d3 / "checkpoint.h5");
  fs::remove(d3 / "timing.json");
  fs::rename(d3 / "thermo.csv", d3 / "thermo.csv.partial");

  const Result second = python(kReproduce, args);
  ASSERT_EQ(second.rc, 0) << second.output;
  EXPECT_NE(second.output.find("[skip]    s/seed1: finished"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("[restart] s/seed2"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("--restart " + d2.string()), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("[rerun  ] s/seed3"), std::string::npos) << second.output;
  EXPECT_EQ(read(base / "seed1" / "timing.json"), timing1) << "the finished run was run again";
  // the continued run ends where the uninterrupted one did, bit for bit (granmd's restart promise)
  EXPECT_EQ(read(d2 / "thermo.csv"), thermo2);
  EXPECT_TRUE(fs::exists(d2 / "timing.json"));
  EXPECT_EQ(read(d3 / "thermo.csv"), thermo3);
  EXPECT_TRUE(fs::exists(runs / "tiny" / "s" / "ensemble" / "summary.json"));
  EXPECT_EQ(second.output.substr(second.output.size() - report_path.size() - 1),
            report_path + "\n");

  // a third time: everything is finished and nothing runs
  const Result third = python(kReproduce, args);
  ASSERT_EQ(third.rc, 0) << third.output;
  EXPECT_EQ(third.output.find("[restart]"), std::string::npos) << third.output;
  EXPECT_EQ(third.output.find("[missing]"), std::string::npos) << third.output;
  EXPECT_EQ(third.output.find("[rerun"), std::string::npos) << third.output;

  // a preset that no longer matches the runs on disk is refused, naming the key; nothing is touched
  std::string text = read(preset);
  text.replace(text.find("n_particles=1500"), 16, "n_particles=1600");
  std::ofstream(preset) << text;
  const Result changed = python(kReproduce, args);
  EXPECT_EQ(changed.rc, 2) << changed.output;
  EXPECT_NE(changed.output.find("system.n_particles"), std::string::npos) << changed.output;
  EXPECT_EQ(read(base / "seed1" / "timing.json"), timing1);
}

}  // namespace
