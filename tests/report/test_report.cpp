// The reproduction's Python layer (python/granmd/plot.py, python/granmd/reproduce.py) on tiny
// real runs: every figure is written as a real PNG and PDF; the report prints the numbers of
// summary.json (and follows a perturbed summary.json, so it reads rather than recomputes); the
// plotting code contains no fitting or correlation; granmd.reproduce skips a finished run,
// continues an unfinished one from its checkpoint (bit for bit) and restarts one without a
// checkpoint; the table reader gives the same tables from analysis.h5 and from the CSV files.
// Scripts run with Debian's python3 (GRANMD_PYTHON). Each test makes its own tiny run
// (N = 3000 or fewer, --threads 1, about a second) in its own temporary directory. One test scans
// the sources and docs for the paper's literal units, which granmd does not use (docs/analysis.md,
// "Units").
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

namespace {

namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string output;  // stdout and stderr
};

Result shell(const std::string& cmd) {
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

std::string q(const fs::path& p) { return fmt::format("'{}'", p.string()); }

const fs::path kSource = GRANMD_SOURCE_DIR;
const fs::path kPackage = kSource / "python" / "granmd";
const char* const kPlot = "granmd.plot";
const char* const kReproduce = "granmd.reproduce";
const fs::path kCheck = kSource / "tests" / "report" / "check_report_numbers.py";

Result python(const fs::path& script, const std::string& args) {
  return shell(fmt::format("{} {} {}", GRANMD_PYTHON, q(script), args));
}

// python3 -m granmd.<module> ARGS with the source tree's package
Result python(const char* module, const std::string& args) {
  return shell(
      fmt::format("PYTHONPATH={} {} -m {} {}", q(kSource / "python"), GRANMD_PYTHON, module, args));
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The tiny run of the figure and report tests: N = 3000 at sigma = 0.30, mu = 0.20, elastic stage
// 3, then t up to 30, trajectory frames at the four plot times.
const char* const kRunOverrides =
    "--set system.n_particles=3000 --set initial.relax_time=3 --set run.duration=30 "
    "--set 'output.trajectory_times=[3,10,20,30]' --set 'analysis.distribution_times=[3,10,20,30]' "
    "--set output.checkpoint_every=10 --set output.progress=never";

const std::vector<std::string> kFigures = {"fig1_density",     "fig2_velocity_field",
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

bool is_png(const std::string& bytes) {
  return bytes.size() > 8 && std::memcmp(bytes.data(), "\x89PNG\r\n\x1a\n", 8) == 0;
}

// ------------------------------------------------------------------------------ figures --
TEST_F(Report, PlotWritesEveryFigureAsPngAndPdf) {
  make_run();
  const fs::path figs = root / "figs";
  const Result r =
      python(kPlot, fmt::format("{} --out {} --times 3,10,20,30", q(run_dir), q(figs)));
  ASSERT_EQ(r.rc, 0) << r.output;
  for (const std::string& f : kFigures) {
    const std::string png = read(figs / (f + ".png"));
    EXPECT_TRUE(is_png(png)) << f << ".png missing or not a PNG";
    EXPECT_GT(png.size(), 20u * 1024) << f << ".png is suspiciously small";
    const std::string pdf = read(figs / (f + ".pdf"));
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0u) << f << ".pdf missing or not a PDF";
    EXPECT_GT(pdf.size(), 5u * 1024) << f << ".pdf is suspiciously small";
  }
  // readable at a glance: no title or label runs off the figure
  const Result edges = python(kSource / "tests" / "report" / "check_figure_edges.py", q(figs));
  EXPECT_EQ(edges.rc, 0) << edges.output;
  const std::string md = read(figs / "report.md");
  const std::string html = read(figs / "report.html");
  for (const std::string& f : kFigures) {
    EXPECT_NE(md.find("](" + f + ".png)"), std::string::npos) << "report.md does not embed " << f;
    EXPECT_NE(html.find("src=\"" + f + ".png\""), std::string::npos)
        << "report.html does not embed " << f;
  }
  EXPECT_NE(r.output.find("report: "), std::string::npos) << r.output;
}

TEST_F(Report, PlotOfADirectoryWithoutAnalysisNamesTheProblem) {
  fs::create_directories(root / "empty");
  const Result r = python(kPlot, q(root / "empty"));
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_NE(r.output.find("summary.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("granmd analyze"), std::string::npos) << r.output;
}

// A reduction whose tables lack what the report reads (velocity_stats.csv without its kurtosis
// column, and no analysis.h5 to read instead) is an error naming the file and the column, with
// exit status 2: not a Python traceback.
TEST_F(Report, ReportOfAReductionMissingAColumnNamesTheFile) {
  make_run();
  const fs::path broken = root / "broken";
  fs::copy(run_dir, broken, fs::copy_options::recursive);
  fs::remove(broken / "analysis.h5");
  const Result drop = shell(
      fmt::format("{} -c \"import csv,sys; p=sys.argv[1]; rows=list(csv.DictReader(open(p))); "
                  "cols=[c for c in rows[0] if c != 'kurtosis']; "
                  "w=csv.DictWriter(open(p,'w',newline=''), cols, extrasaction='ignore'); "
                  "w.writeheader(); w.writerows(rows)\" {}",
                  GRANMD_PYTHON, q(broken / "velocity_stats.csv")));
  ASSERT_EQ(drop.rc, 0) << drop.output;
  const Result r =
      python(kPlot, fmt::format("{} --out {} --report-only", q(broken), q(root / "broken-report")));
  EXPECT_EQ(r.rc, 2) << r.output;
  EXPECT_NE(r.output.find("velocity_stats"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'kurtosis'"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(root / "broken-report" / "report.md"));
}

// ------------------------------------------------------------------------------ report --
TEST_F(Report, ReportNumbersEqualTheSummary) {
  make_run();
  const fs::path out = root / "report";
  const Result r = python(kPlot, fmt::format("{} --out {} --report-only", q(run_dir), q(out)));
  ASSERT_EQ(r.rc, 0) << r.output;
  const Result c = python(kCheck, fmt::format("{} --min-rows 15", q(out)));
  EXPECT_EQ(c.rc, 0) << c.output;
  // and every claim of the paper has a verdict row
  const std::string md = read(out / "report.md");
  for (const char* claim : {"alpha = 3/2", "alpha = 1", "L_psi ~ t^1/3", "L_u ~ t^1/3", "k^-3",
                            "k^-4", "Maxwell-Boltzmann", "deviations from MB"})
    EXPECT_NE(md.find(claim), std::string::npos) << "no row for " << claim;
  EXPECT_NE(md.find("Haff is t^-2"), std::string::npos) << "the t^-1 slip is not pointed out";
}

TEST_F(Report, ReportFollowsAPerturbedSummary) {
  make_run();
  // a copy of the reduced run with made-up numbers in summary.json only
  const fs::path copy = root / "copy";
  fs::copy(run_dir, copy, fs::copy_options::recursive);
  edit_summary(
      copy,
      "{'growth/psi_0.25/theta': 0.123456, 'growth/psi_0.25/theta_stderr': 0.0101, "
      "'growth/psi_0.25/ok': True, 'growth/psi_0.25/points': 12, 'growth/window': [2.0, 30.0], "
      "'growth/psi_0.25/warning': '', 'haff/tau': 77.7777, 'velocity/at/0/kurtosis': 4.5, "
      "'velocity/at/0/kurtosis_stderr': 0.01, 'porod/u/p': 4.04321, 'porod/u/p_stderr': 0.05, "
      "'porod/u/ok': True, 'porod/u/points': 9, 'porod/u/k_window': [0.1, 0.5], "
      "'run_count': 3}");  // errors from 3 runs decide verdicts (one run's do not)
  const fs::path out = root / "report";
  const Result r = python(kPlot, fmt::format("{} --out {} --report-only", q(copy), q(out)));
  ASSERT_EQ(r.rc, 0) << r.output;
  const std::string md = read(out / "report.md");
  EXPECT_NE(md.find("0.1235 ± 0.01"), std::string::npos) << md;
  EXPECT_NE(md.find("77.7777"), std::string::npos);  // Haff's tau, in the sources table
  EXPECT_NE(md.find("4.043 ± 0.05: **agrees**"), std::string::npos)
      << "the perturbed Porod p should agree";
  // theta = 0.12 +- 0.01 is far from 1/3, but this tiny run never reaches t0: the growth claim
  // is not resolved, whatever the number (the resolution rules come first)
  EXPECT_NE(md.find("0.1235 ± 0.01: **inconclusive**"), std::string::npos);
  EXPECT_NE(md.find("4.5 ± 0.01: **disagrees**"), std::string::npos) << "kurtosis 4.5 is not MB";
  const Result c = python(kCheck, q(out));
  EXPECT_EQ(c.rc, 0) << c.output;
  // the same numbers from one run: nothing is decided, and the reason says what they would give
  edit_summary(copy, "{'run_count': 1}");
  const fs::path out1 = root / "report-one-run";
  ASSERT_EQ(python(kPlot, fmt::format("{} --out {} --report-only", q(copy), q(out1))).rc, 0);
  const std::string md1 = read(out1 / "report.md");
  EXPECT_NE(md1.find("4.043 ± 0.05: **inconclusive**"), std::string::npos) << md1;
  EXPECT_NE(md1.find("would give agrees"), std::string::npos) << md1;
  EXPECT_NE(md1.find("0 of "), std::string::npos) << "the report says what it can decide";
}

TEST_F(Report, EveryVerdictFlips) {
  // tests/report/test_verdicts.py: each claim of the paper, on a synthetic reduction, agrees,
  // then disagrees, then is inconclusive as its numbers (or their errors) are perturbed; the
  // resolution rules and the cross-set claims likewise.
  const Result r = python(kSource / "tests" / "report" / "test_verdicts.py", "");
  EXPECT_EQ(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find("0 failure(s)"), std::string::npos) << r.output;
}

TEST_F(Report, TablesReadTheSameFromAnalysisH5AndCsv) {
  // tests/report/test_tables.py: python/granmd/figures/tables.py, the one reader of the tables,
  // reads every table of the tiny run from analysis.h5 and, on a copy without analysis.h5, from
  // the CSV files (the committed report inputs have no analysis.h5): the same columns, scalars,
  // units, definitions and numbers; a missing table is an error naming the directory and table.
  make_run();
  const Result r = python(kSource / "tests" / "report" / "test_tables.py", q(run_dir));
  EXPECT_EQ(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find("; 0 failure(s)"), std::string::npos) << r.output;
}

TEST_F(Report, PlottingCodeFitsNothing) {
  // The Python layer reads the reduction; fits, FFTs and correlations belong to the C++ analysis.
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(kPackage))
    if (e.path().extension() == ".py") files.push_back(e.path());
  const char* forbidden[] = {"polyfit",    "curve_fit",  "lstsq",     "linregress",
                             "scipy",      "np.fft",     "numpy.fft", "least_squares",
                             "optimize",   "correlate(", "convolve(", "np.polynomial",
                             "statsmodels"};
  int scanned = 0;
  for (const fs::path& f : files) {
    if (!fs::exists(f)) continue;
    ++scanned;
    const std::string text = read(f);
    for (const char* word : forbidden)
      EXPECT_EQ(text.find(word), std::string::npos) << f << " uses " << word;
  }
  EXPECT_GE(scanned, 5);
}

TEST(Units, NoFileStatesThePapersLiteralUnits) {
  // granmd's units are eps = V0/10, eps/k_B and tau = R1 sqrt(m/eps) (src/granmd/analysis/
  // units.hpp, docs/analysis.md "Units"); a temperature "in V0/k_B" or a time "in
  // sqrt(m R1^2/V0)" is off by 10 or sqrt(10). The one paragraph that quotes the paper begins
  // with kQuote and ends at the next blank line; it is skipped, and there must be exactly one.
  // Whitespace is ignored, so "sqrt(m R1^2 / V0)" and a phrase broken over two lines are found.
  const char* const kQuote = "Quoting the paper:";
  const char* const forbidden[] = {"V0/k_B",      "V_0/k_B",     "sqrt(mR1^2/V0)",
                                   "sqrt(m/V0)",  "sqrt(V0/m)",  "sqrt{mR_1^2/V_0}",
                                   "sqrt{m/V_0}", "sqrt{V_0/m}", "[$V_0$]",
                                   "unitsofV0",   "unitofV0"};
  const std::vector<std::string> text_ext = {".cpp",  ".hpp", ".h",  ".py",   ".md",
                                             ".toml", ".txt", ".sh", ".html", ".json"};
  std::vector<fs::path> files = {kSource / "README.md", kSource / "ARCHITECTURE.md"};
  for (const char* dir : {"src", "apps", "python", "docs", "configs"})
    for (const auto& e : fs::recursive_directory_iterator(kSource / dir))
      if (e.is_regular_file() &&
          std::find(text_ext.begin(), text_ext.end(), e.path().extension()) != text_ext.end())
        files.push_back(e.path());
  std::vector<std::string> quotes;
  for (const fs::path& f : files) {
    std::istringstream in(read(f));
    std::string compact;       // the file without whitespace and without the quote
    std::vector<int> line_of;  // the line of each character of compact
    std::string line;
    bool quoting = false;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.find(kQuote) != std::string::npos) {
        quoting = true;
        quotes.push_back(fmt::format("{}:{}", fs::relative(f, kSource).string(), n));
        EXPECT_NE(line.find("V0/k_B"), std::string::npos)
            << "the quote lost its subject: " << quotes.back();
      }
      if (line.find_first_not_of(" \t\r") == std::string::npos) quoting = false;
      if (quoting) continue;
      for (char c : line)
        if (!std::isspace(static_cast<unsigned char>(c))) {
          compact += c;
          line_of.push_back(n);
        }
    }
    for (const char* word : forbidden)
      for (auto at = compact.find(word); at != std::string::npos; at = compact.find(word, at + 1))
        ADD_FAILURE()
            << fs::relative(f, kSource).string() << ":" << line_of[at] << " states the units as "
            << word << " (granmd's are eps/k_B, tau = R1 sqrt(m/eps): docs/analysis.md, \"Units\")";
  }
  EXPECT_GE(files.size(), 100u);  // the scan found the tree
  ASSERT_EQ(quotes.size(), 1u) << "the paper's units are quoted once, in docs/analysis.md";
  EXPECT_EQ(quotes[0].substr(0, quotes[0].find(':')), "docs/analysis.md");
}

TEST_F(Report, GranmdPlotAndReproduceForwardToTheScripts) {
  make_run();
  // granmd plot ARGS = python3 -m granmd.plot ARGS
  const fs::path out = root / "via_cli";
  const Result p =
      shell(fmt::format("{} plot {} --out {} --report-only", GRANMD_BINARY, q(run_dir), q(out)));
  EXPECT_EQ(p.rc, 0) << p.output;
  EXPECT_TRUE(fs::exists(out / "report.md")) << p.output;
  // granmd reproduce ARGS = granmd reproduce --granmd <granmd> ARGS
  // (from a directory holding a folder named like the preset: the name still means the preset)
  fs::create_directories(root / "demo");
  const Result r = shell(fmt::format("cd {} && {} reproduce demo --runs-dir {} --dry-run", q(root),
                                     GRANMD_BINARY, q(root / "runs")));
  EXPECT_EQ(r.rc, 0) << r.output;
  EXPECT_NE(r.output.find("[missing] s030-mu020/seed1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(fs::path(GRANMD_BINARY).filename().string() + " run "), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(root / "runs")) << "a dry run wrote files";
}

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
