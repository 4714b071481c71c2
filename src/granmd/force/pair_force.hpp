#pragma once
// The one pair loop: normal shell force + a friction law, accumulated per particle over the
// contact list (the inner, i-grouped, j-sorted level of the two-level Verlet list,
// neighbor/contact_list.hpp), block by block: deterministic for any thread count.
//
// For each contact (R1 < r < R2) of particle i with j, with n = (r_i - r_j)/r and
// g = v_i - v_j (the velocities held in the state: the half-step velocities inside a
// velocity-Verlet step):
//   F_i += |F_n| n  -  s g,     s = Friction::scale(|F_n|, |g|^2)   (model/solid_friction.hpp)
// and per pair (counted half from each side):
//   potential energy V(r), dissipated power s |g|^2, virial r |F_n| (normal force only), contacts.
// Totals are reduced over fixed blocks of particles in a fixed order, so they are bit-for-bit
// independent of the thread count too.
//
// A pair at r <= R1 (core overlap) or a non-finite distance is a broken state: the loop
// records the first such pair (lowest i) and the caller stops the run with it.
//
// Friction work. The force F(t+dt) computed here acts in two half kicks: the closing one of
// this step (v_half -> v_full = v_half + F dt/2) and the opening one of the next
// (v_full -> v_half' = v_full + F dt/2). The kinetic energy a half kick gives a particle is
// exactly F . (v_before + v_after)/2 dt/2; the friction part of it, summed over particles and
// negated, is the energy the scheme really dissipates in that half kick:
//   closing_work = -dt/2 sum_i F_f,i . (v_half + v_full)/2,
//   opening_work = -dt/2 sum_i F_f,i . (v_full + v_half')/2.
// Accumulating these (run/simulation.cpp) makes KE + PE + W conserved up to the conservative
// integrator's own O(dt^2) error, whatever the friction law. Only particles with friction
// enter the sum; they are collected per block in the workspace.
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
#include "granmd/model/shell_potential.hpp"
#include "granmd/model/solid_friction.hpp"
#include "granmd/neighbor/contact_list.hpp"

namespace granmd {

// Lines of memory to request while the pair loop computes (a line per listed pair), so
// the memory system keeps streaming during the arithmetic: the interleaved step asks for the
// block it drifts next (run/interleaved_step.hpp). Prefetches change no value.
struct PrefetchStream {
  static constexpr std::size_t kLine = 8;  // doubles per 64-byte line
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
  double dissipated_power = 0.0;  // sum over pairs of the law's power s |g|^2 >= 0
  double closing_work = 0.0;      // friction work of the closing half kick (see above)
  double opening_work = 0.0;      // friction work of the next opening half kick
  double virial = 0.0;            // sum over pairs of r |F_n| (for the pressure)
  std::int64_t contacts = 0;      // pairs with r < R2
  double max_force2 = 0.0;         // largest |F_i|^2: bounds the next drift's speed (simulation.cpp)
  // First broken pair, if any (bad_i < 0: none).
  std::int64_t bad_i = -1, bad_j = -1;
  double bad_r = 0.0;
};

// Scratch reused from step to step: per-block totals, the particles that felt friction, and
// the particles that felt any force.
//
// Why `forced`: in this dilute gas ~5% of the disks are in contact; all others have F = 0
// exactly. Keeping the forces of those few per block lets the interleaved step kick only
// them, from a short contiguous list (v + F dt/2 = v for the rest), and leave the state's
// dense F arrays alone: those would cost a scattered line of F per kicked disk. The dense
// arrays are brought up to date (materialize_forces) when something reads them; a pass that
// writes them zeroes only the entries the last dense write set (`dense_set`), not the array.
struct PairWorkspace {
  struct Frictional {
    std::int32_t i;
    double fx, fy;  // friction force on i
    double total_x, total_y;  // the whole force on i
  };
  std::vector<PairTotals> blocks;
  std::vector<std::vector<Frictional>> frictional;  // per block
  // Per block, ascending i: the non-zero forces of the last pass (every other force of the
  // block is exactly 0).
  std::vector<std::vector<SparseForce>> forced;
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
    frictional.resize(n_blocks);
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
template <class Friction>
PairTotals pair_forces_block(std::size_t b, const ParticleState& s, const ContactList& contacts,
                             const ShellPotential& pot, const Friction& friction, double dt,
                             std::vector<PairWorkspace::Frictional>& frictional,
                             std::vector<SparseForce>& forced, PrefetchStream* ahead = nullptr) {
  const double r1 = pot.r1;
  const double cut2 = pot.r2 * pot.r2;
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  const double* __restrict vx = s.vx.data();
  const double* __restrict vy = s.vy.data();
  const Box box = s.box;

  PairTotals t;
  frictional.clear();
  forced.clear();
  const std::int32_t* __restrict pi = contacts.i[b].data();
  const std::int32_t* __restrict pj = contacts.j[b].data();
  const std::size_t pairs = contacts.i[b].size();
  auto separation = [&](std::int32_t i, std::int32_t j, double& dx, double& dy) {
    dx = box.minimum_image(x[i] - x[j]);
    dy = box.minimum_image(y[i] - y[j]);
    return dx * dx + dy * dy;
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
    double dx, dy;
    const double r2 = separation(pi[p], pj[p], dx, dy);
    within[n_within] = static_cast<std::int32_t>(p);
    n_within += r2 < cut2 ? 1 : 0;
  }
  // Pass 2: the forces of those pairs, grouped by i, in list order (ascending j within a
  // group): the sums are those of one pass over all pairs, whose other terms are zero.
  std::size_t q = 0;
  while (q < n_within) {  // one group of pairs per particle i
    const std::int32_t i = pi[within[q]];
    double fxi = 0.0, fyi = 0.0;
    bool touched = false;                          // a pair outside the core
    [[maybe_unused]] double ffx = 0.0, ffy = 0.0;  // the friction part
    for (; q < n_within && pi[within[q]] == i; ++q) {
      const std::int32_t j = pj[within[q]];
      double dx, dy;
      const double r = std::sqrt(separation(i, j, dx, dy));
      if (!(r > r1)) {
        if (t.bad_i < 0) { t.bad_i = i; t.bad_j = j; t.bad_r = r; }
        continue;
      }
      touched = true;
      const ShellPotential::Result e = pot.evaluate(r);
      const double fn_over_r = e.force / r;
      fxi += fn_over_r * dx;
      fyi += fn_over_r * dy;
      t.potential_energy += 0.5 * e.energy;
      t.virial += 0.5 * e.force * r;
      ++t.contacts;
      if constexpr (Friction::active) {
        const double gx = vx[i] - vx[j];
        const double gy = vy[i] - vy[j];
        const double g2 = gx * gx + gy * gy;
        const double sc = friction.scale(e.force, g2);
        ffx -= sc * gx;
        ffy -= sc * gy;
        t.dissipated_power += 0.5 * sc * g2;
      }
    }
    if constexpr (Friction::active) {
      fxi += ffx;
      fyi += ffy;
      if (ffx != 0.0 || ffy != 0.0) frictional.push_back({i, ffx, ffy, fxi, fyi});
    }
    if (!touched) continue;  // F_i = 0
    forced.push_back({i, fxi, fyi});
    t.max_force2 = std::max(t.max_force2, fxi * fxi + fyi * fyi);
  }

  // The friction work of the two half kicks this force will drive (expressions identical to
  // the kicks', so v_full and v_half' here are the velocities the kicks will produce).
  const double h = 0.5 * dt;
  for (const auto& f : frictional) {
    const double ux = vx[f.i] + h * f.total_x, uy = vy[f.i] + h * f.total_y;  // v_full
    const double wx = ux + h * f.total_x, wy = uy + h * f.total_y;           // v_half'
    t.closing_work -= h * 0.5 * (f.fx * (vx[f.i] + ux) + f.fy * (vy[f.i] + uy));
    t.opening_work -= h * 0.5 * (f.fx * (ux + wx) + f.fy * (uy + wy));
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
      total.bad_i = t.bad_i; total.bad_j = t.bad_j; total.bad_r = t.bad_r;
    }
  }
  total.contacts /= 2;  // each pair was seen from both sides
  return total;
}

// Block b's listed forces into the state's dense fx, fy: zeroes the entries the last dense
// write of the block set (`dense_set`; the whole block if `whole_block`, when that is not
// known), writes the listed ones, and makes them the dense set. Every other force of the block
// is then exactly 0, as the list says.
inline void store_dense_block(std::size_t b, ParticleState& s,
                              const std::vector<SparseForce>& forced,
                              std::vector<std::int32_t>& dense_set, bool whole_block) {
  double* __restrict fx = s.fx.data();
  double* __restrict fy = s.fy.data();
  if (whole_block) {
    const std::size_t begin = b * ContactList::kBlock;
    const std::size_t end = std::min(s.size(), begin + ContactList::kBlock);
    std::fill(fx + begin, fx + end, 0.0);
    std::fill(fy + begin, fy + end, 0.0);
  } else {
    for (const std::int32_t i : dense_set) fx[i] = fy[i] = 0.0;
  }
  dense_set.clear();
  for (const SparseForce& f : forced) {
    fx[f.i] = f.fx;
    fy[f.i] = f.fy;
    dense_set.push_back(f.i);
  }
}

// Forces on every particle, into the lists and the dense arrays: all blocks, in parallel.
template <class Friction>
PairTotals compute_pair_forces(ParticleState& s, const ContactList& contacts,
                               const ShellPotential& pot, const Friction& friction,
                               double dt, PairWorkspace& ws) {
  const std::size_t n_blocks = contacts.blocks();
  ws.prepare(n_blocks);
#pragma omp parallel for schedule(static) if (s.size() > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    ws.blocks[b] = pair_forces_block(b, s, contacts, pot, friction, dt, ws.frictional[b],
                                     ws.forced[b]);
    store_dense_block(b, s, ws.forced[b], ws.dense_set[b], !ws.forced_valid);
  }
  ws.forced_valid = true;
  ws.dense_current = true;
  return sum_block_totals(ws.blocks);
}

// Brings the state's dense fx, fy up to the forces of the last pass, after passes that wrote
// only the lists (the interleaved step's).
inline void materialize_forces(ParticleState& s, PairWorkspace& ws) {
  if (ws.dense_current) return;
  const std::size_t n_blocks = ws.forced.size();
#pragma omp parallel for schedule(static) if (s.size() > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    store_dense_block(b, s, ws.forced[b], ws.dense_set[b], /*whole_block=*/false);
  }
  ws.dense_current = true;
}

}  // namespace granmd
