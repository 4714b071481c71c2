#include "granmd/neighbor/contact_list.hpp"

#include <algorithm>

#include "granmd/core/reduce.hpp"

namespace granmd {
namespace {
constexpr std::size_t kPrefetchAhead = 16;  // particles

// The lowest and highest index among a block's own particles [begin, end) and `partners`.
void block_range(std::size_t begin, std::size_t end, const std::int32_t* partners,
                 std::size_t count, std::int32_t& lo, std::int32_t& hi) {
  lo = static_cast<std::int32_t>(begin);
  hi = static_cast<std::int32_t>(end - 1);
  for (std::size_t k = 0; k < count; ++k) {
    lo = std::min(lo, partners[k]);
    hi = std::max(hi, partners[k]);
  }
}
}  // namespace

void prepare_contact_blocks(std::size_t n, ContactList& inner) {
  const std::size_t n_blocks = (n + ContactList::kBlock - 1) / ContactList::kBlock;
  inner.i.resize(n_blocks);
  inner.j.resize(n_blocks);
  inner.j_min.resize(n_blocks);
  inner.j_max.resize(n_blocks);
}

namespace {
template <int D>
void build_block(std::size_t b, const ParticleState& s, const NeighborList& outer,
                 ContactList& inner) {
  const std::size_t n = s.size();
  const double range2 = inner.range * inner.range;
  const Box box = s.box;
  const double* __restrict x = s.x.data();
  const double* __restrict y = s.y.data();
  [[maybe_unused]] const double* __restrict z = s.z.data();
  auto& bi = inner.i[b];
  auto& bj = inner.j[b];
  const std::size_t begin = b * ContactList::kBlock;
  const std::size_t end = std::min(n, (b + 1) * ContactList::kBlock);
  // Room for every outer pair of the block; each is written and kept (count advanced) only
  // if within range: a select, not a branch (about 1 outer pair in 5 is kept, too irregular
  // for the branch predictor).
  const auto most = static_cast<std::size_t>(outer.offset[end] - outer.offset[begin]);
  bi.resize(most);
  bj.resize(most);
  std::int32_t* __restrict out_i = bi.data();
  std::int32_t* __restrict out_j = bj.data();
  std::size_t kept = 0;
  for (std::size_t i = begin; i < end; ++i) {
    // The partners in the next row of cells lie ~a row ahead in memory, beyond what the
    // hardware streams in: ask for those of a particle a little ahead (large N only matters).
    if (i + kPrefetchAhead < end) {
      const std::int32_t* ahead = outer.of(i + kPrefetchAhead);
      for (int k = 0; k < outer.count(i + kPrefetchAhead); ++k) {
        __builtin_prefetch(x + ahead[k]);
        __builtin_prefetch(y + ahead[k]);
        if constexpr (D == 3) __builtin_prefetch(z + ahead[k]);
      }
    }
    const std::int32_t* nb = outer.of(i);
    const int count = outer.count(i);
    for (int k = 0; k < count; ++k) {
      const std::int32_t j = nb[k];
      const double dx = box.minimum_image(x[i] - x[j]);
      const double dy = box.minimum_image(y[i] - y[j]);
      double d2 = dx * dx + dy * dy;
      if constexpr (D == 3) {
        const double dz = box.minimum_image(z[i] - z[j]);
        d2 += dz * dz;
      }
      out_i[kept] = static_cast<std::int32_t>(i);
      out_j[kept] = j;
      kept += d2 < range2 ? 1 : 0;
    }
  }
  bi.resize(kept);
  bj.resize(kept);
  block_range(begin, end, bj.data(), bj.size(), inner.j_min[b], inner.j_max[b]);
}
}  // namespace

void build_contact_block(std::size_t b, const ParticleState& s, const NeighborList& outer,
                         ContactList& inner) {
  if (s.dimension == 3)
    build_block<3>(b, s, outer, inner);
  else
    build_block<2>(b, s, outer, inner);
}

void mark_contacts_built(ContactList& inner) {
  inner.moved_bound = 0.0;
  ++inner.builds;
}

void build_contact_list(const ParticleState& s, const NeighborList& outer, ContactList& inner) {
  const std::size_t n = s.size();
  prepare_contact_blocks(n, inner);
  const std::size_t n_blocks = inner.blocks();
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) build_contact_block(b, s, outer, inner);
  mark_contacts_built(inner);
}

void outer_block_ranges(const NeighborList& outer, std::size_t n, std::vector<std::int32_t>& j_min,
                        std::vector<std::int32_t>& j_max) {
  const std::size_t n_blocks = (n + ContactList::kBlock - 1) / ContactList::kBlock;
  j_min.resize(n_blocks);
  j_max.resize(n_blocks);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    const std::size_t begin = b * ContactList::kBlock;
    const std::size_t end = std::min(n, (b + 1) * ContactList::kBlock);
    const auto first = static_cast<std::size_t>(outer.offset[begin]);
    const auto last = static_cast<std::size_t>(outer.offset[end]);
    block_range(begin, end, outer.neighbors.data() + first, last - first, j_min[b], j_max[b]);
  }
}

}  // namespace granmd
