#pragma once
// granmd's units: the one statement of them (docs/analysis.md, "Units"). Every unit string the
// analysis writes (the `units` attributes of analysis.h5 and the frame files, the "[unit]" of the
// CSV comment headers) is one of these constants; python/granmd/figures/units.py holds the same
// strings for the figures (tests/analysis/test_units.cpp checks both).
//
// m = 1, R1 = 1, k_B = 1, and the paper's V0 = 10 in the energy unit eps (potential.v0 = 10):
//   lengths in R1; energies and temperatures (T = <v^2>/2, k_B = 1) in eps = V0/10;
//   times in tau = R1 sqrt(m/eps); velocities in R1/tau = sqrt(eps/m).
// The paper's own units sentence, which read literally is off by 10 in T and by sqrt(10) in t,
// is quoted and discussed in docs/analysis.md; tests/report/test_report.cpp keeps it out of the
// sources.
#include <array>
#include <string_view>

namespace granmd::units {

// The sentence that defines the strings below (the `units` attribute of analysis.h5).
inline constexpr const char* kStatement =
    "lengths in R1; energies and temperatures in eps = V0/10 (V0 = 10 eps, k_B = 1, m = 1); "
    "times in tau = R1 sqrt(m/eps); velocities in R1/tau";

inline constexpr const char* kLength = "R1";
inline constexpr const char* kArea = "R1^2";
inline constexpr const char* kAreaDensity = "1/R1^2";  // number per area (vortex densities)
inline constexpr const char* kWavenumber = "1/R1";
inline constexpr const char* kTime = "tau";
inline constexpr const char* kEnergy = "eps";
inline constexpr const char* kTemperature = "eps/k_B";
inline constexpr const char* kVelocity = "R1/tau";
inline constexpr const char* kInverseVelocity = "tau/R1";       // densities of a velocity component
inline constexpr const char* kDimensionless = "1";              // ratios, exponents, counts, flags
inline constexpr const char* kParticles = "particles";          // cluster sizes
inline constexpr const char* kLatticeLength = "lattice units";  // lengths in units of a = L/M
inline constexpr const char* kLatticeSites = "lattice sites";   // S(k) per lattice site

// Every unit string above (not the statement): what a written `units` may be.
inline constexpr std::array<std::string_view, 13> kAll = {
    kLength,    kArea,          kAreaDensity, kWavenumber,      kTime,
    kEnergy,    kTemperature,   kVelocity,    kInverseVelocity, kDimensionless,
    kParticles, kLatticeLength, kLatticeSites};

}  // namespace granmd::units
