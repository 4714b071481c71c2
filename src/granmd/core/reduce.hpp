#pragma once
// Deterministic parallel sums: particles are cut into fixed blocks, each block is summed in
// index order (by whichever thread gets it), then the block sums are added in block order.
// The result is bit-for-bit the same for any number of threads.
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace granmd {

inline constexpr std::size_t kSumBlock = 4096;
// Below this many particles a loop runs on one thread: forking costs more than it saves, and
// the results do not depend on the thread count anyway.
inline constexpr std::size_t kParallelMin = 4096;

// term(i, acc) adds particle i's contributions into acc (an std::array<double, K>).
template <std::size_t K, class Term>
std::array<double, K> deterministic_sum(std::size_t n, Term term) {
  const std::size_t n_blocks = (n + kSumBlock - 1) / kSumBlock;
  std::vector<std::array<double, K>> partial(n_blocks);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (std::size_t b = 0; b < n_blocks; ++b) {
    std::array<double, K> acc{};
    const std::size_t end = std::min(n, (b + 1) * kSumBlock);
    for (std::size_t i = b * kSumBlock; i < end; ++i) term(i, acc);
    partial[b] = acc;
  }
  std::array<double, K> total{};
  for (const auto& p : partial)
    for (std::size_t k = 0; k < K; ++k) total[k] += p[k];
  return total;
}

}  // namespace granmd
