// The reduction's outputs do not change under refactoring: two tiny runs (seeds 7 and 8, frames
// analysed in situ and post hoc from their trajectories) are reduced as a run, as an ensemble
// and from the trajectory, and every table of analysis.h5 (names, definitions, attributes,
// units, values), every CSV and every summary.json value is compared with the record in
// tests/data/outputs_golden/, written by the same test with GRANMD_UPDATE_GOLDEN=1.
//
// Strings must be equal; numbers equal to a relative 1e-10 (the arithmetic is the same, but
// FFTW picks its SIMD codelets at run time from the CPU, so another machine may differ in the
// last bits of the FFT). A change that moves a number further, drops or renames a column, or
// rewords a definition fails here, naming the file and the entry. Regenerate the record only for
// a deliberate change of results, and say so in the commit. GRANMD_GOLDEN_EXACT=1 asks for equal
// bits (a refactoring on the recording machine). The resolved configuration text is compared
// as the configuration it reads as (compare(), "config_toml").
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"
#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/config/config_io.hpp"
#include "tiny_run.hpp"

namespace granmd {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using testing::read_file;
using testing::run_command;

fs::path golden_dir() { return fs::path(GRANMD_SOURCE_DIR) / "tests" / "data" / "outputs_golden"; }

// GRANMD_GOLDEN_EXACT=1: numbers must be equal bit for bit (on the machine that recorded them).
double tolerance() {
  const char* v = std::getenv("GRANMD_GOLDEN_EXACT");
  return v && std::string(v) == "1" ? 0.0 : 1e-10;
}

bool updating() {
  const char* v = std::getenv("GRANMD_UPDATE_GOLDEN");
  return v && std::string(v) == "1";
}

// Replaces every occurrence of `from` in `s` by `to`.
std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// Values that differ from build to build or from machine to machine, not from the arithmetic.
bool volatile_key(const std::string& key) {
  return key == "granmd_version" || key == "git_revision";
}

// A number as JSON: NaN and infinities as strings (JSON has none).
ordered_json number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

class Normaliser {
 public:
  explicit Normaliser(fs::path root) : root_(root.string()) {}
  std::string text(const std::string& s) const { return replace_all(s, root_, "<root>"); }

  // analysis.h5 as JSON: every table with its definition, attributes, columns and scalars.
  ordered_json hdf5(const fs::path& file) const {
    const analysis::AnalysisFileContent content = analysis::read_hdf5(file);
    ordered_json out = ordered_json::object();
    ordered_json attrs = ordered_json::object();
    for (const auto& [k, v] : content.attributes)
      if (!volatile_key(k)) attrs[k] = text(v);
    out["attributes"] = attrs;
    for (const analysis::Table& t : content.tables) {
      ordered_json tj = ordered_json::object();
      tj["definition"] = text(t.definition);
      ordered_json ta = ordered_json::object();
      for (const auto& [k, v] : t.attributes) ta[k] = text(v);
      tj["attributes"] = ta;
      for (const analysis::Column& c : t.columns) {
        ordered_json values = ordered_json::array();
        for (double v : c.values) values.push_back(number(v));
        tj["columns"][c.name] = {
            {"units", c.units}, {"definition", text(c.definition)}, {"values", values}};
      }
      for (const analysis::Scalar& s : t.scalars)
        tj["scalars"][s.name] = {
            {"units", s.units}, {"definition", text(s.definition)}, {"value", number(s.value)}};
      out["tables"][t.name] = tj;
    }
    return out;
  }

  ordered_json json(const fs::path& file) const {
    ordered_json j = ordered_json::parse(read_file(file));
    strip(j);
    return j;
  }

  void strip(ordered_json& j) const {
    if (j.is_object()) {
      for (auto it = j.begin(); it != j.end();) {
        if (volatile_key(it.key())) {
          it = j.erase(it);
        } else {
          strip(it.value());
          ++it;
        }
      }
    } else if (j.is_array()) {
      for (auto& x : j) strip(x);
    } else if (j.is_string()) {
      j = text(j.get<std::string>());
    }
  }

 private:
  std::string root_;
};

// Compares `got` with `want` (numbers to a relative 1e-10), adding a line per difference.
void compare(const ordered_json& want, const ordered_json& got, const std::string& where,
             std::vector<std::string>& diffs) {
  if (diffs.size() > 40) return;
  if (want.is_number() && got.is_number()) {
    const double a = want.get<double>(), b = got.get<double>();
    if (!(a == b || std::abs(a - b) <= tolerance() * std::max(std::abs(a), std::abs(b))))
      diffs.push_back(fmt::format("{}: {:.17g} recorded, {:.17g} now", where, a, b));
    return;
  }
  // The resolved configuration text (analysis.h5's config_toml) is compared by what it means,
  // not by its bytes: its layout may change with the keys (issue 24 split dissipation.law into
  // two slots), while the configuration read from the recorded text must equal the one of this
  // run, every key and number. Reading the recorded text is also the check that a run
  // directory's config.toml from before such a change still loads.
  if (where.ends_with("/config_toml") && want.is_string() && got.is_string()) {
    if (!(parse_config(want.get<std::string>(), "recorded config_toml") ==
          parse_config(got.get<std::string>(), "config_toml now")))
      diffs.push_back(fmt::format("{}: the recorded configuration differs from this run's\n{}",
                                  where, got.get<std::string>()));
    return;
  }
  if (want.type() != got.type()) {
    diffs.push_back(fmt::format("{}: {} recorded, {} now", where, want.dump().substr(0, 200),
                                got.dump().substr(0, 200)));
    return;
  }
  if (want.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      if (!got.contains(it.key())) {
        diffs.push_back(fmt::format("{}/{}: recorded, missing now", where, it.key()));
        continue;
      }
      compare(it.value(), got.at(it.key()), where + "/" + it.key(), diffs);
    }
    for (auto it = got.begin(); it != got.end(); ++it)
      if (!want.contains(it.key()))
        diffs.push_back(fmt::format("{}/{}: new, not recorded", where, it.key()));
    // key order is part of the output (summary.json, table order)
    std::vector<std::string> a, b;
    for (auto it = want.begin(); it != want.end(); ++it) a.push_back(it.key());
    for (auto it = got.begin(); it != got.end(); ++it) b.push_back(it.key());
    if (diffs.empty() && a != b) diffs.push_back(where + ": the keys are in another order");
    return;
  }
  if (want.is_array()) {
    if (want.size() != got.size()) {
      diffs.push_back(
          fmt::format("{}: {} entries recorded, {} now", where, want.size(), got.size()));
      return;
    }
    for (std::size_t i = 0; i < want.size(); ++i)
      compare(want[i], got[i], fmt::format("{}[{}]", where, i), diffs);
    return;
  }
  if (want != got)
    diffs.push_back(fmt::format("{}: {} recorded, {} now", where, want.dump().substr(0, 300),
                                got.dump().substr(0, 300)));
}

// CSV text, compared line by line; numbers in data rows to a relative 1e-10.
ordered_json csv_lines(const std::string& text) {
  ordered_json lines = ordered_json::array();
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') {
      lines.push_back(line);
      continue;
    }
    ordered_json row = ordered_json::array();
    std::stringstream fields(line);
    std::string f;
    while (std::getline(fields, f, ',')) {
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      if (!f.empty() && end && *end == '\0' && f != "nan" && f != "inf" && f != "-inf")
        row.push_back(v);
      else
        row.push_back(f);
    }
    lines.push_back(row);
  }
  return lines;
}

// The outputs of one reduction directory as JSON.
ordered_json outputs_of(const fs::path& dir, const Normaliser& n) {
  ordered_json out = ordered_json::object();
  out["analysis.h5"] = n.hdf5(dir / "analysis.h5");
  out["summary.json"] = n.json(dir / "summary.json");
  std::vector<fs::path> csvs;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".csv" && e.path().filename() != "thermo.csv" &&
        e.path().parent_path().filename() != "analysis")
      csvs.push_back(e.path());
  std::sort(csvs.begin(), csvs.end());
  for (const fs::path& f : csvs) {
    out["csv"][fs::relative(f, dir).string()] = csv_lines(n.text(read_file(f)));
    const fs::path meta = analysis::csv_metadata_path(f);
    if (fs::exists(meta)) out["csv_metadata"][fs::relative(meta, dir).string()] = n.json(meta);
  }
  return out;
}

class OutputsUnchanged : public ::testing::Test {
 protected:
  static fs::path root() {
    return fs::temp_directory_path() /
           fmt::format("granmd_golden_{}", static_cast<long>(::getpid()));
  }
  static void granmd(const std::string& args) {
    const auto r = run_command(fmt::format("OMP_NUM_THREADS=1 {} {}", GRANMD_BINARY, args));
    ASSERT_EQ(r.exit_code, 0) << args << "\n" << r.output;
  }
  static void SetUpTestSuite() {
    fs::remove_all(root());
    fs::create_directories(root());
    std::ofstream(root() / "tiny.toml") << testing::kTinyRunConfig;
    for (int seed : {7, 8})
      granmd(fmt::format("run '{}' --out '{}' --threads 1 --set initial.seed={}",
                         (root() / "tiny.toml").string(),
                         (root() / fmt::format("seed{}", seed)).string(), seed));
    granmd(fmt::format("analyze '{}' '{}' --out '{}'", (root() / "seed7").string(),
                       (root() / "seed8").string(), (root() / "ensemble").string()));
    granmd(fmt::format("analyze --from-trajectory '{}' --set analysis.cell_side=2.5",
                       (root() / "seed7").string()));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(root(), ec);
  }

  static void check(const std::string& name, const fs::path& dir) {
    const Normaliser n(root());
    const ordered_json now = outputs_of(dir, n);
    const fs::path file = golden_dir() / (name + ".json");
    if (updating()) {
      fs::create_directories(golden_dir());
      std::ofstream(file) << now.dump(1) << "\n";
      GTEST_SKIP() << "recorded " << file;
    }
    ASSERT_TRUE(fs::exists(file)) << file << " missing (record it with GRANMD_UPDATE_GOLDEN=1)";
    const ordered_json want = ordered_json::parse(read_file(file));
    std::vector<std::string> diffs;
    compare(want, now, name, diffs);
    std::string all;
    for (const auto& d : diffs) all += d + "\n";
    EXPECT_TRUE(diffs.empty()) << diffs.size() << " differences from " << file << ":\n" << all;
  }
};

TEST_F(OutputsUnchanged, OneRun) { check("run", root() / "seed7"); }
TEST_F(OutputsUnchanged, Ensemble) { check("ensemble", root() / "ensemble"); }
TEST_F(OutputsUnchanged, PostHocOnAnotherLattice) {
  check("posthoc", root() / "seed7" / "analysis_posthoc");
}

}  // namespace
}  // namespace granmd
