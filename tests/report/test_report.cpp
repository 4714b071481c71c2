// The reproduction's report (python/granmd/reproduce.py, tests/report/check_report_numbers.py) on
// tiny real runs: the report prints the numbers of summary.json (and follows a perturbed
// summary.json, so it reads rather than recomputes), every verdict flips, the table reader gives
// the same tables from analysis.h5 and from the CSV files, the plotting code contains no fitting
// or correlation, and `granmd plot` / `granmd reproduce` forward to the scripts. Scripts run
// with Debian's python3 (GRANMD_PYTHON); each test makes its own tiny run (N = 3000 or fewer,
// --threads 1, about a second) in its own temporary directory. One test scans the sources and
// docs for the paper's literal units, which granmd does not use (docs/analysis.md, "Units").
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

}  // namespace
