// The reproduction's figures (python/granmd/plot.py) on a tiny real run: every figure is written
// as a real PNG and PDF; a directory without analysis and a reduction missing a column are
// refused naming the problem and the file. Scripts run with Debian's python3 (GRANMD_PYTHON).
// Each test makes its own tiny run (N = 3000, --threads 1, about a second) in its own temporary
// directory (report_support.hpp).
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "report_support.hpp"

namespace {

namespace fs = std::filesystem;
// from report_support.hpp
using granmd_report::is_png;
using granmd_report::kFigures;
using granmd_report::kPlot;
using granmd_report::kSource;
using granmd_report::python;
using granmd_report::q;
using granmd_report::read;
using granmd_report::Report;
using granmd_report::Result;
using granmd_report::shell;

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

}  // namespace
