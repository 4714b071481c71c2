// One statement of the units (core/units.hpp, docs/analysis.md "Units"): every unit string a
// reduction writes (the `units` attributes of analysis.h5 and of the frame files, the "[unit]"
// of every CSV comment header) is one of the granmd::units constants, the quantities that carry
// a dimension carry the right one (t in tau, T in eps/k_B, v in R1/tau), and the figures'
// python/granmd/figures/units.py holds the same strings. The reduction runs on a small synthetic
// run directory (config.toml, a Haff thermo.csv, frame files of random gases).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "granmd/analysis/analysis_file.hpp"
#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/units.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {

namespace fs = std::filesystem;

bool is_unit(const std::string& u) {
  return std::find(units::kAll.begin(), units::kAll.end(), u) != units::kAll.end();
}

// A run directory with everything a reduction reads: T(t) = 0.5 / (1 + t/20)^2 in thermo.csv and
// frame files of random gases at the analysis times 0, 1, 3.16, 5 (a distribution time) and 10.
Config write_small_run(const fs::path& dir) {
  fs::create_directories(dir / "analysis");
  const Config c =
      parse_config("", "units-test",
                   {"system.n_particles=1500", "system.box_length=128", "initial.relax_time=1.0",
                    "run.duration=10", "analysis.lattice=32", "analysis.times_per_decade=2",
                    "analysis.first_time=1.0", "analysis.distribution_times=[5.0]"});
  std::ofstream(dir / "config.toml") << to_toml(c);
  std::ofstream thermo(dir / "thermo.csv");
  thermo << "step,time,temperature,kinetic_energy,potential_energy,total_energy,dissipated_energy,"
            "dissipated_power,pressure,momentum_x,momentum_y,contacts,kurtosis_vx\n";
  const auto T_of = [](double t) { return 0.5 / ((1 + t / 20.0) * (1 + t / 20.0)); };
  for (int i = -2; i <= 20; ++i) {
    const std::int64_t step = std::llround(i * 0.5 / c.integrator.dt);
    const double t = static_cast<double>(step) * c.integrator.dt;
    const double T = T_of(std::max(t, 0.0));
    thermo << fmt::format("{},{},{},{},0,{},0,0,0,0,0,0,3\n", step, t, T, T, T);
  }
  const FrameAnalysis fa(frame_analysis_params(c));
  const double times[] = {0.0, 1.0, std::sqrt(10.0), 5.0, 10.0};
  for (std::size_t i = 0; i < std::size(times); ++i) {
    const std::int64_t step = std::llround(times[i] / c.integrator.dt);
    const double t = static_cast<double>(step) * c.integrator.dt;
    const auto g = testing::random_gas(1500, 128.0, 40 + i, T_of(t));
    write_frame_file(frame_file_path(dir / "analysis", step),
                     fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, 128.0, 32, t), step);
  }
  return c;
}

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              fmt::format("granmd_units_{}_{}", name, static_cast<long>(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// "table/name" -> unit, for every column and scalar of an HDF5 file (with its units read).
std::map<std::string, std::string> units_of(const AnalysisFileContent& f) {
  std::map<std::string, std::string> out;
  for (const Table& t : f.tables) {
    for (const Column& c : t.columns) out[t.name + "/" + c.name] = c.units;
    for (const Scalar& s : t.scalars) out[t.name + "/" + s.name] = s.units;
  }
  return out;
}

// name -> unit of the "# column NAME [UNIT]: ..." and "# scalar NAME = VALUE [UNIT]: ..." lines.
// The units of a CSV's columns and scalars, from its <name>.csv-metadata.json.
std::map<std::string, std::string> csv_units(const fs::path& file) {
  std::map<std::string, std::string> out;
  std::ifstream in(csv_metadata_path(file));
  if (!in) return out;
  const auto meta = nlohmann::json::parse(in);
  for (const char* part : {"columns", "scalars"})
    for (const auto& e : meta.at(part))
      out[e.at("name").get<std::string>()] = e.at("units").get<std::string>();
  return out;
}

TEST(Units, EveryUnitOfAReductionIsAGranmdUnit) {
  TempDir tmp("reduction");
  write_small_run(tmp.path());
  (void)reduce_run_directory(tmp.path());

  // analysis.h5: every dataset's units, and the root's statement
  const AnalysisFileContent h5 = read_hdf5(tmp.path() / "analysis.h5");
  ASSERT_NE(h5.attribute("units"), nullptr);
  EXPECT_EQ(*h5.attribute("units"), units::kStatement);
  const auto h5_units = units_of(h5);
  std::set<std::string> seen;
  for (const auto& [name, u] : h5_units) {
    EXPECT_TRUE(is_unit(u)) << "analysis.h5 " << name << " has units '" << u << "'";
    seen.insert(u);
  }
  // the quantities with a dimension have the right one (a mix-up of allowed strings would pass
  // the loop above)
  const std::map<std::string, const char*> expected = {
      {"temperature/t", units::kTime},
      {"temperature/T", units::kTemperature},
      {"temperature/T0", units::kTemperature},
      {"temperature/tau", units::kTime},
      {"fits/haff/tau", units::kTime},
      {"fits/haff/T0", units::kTemperature},
      {"fits/haff/t_min", units::kTime},
      {"fits/crossover/t_alpha_max", units::kTime},
      {"lengths/t", units::kTime},
      {"lengths/L_psi_0.25", units::kLength},
      {"lengths/vortex_density", units::kAreaDensity},
      {"velocity_stats/T", units::kTemperature},
      {"porod/k_min_psi", units::kWavenumber},
      {"cluster_sizes/size", units::kParticles}};
  for (const auto& [name, u] : expected) {
    ASSERT_TRUE(h5_units.contains(name)) << name;
    EXPECT_EQ(h5_units.at(name), u) << name;
  }
  // per-time curves: frames/<step>/velocity has v in R1/tau and f_v in tau/R1
  int velocity_tables = 0;
  for (const auto& [name, u] : h5_units) {
    if (name.ends_with("/velocity/v")) {
      ++velocity_tables;
      EXPECT_EQ(u, units::kVelocity) << name;
    }
    if (name.ends_with("/velocity/f_v")) { EXPECT_EQ(u, units::kInverseVelocity) << name; }
    if (name.ends_with("/velocity/time")) { EXPECT_EQ(u, units::kTime) << name; }
  }
  EXPECT_GE(velocity_tables, 2);
  // every kind of quantity appeared, so the checks above covered them all
  for (const char* u :
       {units::kLength, units::kAreaDensity, units::kWavenumber, units::kTime, units::kTemperature,
        units::kVelocity, units::kInverseVelocity, units::kDimensionless, units::kParticles,
        units::kLatticeLength, units::kLatticeSites})
    EXPECT_TRUE(seen.contains(u)) << "no dataset in " << u;

  // every CSV the reduction wrote, curves/ included, against its HDF5 table
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(tmp.path())) {
    if (e.path().extension() != ".csv" || e.path().filename() == "thermo.csv") continue;
    ++files;
    const auto u = csv_units(e.path());
    EXPECT_FALSE(u.empty()) << e.path() << " has no [unit]";
    for (const auto& [name, unit] : u)
      EXPECT_TRUE(is_unit(unit)) << e.path() << " " << name << " [" << unit << "]";
  }
  EXPECT_GE(files, 9);
  const auto tcsv = csv_units(tmp.path() / "temperature.csv");
  EXPECT_EQ(tcsv.at("t"), units::kTime);
  EXPECT_EQ(tcsv.at("T"), units::kTemperature);
  EXPECT_EQ(tcsv.at("tau"), units::kTime);

  // the frame files the reduction read: units of every dataset, the statement at the root
  int frames = 0;
  for (const auto& e : fs::directory_iterator(tmp.path() / "analysis")) {
    const AnalysisFileContent f = read_hdf5(e.path());
    ++frames;
    ASSERT_NE(f.attribute("units"), nullptr) << e.path();
    EXPECT_EQ(*f.attribute("units"), units::kStatement);
    const auto fu = units_of(f);
    for (const auto& [name, u] : fu)
      EXPECT_TRUE(is_unit(u)) << e.path() << " " << name << " has '" << u << "'";
    EXPECT_EQ(fu.at("frame/time"), units::kTime);
    EXPECT_EQ(fu.at("velocity/stats/T"), units::kTemperature);
    EXPECT_EQ(fu.at("velocity/histogram/v"), units::kVelocity);
    EXPECT_EQ(fu.at("psi/correlation/L_0.25"), units::kLength);
  }
  EXPECT_EQ(frames, 5);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// NAME = "..." or NAME = ("..." "...") at the start of a line of a Python file: the string.
std::map<std::string, std::string> python_strings(const std::string& text) {
  std::map<std::string, std::string> out;
  const std::regex assignment(R"re((?:^|\n)([A-Z_]+) = (\((?:\s*"[^"\n]*")+\s*\)|"[^"\n]*"))re");
  const std::regex piece(R"re("([^"\n]*)")re");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), assignment);
       it != std::sregex_iterator(); ++it) {
    const std::string value = (*it)[2];
    std::string s;
    for (auto p = std::sregex_iterator(value.begin(), value.end(), piece);
         p != std::sregex_iterator(); ++p)
      s += (*p)[1];
    out[(*it)[1]] = s;
  }
  return out;
}

TEST(Units, TheFiguresUseTheSameStrings) {
  // The figures label axes with python/granmd/figures/units.py where a file carries no unit; a
  // string changed on one side only would make the figures and the files disagree.
  const auto py = python_strings(
      read_text(fs::path(GRANMD_SOURCE_DIR) / "python" / "granmd" / "figures" / "units.py"));
  const std::map<std::string, const char*> names = {{"STATEMENT", units::kStatement},
                                                    {"LENGTH", units::kLength},
                                                    {"AREA", units::kArea},
                                                    {"AREA_DENSITY", units::kAreaDensity},
                                                    {"WAVENUMBER", units::kWavenumber},
                                                    {"TIME", units::kTime},
                                                    {"ENERGY", units::kEnergy},
                                                    {"TEMPERATURE", units::kTemperature},
                                                    {"VELOCITY", units::kVelocity},
                                                    {"INVERSE_VELOCITY", units::kInverseVelocity},
                                                    {"DIMENSIONLESS", units::kDimensionless},
                                                    {"PARTICLES", units::kParticles},
                                                    {"LATTICE_LENGTH", units::kLatticeLength},
                                                    {"LATTICE_SITES", units::kLatticeSites}};
  EXPECT_EQ(names.size(), units::kAll.size() + 1) << "a constant of units.hpp is not compared";
  for (const auto& [name, value] : names) {
    ASSERT_TRUE(py.contains(name)) << "units.py has no " << name;
    EXPECT_EQ(py.at(name), value) << name;
  }
}

}  // namespace
}  // namespace granmd::analysis
