#pragma once
// Synthetic run directories for the run and ensemble reduction tests: config.toml, a thermo.csv
// with an exact Haff curve, and frame files made by FrameAnalysis on random gases, some with
// manufactured C(r) and S(k) of known lengths and Porod exponents; and a reader of summary.json
// members by path.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/analysis/observables.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/config/config_io.hpp"
#include "helpers.hpp"

namespace granmd::analysis::testing {

namespace fs = std::filesystem;

struct SyntheticRun {
  std::uint64_t seed = 1;
  double mu = 0.1;
  double duration = 100.0;
  double T0 = 0.5, tau = 20.0;
  double T_scale = 1.0;  // T(t) = T_scale * T0 / (1 + t/tau)^2
  int M = 64;            // lattice (analysis.lattice)
  double box = 128.0;    // L, a = L / M
  std::size_t particles = 1500;
  int times_per_decade = 10;
  // manufactured correlations: C/C(0) = 1 - n / (2 ell), ell = ell0 t^theta lattice units
  // (L_0.25 = 1.5 ell a exactly, also for averages of such lines), S = A k^-p; 0 keeps
  // FrameAnalysis's own C and S
  double psi_ell0 = 0.0, psi_theta = 1.0 / 3.0, u_ell0 = 0.0, u_theta = 0.25;
  double C0 = 0.9;
  std::vector<std::string> extra_config;  // "section.key=value" overrides
};

inline Config synthetic_config(const SyntheticRun& s) {
  std::vector<std::string> o = {
      fmt::format("system.n_particles={}", s.particles),
      fmt::format("system.box_length={}", s.box),
      fmt::format("friction.mu={}", s.mu),
      fmt::format("initial.seed={}", s.seed),
      "initial.relax_time=1.0",
      fmt::format("run.duration={}", s.duration),
      fmt::format("analysis.lattice={}", s.M),
      fmt::format("analysis.times_per_decade={}", s.times_per_decade),
      "analysis.first_time=1.0",
      "analysis.distribution_times=[50.0]",
  };
  for (const auto& e : s.extra_config) o.push_back(e);
  return parse_config("", "synthetic", o);
}

// The analysis times of a configuration (same rule as the in-situ observer), as steps.
inline std::vector<std::int64_t> steps_of(const Config& c) {
  std::vector<double> times = {0.0};
  for (int k = 0;; ++k) {
    const double t = c.analysis.first_time *
                     std::pow(10.0, static_cast<double>(k) / c.analysis.times_per_decade);
    if (t > c.run.duration * (1 + 1e-12)) break;
    times.push_back(t);
  }
  for (double t : c.analysis.distribution_times)
    if (t <= c.run.duration) times.push_back(t);
  times.push_back(c.run.duration);
  std::vector<std::int64_t> steps;
  for (double t : times) steps.push_back(std::llround(t / c.integrator.dt));
  std::sort(steps.begin(), steps.end());
  steps.erase(std::unique(steps.begin(), steps.end()), steps.end());
  return steps;
}

inline double haff(const SyntheticRun& s, double t) {
  return s.T_scale * s.T0 / ((1 + t / s.tau) * (1 + t / s.tau));
}

inline void write_thermo(const fs::path& dir, const SyntheticRun& s, const Config& c) {
  std::ofstream out(dir / "thermo.csv");
  out << "step,time,temperature,kinetic_energy,potential_energy,total_energy,dissipated_energy,"
         "dissipated_power,pressure,momentum_x,momentum_y,contacts,kurtosis_vx\n";
  const double dt = c.integrator.dt;
  for (int i = -2; i <= static_cast<int>(std::lround(s.duration / 0.5)); ++i) {
    const std::int64_t step = std::llround(i * 0.5 / dt);
    const double t = static_cast<double>(step) * dt;
    const double T = i < 0 ? s.T_scale * s.T0 : haff(s, t);
    out << fmt::format("{},{},{},{},0,{},0,0,0,0,0,0,{}\n", step, t, T, T, T, 3.0 - 0.001 * i);
  }
}

inline void manufacture(CorrelationResult<2>& c, double ell, double C0, double p) {
  for (std::size_t n = 0; n < c.c_raw.size(); ++n) {
    const double g = 1.0 - static_cast<double>(n) / (2 * ell);  // linear: interpolation exact
    c.c[n] = g;
    c.c_raw[n] = C0 * g;
  }
  c.c0 = C0;
  c.lengths = correlation_lengths(c.c, c.lattice.cell_side());
  for (std::size_t i = 0; i < c.k.size(); ++i) c.s[i] = 50.0 * std::pow(c.k[i], -p);
}

// Writes a run directory: config.toml, thermo.csv, analysis/frame_<step>.h5.
inline Config write_run(const fs::path& dir, const SyntheticRun& s) {
  fs::create_directories(dir / "analysis");
  const Config c = synthetic_config(s);
  { std::ofstream(dir / "config.toml") << to_toml(c); }
  write_thermo(dir, s, c);
  const FrameAnalysis fa(frame_analysis_params(c));
  const std::vector<std::int64_t> steps = steps_of(c);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double t = static_cast<double>(steps[i]) * c.integrator.dt;
    const auto g = testing::random_gas(s.particles, s.box, s.seed * 1000 + i, haff(s, t));
    FrameResult<2> r = fa.compute<2>({g.x, g.y}, {g.vx, g.vy}, s.box, c.analysis.lattice, t);
    if (s.psi_ell0 > 0 && t > 0)
      manufacture(r.psi, s.psi_ell0 * std::pow(t, s.psi_theta), s.C0, 3.0);
    if (s.u_ell0 > 0 && t > 0) manufacture(r.u, s.u_ell0 * std::pow(t, s.u_theta), s.C0, 4.0);
    write_frame_file(frame_file_path(dir / "analysis", steps[i]), r, steps[i]);
  }
  return c;
}

inline const Json& member(const Json& j, const std::string& path) {
  const Json* p = &j;
  std::size_t start = 0;
  while (true) {
    const auto dot = path.find('/', start);
    const std::string key =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!p->is_object() || !p->contains(key)) throw std::runtime_error("summary has no " + path);
    p = &p->at(key);
    if (dot == std::string::npos) return *p;
    start = dot + 1;
  }
}
inline double number(const Json& j, const std::string& path) {
  const Json& v = member(j, path);
  return v.is_null() ? std::nan("") : v.get<double>();
}

}  // namespace granmd::analysis::testing
