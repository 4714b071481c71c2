#include "granmd/observe/thermo.hpp"

#include "granmd/core/reduce.hpp"

namespace granmd {

Thermo measure_thermo(const ParticleState& s, const PairTotals& pairs) {
  const std::size_t n = s.size();
  const auto sums = deterministic_sum<5>(n, [&](std::size_t i, std::array<double, 5>& a) {
    const double vx2 = s.vx[i] * s.vx[i];
    a[0] += vx2 + s.vy[i] * s.vy[i];
    a[1] += s.vx[i];
    a[2] += s.vy[i];
    a[3] += vx2;
    a[4] += vx2 * vx2;
  });
  const double inv_n = 1.0 / static_cast<double>(n);
  Thermo t;
  t.step = s.step;
  t.time = s.time;
  if (s.dimension == 3) {
    // The z part of |v|^2 summed on its own (the 2D sums above are unchanged).
    const auto z = deterministic_sum<1>(
        n, [&](std::size_t i, std::array<double, 1>& a) { a[0] += s.vz[i] * s.vz[i]; });
    t.kinetic_energy = 0.5 * (sums[0] + z[0]) * inv_n;
    t.temperature = t.kinetic_energy * (2.0 / 3.0);  // <v^2>/d with d = 3, m = 1
  } else {
    t.kinetic_energy = 0.5 * sums[0] * inv_n;
    t.temperature = t.kinetic_energy;  // <v^2>/d with d = 2, m = 1
  }
  t.potential_energy = pairs.potential_energy * inv_n;
  t.dissipated_energy = s.dissipated * inv_n;
  t.etotal = t.kinetic_energy + t.potential_energy;
  t.total_energy = t.kinetic_energy + t.potential_energy + t.dissipated_energy;
  t.dissipated_power = pairs.dissipated_power * inv_n;
  // Virial pressure P = (N T + (1/d) sum_pairs r F_n) / L^d.
  const double inv_d = s.dimension == 3 ? 1.0 / 3.0 : 0.5;
  t.pressure =
      (static_cast<double>(n) * t.temperature + inv_d * pairs.virial) / s.box.measure(s.dimension);
  t.momentum_x = sums[1];
  t.momentum_y = sums[2];
  t.contacts = pairs.contacts;
  const double m2 = sums[3] * inv_n;
  t.kurtosis_vx = m2 > 0.0 ? (sums[4] * inv_n) / (m2 * m2) : 0.0;
  return t;
}

const std::vector<std::string>& thermo_columns() {
  static const std::vector<std::string> columns = {"step",
                                                   "time",
                                                   "temperature",
                                                   "kinetic_energy",
                                                   "potential_energy",
                                                   "etotal",
                                                   "dissipated_energy",
                                                   "energy_budget",
                                                   "dissipated_power",
                                                   "pressure",
                                                   "momentum_x",
                                                   "momentum_y",
                                                   "contacts",
                                                   "kurtosis_vx"};
  return columns;
}

std::vector<double> thermo_row(const Thermo& t) {
  return {static_cast<double>(t.step),
          t.time,
          t.temperature,
          t.kinetic_energy,
          t.potential_energy,
          t.etotal,
          t.dissipated_energy,
          t.total_energy,
          t.dissipated_power,
          t.pressure,
          t.momentum_x,
          t.momentum_y,
          static_cast<double>(t.contacts),
          t.kurtosis_vx};
}

void upgrade_thermo_arrays(std::map<std::string, std::vector<double>>& arrays,
                           const std::string& prefix) {
  // granmd <= 0.1 wrote the budget as "total_energy" and had no KE + PE column
  const auto old = arrays.find(prefix + "total_energy");
  if (old == arrays.end() || arrays.count(prefix + "energy_budget")) return;
  arrays[prefix + "energy_budget"] = old->second;
  arrays.erase(prefix + "total_energy");
  const auto ke = arrays.find(prefix + "kinetic_energy"),
             pe = arrays.find(prefix + "potential_energy");
  if (ke == arrays.end() || pe == arrays.end() || ke->second.size() != pe->second.size()) return;
  std::vector<double> etotal(ke->second.size());
  for (std::size_t r = 0; r < etotal.size(); ++r) etotal[r] = ke->second[r] + pe->second[r];
  arrays[prefix + "etotal"] = std::move(etotal);
}

}  // namespace granmd
