#pragma once
// Thermodynamic observables of the gas at the end of a step. Energies are PER PARTICLE
// (divide totals by N); m = 1, so in 2D T = <|v|^2>/2 = kinetic energy per particle, in 3D T =
// (2/3) KE.
//   pressure P = (N T + (1/d) sum_pairs r |F_n|) / L^d   (virial theorem in d dimensions,
//   normal forces); T = <v^2>/d (d = 3: vz included; the thermo columns are those of 2D)
//   kurtosis_vx = <vx^4> / <vx^2>^2   (3 for Maxwell-Boltzmann, 1.5 for equal speeds)
// Units (core/units.hpp, docs/analysis.md "Units"): time in tau = R1 sqrt(m/eps);
// temperature and energies in eps = V0/10; pressure in eps/R1^2; momenta in m R1/tau.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/force/pair_force.hpp"

namespace granmd {

struct Thermo {
  std::int64_t step = 0;
  double time = 0.0;
  double temperature = 0.0;
  double kinetic_energy = 0.0;     // per particle
  double potential_energy = 0.0;   // per particle
  double dissipated_energy = 0.0;  // W per particle, cumulative since the start of the run
  double etotal = 0.0;             // KE + PE per particle (LAMMPS's etotal; falls as W grows)
  double total_energy = 0.0;       // KE + PE + W per particle, the budget: constant up to the
                                   // integrator's error (thermo.csv column energy_budget)
  double dissipated_power = 0.0;   // per particle
  double pressure = 0.0;
  double momentum_x = 0.0, momentum_y = 0.0;  // totals
  std::int64_t contacts = 0;                  // pairs with r < R2
  double kurtosis_vx = 0.0;
};

Thermo measure_thermo(const ParticleState& s, const PairTotals& pairs);

// Column names and values for the thermo CSV, in one place so header and row cannot disagree.
// thermo.csv's columns, in order (docs/file-formats.md, "thermo.csv, column by column").
const std::vector<std::string>& thermo_columns();
std::vector<double> thermo_row(const Thermo& t);

// Thermo columns as an older granmd named them, renamed in place (a checkpoint's arrays
// "<prefix><column>"): "total_energy" (the budget) -> "energy_budget", and "etotal" = KE + PE
// added. Nothing happens to arrays already in the current names.
void upgrade_thermo_arrays(std::map<std::string, std::vector<double>>& arrays,
                           const std::string& prefix);

}  // namespace granmd
