#pragma once
// The one pair loop: a normal law + a dissipation law (model/pair_law.hpp), accumulated per
// particle over the contact list (the inner, i-grouped, j-sorted level of the two-level Verlet
// list, neighbor/contact_list.hpp), block by block: deterministic for any thread count.
//
// For each contact (core < r < cutoff of the normal law) of particle i with j, with the pair's
// geometry d = r_i - r_j, r = |d|, n = d/r and g = v_i - v_j (the velocities held in the state:
// the half-step velocities inside a velocity-Verlet step):
//   F_i += F_normal(d, r) + F_dissipative(d, r, g)
// and per pair (counted half from each side):
//   potential energy V(r), dissipated power -F_dissipative . g, virial r F_n (the normal law's
//   force along n: the conservative part only, as the thermo pressure defines it), contacts.
// Totals are reduced over fixed blocks of particles in a fixed order, so they are bit-for-bit
// independent of the thread count too. The laws are template parameters, chosen once outside
// the loop (force/force_field.hpp), so each pair of laws has its own loop with the evaluators
// inlined; the paper's (ShellPotential + a friction law) compiles to the loop it always had.
//
// A pair at r <= core (the shell's hard core R1; half the contact distance for the soft laws)
// or a non-finite distance is a broken state: the loop records the first such pair (lowest i)
// and the caller stops the run with it.
//
// Dissipated work. The force F(t+dt) computed here acts in two half kicks: the closing one of
// this step (v_half -> v_full = v_half + F dt/2) and the opening one of the next
// (v_full -> v_half' = v_full + F dt/2). The kinetic energy a half kick gives a particle is
// exactly F . (v_before + v_after)/2 dt/2; the dissipative part of it (friction or damping),
// summed over particles and negated, is the energy the scheme really dissipates in that half kick:
//   closing_work = -dt/2 sum_i F_d,i . (v_half + v_full)/2,
//   opening_work = -dt/2 sum_i F_d,i . (v_full + v_half')/2.
// Accumulating these (run/simulation.cpp) makes KE + PE + W conserved up to the conservative
// integrator's own O(dt^2) error, whatever the dissipation law. Only particles with a
// dissipative force enter the sum; they are collected per block in the workspace. The
// velocities v_full, v_half' are computed with the kicks' own expression (detail::kicked,
// integrate/velocity_verlet.hpp), so they are the bits the kicks will produce.
//
// The loop is a template on the dimension D (2 or 3) as well: the z terms are compiled in for
// D = 3 only, so the 2D loop is the one it always was.
//
// The loop is written once, for one block of particles (pair_forces_block); the whole-state
// pass (compute_pair_forces) and the pass interleaved with the drift
// (run/interleaved_step.hpp) both call it and reduce the block totals in block order.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "granmd/core/reduce.hpp"
#include "granmd/integrate/velocity_verlet.hpp"
#include "granmd/model/pair_law.hpp"
#include "granmd/model/shell_potential.hpp"
#include "granmd/model/solid_friction.hpp"
#include "granmd/neighbor/contact_list.hpp"

namespace granmd {

// Lines of memory to request while the pair loop computes (a line per listed pair), so
// the memory system keeps streaming during the arithmetic: the interleaved step asks for the
// block it drifts next (run/interleaved_step.hpp). Prefetches change no value.
struct PrefetchStream {
  static constexpr std::size_t kLine = 8;         // doubles per 64-byte line
  const double* written[2] = {nullptr, nullptr};  // arrays the next pass writes ...
  const double* read[2] = {nullptr, nullptr};     // ... and only reads
  std::size_t next = 0, end = 0;                  // the range still to ask for, in elements

  void step() {
    if (next >= end) return;
    __builtin_prefetch(written[0] + next, 1);
    __builtin_prefetch(written[1] + next, 1);
    __builtin_prefetch(read[0] + next, 0);
    __builtin_prefetch(read[1] + next, 0);
    next += kLine;
  }
  void finish() {
    while (next < end) step();
  }
};

struct PairTotals {
  double potential_energy = 0.0;  // sum over pairs of V(r)
  double dissipated_power = 0.0;  // sum over pairs of the dissipation law's power -F_d . g
  double closing_work = 0.0;      // dissipated work of the closing half kick (see above)
  double opening_work = 0.0;      // dissipated work of the next opening half kick
  double virial = 0.0;            // sum over pairs of r F_n (for the pressure)
  std::int64_t contacts = 0;      // pairs within the normal law's cutoff (R2 for the shell)
  double max_force2 = 0.0;        // largest |F_i|^2: bounds the next drift's speed (simulation.cpp)
  // First broken pair, if any (bad_i < 0: none).
  std::int64_t bad_i = -1, bad_j = -1;
  double bad_r = 0.0;
};

// Scratch reused from step to step: per-block totals, the particles that felt a dissipative
// force (friction or damping: `dissipative`), and the particles that felt any force.
//
// Why `forced`: in this dilute gas ~5% of the disks are in contact; all others have F = 0
// exactly. Keeping the forces of those few per block lets the interleaved step kick only
// them, from a short contiguous list (v + F dt/2 = v for the rest), and leave the state's
// dense F arrays alone: those would cost a scattered line of F per kicked disk. The dense
// arrays are brought up to date (materialize_forces) when something reads them; a pass that
// writes them zeroes only the entries the last dense write set (`dense_set`), not the array.
template <int D>
struct PairWorkspace {
  struct Dissipative {
    std::int32_t i;
    Vec<D> f;      // dissipative force on i
    Vec<D> total;  // the whole force on i
  };
  std::vector<PairTotals> blocks;
  std::vector<std::vector<Dissipative>> dissipative;  // per block: dissipative forces
  // Per block, ascending i: the non-zero forces of the last pass (every other force of the
  // block is exactly 0).
  std::vector<std::vector<SparseForce<D>>> forced;
  // Per block, ascending: the particles whose entry in the state's fx, fy may be non-zero
  // (those the last dense write set).
  std::vector<std::vector<std::int32_t>> dense_set;
  // `forced` and `dense_set` name the particles in their current memory order (false after a
  // sort or a restart: the next pass zeroes whole blocks and kicks every disk).
  bool forced_valid = false;
  // The state's fx, fy hold the forces of `forced` (false after a pass that wrote only the lists).
  bool dense_current = true;

  void prepare(std::size_t n_blocks) {
    blocks.assign(n_blocks, PairTotals{});
    dissipative.resize(n_blocks);
    if (forced.size() != n_blocks) {
      forced.assign(n_blocks, {});
      dense_set.assign(n_blocks, {});
      forced_valid = false;
    }
  }
};

// Forces on the particles of contact block b, with the block's totals: the non-zero ones into
// `forced` (refilled; the state's fx, fy are not written, see store_dense_block). Reads
// positions and velocities of the block and of its partners (ContactList::j_min .. j_max).
// `ahead` (optional) advances one line per listed pair.
template <int D, class Normal, class Dissipation>
PairTotals pair_forces_block(std::size_t b, const ParticleState& s, const ContactList& contacts,
                             const Normal& normal, const Dissipation& dissipation, double dt,
                             std::vector<typename PairWorkspace<D>::Dissipative>& dissipative,
                             std::vector<SparseForce<D>>& forced, PrefetchStream* ahead = nullptr) {
  const double core = normal.core();
  const double cut2 = normal.cutoff2();
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  [[maybe_unused]] const double* __restrict z = s.z.data();
  [[maybe_unused]] const double* __restrict vz = s.vz.data();
  const Box box = s.box;

  PairTotals t;
  dissipative.clear();
  forced.clear();
  const std::int32_t* __restrict pi = contacts.i[b].data();
  const std::int32_t* __restrict pj = contacts.j[b].data();
  const std::size_t pairs = contacts.i[b].size();
  auto separation = [&](std::int32_t i, std::int32_t j, Vec<D>& d) {
    d.x = box.minimum_image(x[i] - x[j]);
    d.y = box.minimum_image(y[i] - y[j]);
    if constexpr (D == 3) d.z = box.minimum_image(z[i] - z[j]);
    return dot(d, d);
  };
  // Pass 1, without branches: which listed pairs are within the cutoff (~1 in 9 is). A branch
  // on it is mispredicted often enough to throw away the loads of the pairs behind it; with a
  // select, the loads of many pairs are in flight at once (x[j] is often out of L1).
  static thread_local std::vector<std::int32_t> close;
  if (close.size() < pairs) close.resize(pairs);
  std::int32_t* __restrict within = close.data();
  std::size_t n_within = 0;
  for (std::size_t p = 0; p < pairs; ++p) {
    if (ahead != nullptr) ahead->step();
    Vec<D> d;
    const double r2 = separation(pi[p], pj[p], d);
    within[n_within] = static_cast<std::int32_t>(p);
    n_within += r2 < cut2 ? 1 : 0;
  }
  // Pass 2: the forces of those pairs, grouped by i, in list order (ascending j within a
  // group): the sums are those of one pass over all pairs, whose other terms are zero.
  std::size_t q = 0;
  while (q < n_within) {  // one group of pairs per particle i
    const std::int32_t i = pi[within[q]];
    Vec<D> fi;                   // the force on i
    bool touched = false;        // a pair outside the core
    [[maybe_unused]] Vec<D> ff;  // its dissipative part
    for (; q < n_within && pi[within[q]] == i; ++q) {
      const std::int32_t j = pj[within[q]];
      PairGeometry<D> pair;
      pair.r = std::sqrt(separation(i, j, pair.d));
      if (!(pair.r > core)) {
        if (t.bad_i < 0) {
          t.bad_i = i;
          t.bad_j = j;
          t.bad_r = pair.r;
        }
        continue;
      }
      touched = true;
      const NormalForce<D> fn = normal.force(pair);
      fi += fn.f;
      t.potential_energy += fn.energy;  // each pair is seen from both sides: halved below
      t.virial += fn.magnitude * pair.r;
      ++t.contacts;
      if constexpr (Dissipation::active) {
        pair.g.x = vx[i] - vx[j];
        pair.g.y = vy[i] - vy[j];
        if constexpr (D == 3) pair.g.z = vz[i] - vz[j];
        const DissipativeForce<D> fd = dissipation.force(pair, fn);
        ff += fd.f;
        t.dissipated_power += fd.power;
      }
    }
    if constexpr (Dissipation::active) {
      fi += ff;
      if (nonzero(ff)) dissipative.push_back({i, ff, fi});
    }
    if (!touched) continue;  // F_i = 0
    forced.push_back({i, fi});
    t.max_force2 = std::max(t.max_force2, dot(fi, fi));
  }

  // Every pair was summed from both sides; halving the sums is exact (scaling by a power of two
  // commutes with rounding), so they are the sums of the halves, one multiplication each.
  t.potential_energy *= 0.5;
  t.virial *= 0.5;
  t.dissipated_power *= 0.5;

  // The dissipated work of the two half kicks this force will drive (v_full and v_half' by the
  // kicks' own expression, so they are the velocities the kicks will produce).
  const double h = 0.5 * dt;
  for (const auto& f : dissipative) {
    const double ux = detail::kicked<false>(vx[f.i], f.total.x, h);  // v_full
    const double uy = detail::kicked<false>(vy[f.i], f.total.y, h);
    const double wx = detail::kicked<false>(ux, f.total.x, h);  // v_half'
    const double wy = detail::kicked<false>(uy, f.total.y, h);
    double closing = f.f.x * (vx[f.i] + ux) + f.f.y * (vy[f.i] + uy);
    double opening = f.f.x * (ux + wx) + f.f.y * (uy + wy);
    if constexpr (D == 3) {
      const double uz = detail::kicked<false>(vz[f.i], f.total.z, h);
      const double wz = detail::kicked<false>(uz, f.total.z, h);
      closing += f.f.z * (vz[f.i] + uz);
      opening += f.f.z * (uz + wz);
    }
    t.closing_work -= h * 0.5 * closing;
    t.opening_work -= h * 0.5 * opening;
  }
  return t;
}

// Block totals added in block order: independent of the thread count and of the order in
// which the blocks were computed.
inline PairTotals sum_block_totals(const std::vector<PairTotals>& blocks) {
  PairTotals total;
  for (const PairTotals& t : blocks) {
    total.potential_energy += t.potential_energy;
    total.dissipated_power += t.dissipated_power;
    total.closing_work += t.closing_work;
    total.opening_work += t.opening_work;
    total.virial += t.virial;
    total.contacts += t.contacts;
    total.max_force2 = std::max(total.max_force2, t.max_force2);
    if (total.bad_i < 0 && t.bad_i >= 0) {
      total.bad_i = t.bad_i;
      total.bad_j = t.bad_j;
      total.bad_r = t.bad_r;
    }
  }
  total.contacts /= 2;  // each pair was seen from both sides
  return total;
}

// Block b's listed forces into the state's dense fx, fy: zeroes the entries the last dense
// write of the block set (`dense_set`; the whole block if `whole_block`, when that is not
// known), writes the listed ones, and makes them the dense set. Every other force of the block
// is then exactly 0, as the list says.
template <int D>
inline void store_dense_block(std::size_t b, ParticleState& s,
                              const std::vector<SparseForce<D>>& forced,
                              std::vector<std::int32_t>& dense_set, bool whole_block) {
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  [[maybe_unused]] double* __restrict fz = s.fz.data();
  if (whole_block) {
    const std::size_t begin = b * ContactList::kBlock;
    const std::size_t end = std::min(s.size(), begin + ContactList::kBlock);
    std::fill(fx + begin, fx + end, 0.0);
    std::fill(fy + begin, fy + end, 0.0);
    if constexpr (D == 3) std::fill(fz + begin, fz + end, 0.0);
  } else {
    for (const std::int32_t i : dense_set) {
      fx[i] = fy[i] = 0.0;
      if constexpr (D == 3) fz[i] = 0.0;
    }
  }
  dense_set.clear();
  for (const SparseForce<D>& f : forced) {
    fx[f.i] = f.f.x;
    fy[f.i] = f.f.y;
    if constexpr (D == 3) fz[f.i] = f.f.z;
    dense_set.push_back(f.i);
  }
}

// Forces on every particle, into the lists and the dense arrays: all blocks, in parallel.
template <int D, class Normal, class Dissipation>
PairTotals compute_pair_forces(ParticleState& s, const ContactList& contacts, const Normal& normal,
                               const Dissipation& dissipation, double dt, PairWorkspace<D>& ws) {
  const std::size_t n_blocks = contacts.blocks();
  ws.prepare(n_blocks);
#pragma omp parallel for schedule(static) if (s.size() > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    ws.blocks[b] = pair_forces_block<D>(b, s, contacts, normal, dissipation, dt, ws.dissipative[b],
                                        ws.forced[b]);
    store_dense_block(b, s, ws.forced[b], ws.dense_set[b], !ws.forced_valid);
  }
  ws.forced_valid = true;
  ws.dense_current = true;
  return sum_block_totals(ws.blocks);
}

// Brings the state's dense fx, fy up to the forces of the last pass, after passes that wrote
// only the lists (the interleaved step's).
template <int D>
inline void materialize_forces(ParticleState& s, PairWorkspace<D>& ws) {
  if (ws.dense_current) return;
  const std::size_t n_blocks = ws.forced.size();
#pragma omp parallel for schedule(static) if (s.size() > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    store_dense_block(b, s, ws.forced[b], ws.dense_set[b], /*whole_block=*/false);
  }
  ws.dense_current = true;
}

// The paper's loops (the shell with each friction evaluator) are compiled once, in
// force/pair_force.cpp, a translation unit of their own: a unit that instantiates the loop for
// many pairs of laws (run/simulation.cpp, through the interleaved step) exhausts GCC's inlining
// budget and calls the vectors' push_back out of line, spilling the loop's registers around the
// call (+13 % instructions in the paper's pair loop, measured with callgrind,
// docs/benchmarks.md, "Law evaluators (issue 13)"). The other laws' loops are instantiated
// where they are used.
#define GRANMD_PAIR_LOOP(Normal, Dissipation)                                                   \
  PairTotals pair_forces_block<2, Normal, Dissipation>(                                         \
      std::size_t, const ParticleState&, const ContactList&, const Normal&, const Dissipation&, \
      double, std::vector<PairWorkspace<2>::Dissipative>&, std::vector<SparseForce<2>>&,        \
      PrefetchStream*)
extern template GRANMD_PAIR_LOOP(ShellPotential, NoDissipation);
extern template GRANMD_PAIR_LOOP(ShellPotential, CappedFriction);
extern template GRANMD_PAIR_LOOP(ShellPotential, PaperFriction);
extern template GRANMD_PAIR_LOOP(ShellPotential, SmoothFriction);

}  // namespace granmd
