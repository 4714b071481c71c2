#pragma once
// What the soft-contact normal laws share (spring_contact.hpp, hertz_contact.hpp): disks (or
// spheres) of diameter D = potential.r1 that repel only while they overlap, r < D, with a
// stiffness k_n = potential.k_n (units set by each law's power of the overlap). A pair at
// r <= D/2, an overlap beyond a radius, is a broken state, reported like the shell's core
// overlap: the laws model small overlaps.
#include "granmd/model/law_spec.hpp"

namespace granmd {

// potential.k_n, shared by the soft laws (its unit depends on the law's power of the overlap).
inline constexpr ParamSpec kContactStiffness{.section = "potential",
                                             .key = "k_n",
                                             .unit = "eps/R1^2 (spring), eps/R1^(5/2) (hertz)",
                                             .doc = "contact stiffness k_n of the soft laws",
                                             .default_number = 2000.0,
                                             .lower = 0.0,
                                             .lower_inclusive = false};
inline constexpr const ParamSpec* kSoftContactParams[] = {&kContactStiffness};

struct SoftContact {
  double diameter = 1.0;  // D: the contact distance (R1)
  double k_n = 2000.0;    // stiffness

  double cutoff() const { return diameter; }
  double cutoff2() const { return diameter * diameter; }
  double core() const { return 0.5 * diameter; }
};

}  // namespace granmd
