#include "granmd/run/interleave_schedule.hpp"

#include <algorithm>

namespace granmd {

void build_interleave_schedule(const std::vector<std::int32_t>& j_min,
                               const std::vector<std::int32_t>& j_max, std::int64_t list_builds,
                               std::size_t n, int threads, InterleaveSchedule& schedule) {
  const auto n_blocks = static_cast<std::int32_t>(j_min.size());
  const auto block = static_cast<std::int32_t>(ContactList::kBlock);
  schedule.threads = threads;
  schedule.particles = n;
  schedule.builds = list_builds;
  schedule.first_block.assign(threads + 1, 0);
  for (int t = 0; t <= threads; ++t) {
    schedule.first_block[t] = static_cast<std::int32_t>(static_cast<std::int64_t>(n_blocks) * t /
                                                        threads);  // static, like omp for
  }
  schedule.local.assign(threads, {});
  schedule.deferred.assign(threads, {});
  for (int t = 0; t < threads; ++t) {
    const std::int32_t b0 = schedule.first_block[t], b1 = schedule.first_block[t + 1];
    const std::int64_t p0 = static_cast<std::int64_t>(b0) * block;
    const std::int64_t p1 =
        std::min<std::int64_t>(static_cast<std::int64_t>(b1) * block, static_cast<std::int64_t>(n));
    auto& local = schedule.local[t];
    for (std::int32_t b = b0; b < b1; ++b) {
      const std::int32_t lo = j_min[b], hi = j_max[b];
      if (lo >= p0 && hi < p1) {
        local.push_back({std::max(b, hi / block), b});
      } else {
        schedule.deferred[t].push_back(b);
      }
    }
    std::stable_sort(local.begin(), local.end(),
                     [](const auto& a, const auto& b) { return a.after_drift < b.after_drift; });
  }
}

}  // namespace granmd
