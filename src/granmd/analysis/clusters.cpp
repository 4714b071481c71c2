#include "granmd/analysis/clusters.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/checks.hpp"
#include "granmd/core/error.hpp"

namespace granmd::analysis {

namespace {

struct UnionFind {
  std::vector<std::int32_t> parent, size;
  explicit UnionFind(std::size_t n) : parent(n), size(n, 1) {
    for (std::size_t i = 0; i < n; ++i) parent[i] = static_cast<std::int32_t>(i);
  }
  std::int32_t find(std::int32_t i) {
    while (parent[i] != i) {
      parent[i] = parent[parent[i]];
      i = parent[i];
    }
    return i;
  }
  void unite(std::int32_t a, std::int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }
};

void validate(std::string_view where, std::span<const double> x, std::span<const double> y,
              double L, const ClusterParams& p) {
  detail::require_positive(where, "box_length", L);
  detail::require_positive(where, "cut", p.cut);
  if (!(p.cut < 0.5 * L))
    throw InputError(fmt::format("{}: cut = {} must be < L/2 = {} (minimum image)", where, p.cut,
                                 0.5 * L));
  detail::require_same_length(where, "x", x.size(), "y", y.size());
  if (x.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw InputError(fmt::format("{}: {} particles; at most 2^31 - 1 supported", where, x.size()));
  detail::require_positions(where, "x", x, L);
  detail::require_positions(where, "y", y, L);
}

// root_of(i) gives the union-find root of particle i (original index).
template <class RootOf>
ClusterResult summarise(std::size_t n, const ClusterParams& p, RootOf root_of,
                        const UnionFind& uf) {
  ClusterResult r;
  r.cut = p.cut;
  r.particles = n;
  if (n == 0) return r;
  std::size_t largest = 0;
  for (std::size_t i = 0; i < uf.parent.size(); ++i)
    if (uf.parent[i] == static_cast<std::int32_t>(i)) {
      ++r.clusters;
      largest = std::max(largest, static_cast<std::size_t>(uf.size[i]));
    }
  r.largest = largest;
  r.size_count.assign(largest + 1, 0);
  double s2 = 0;
  for (std::size_t i = 0; i < uf.parent.size(); ++i)
    if (uf.parent[i] == static_cast<std::int32_t>(i)) {
      const auto s = static_cast<std::size_t>(uf.size[i]);
      ++r.size_count[s];
      s2 += static_cast<double>(s) * static_cast<double>(s);
    }
  r.mean_size = static_cast<double>(n) / static_cast<double>(r.clusters);
  r.weight_mean_size = s2 / static_cast<double>(n);
  if (p.keep_labels) {
    r.labels.assign(n, -1);
    std::vector<std::int32_t> label_of_root(uf.parent.size(), -1);
    std::int32_t next = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::int32_t root = root_of(i);
      if (label_of_root[root] < 0) label_of_root[root] = next++;
      r.labels[i] = label_of_root[root];
    }
  }
  return r;
}

}  // namespace

ClusterResult find_clusters_brute_force(std::span<const double> x, std::span<const double> y,
                                        double L, ClusterParams p) {
  validate("find_clusters_brute_force", x, y, L, p);
  const std::size_t n = x.size();
  UnionFind uf(n);
  const double cut2 = p.cut * p.cut;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      double dx = x[i] - x[j], dy = y[i] - y[j];
      dx -= L * std::nearbyint(dx / L);
      dy -= L * std::nearbyint(dy / L);
      if (dx * dx + dy * dy < cut2)
        uf.unite(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
    }
  for (std::size_t i = 0; i < n; ++i) uf.find(static_cast<std::int32_t>(i));
  return summarise(n, p, [&](std::size_t i) { return uf.find(static_cast<std::int32_t>(i)); }, uf);
}

ClusterResult find_clusters(std::span<const double> x, std::span<const double> y, double L,
                            ClusterParams p) {
  validate("find_clusters", x, y, L, p);
  const long nc = static_cast<long>(std::floor(L / p.cut));
  if (nc < 3) return find_clusters_brute_force(x, y, L, p);
  const std::size_t n = x.size();
  const double inv = static_cast<double>(nc) / L;
  const std::size_t ncell = static_cast<std::size_t>(nc) * static_cast<std::size_t>(nc);

  // Counting sort of the particles by cell; sorted copies for locality.
  std::vector<std::int32_t> cell(n);
  std::vector<std::int32_t> start(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    long cx = static_cast<long>(x[i] * inv), cy = static_cast<long>(y[i] * inv);
    if (cx >= nc) cx = nc - 1;
    if (cy >= nc) cy = nc - 1;
    cell[i] = static_cast<std::int32_t>(cy * nc + cx);
    ++start[cell[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  std::vector<double> sx(n), sy(n);
  std::vector<std::int32_t> sorted_pos(n);  // original index -> sorted slot
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t s = fill[cell[i]]++;
    sx[s] = x[i];
    sy[s] = y[i];
    sorted_pos[i] = s;
  }

  UnionFind uf(n);
  const double cut2 = p.cut * p.cut;
  const double half = 0.5 * L;
  auto close = [&](std::int32_t i, std::int32_t j) {
    double dx = sx[i] - sx[j], dy = sy[i] - sy[j];
    if (dx > half) dx -= L; else if (dx < -half) dx += L;
    if (dy > half) dy -= L; else if (dy < -half) dy += L;
    return dx * dx + dy * dy < cut2;
  };
  static constexpr int kStencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
  for (long cy = 0; cy < nc; ++cy)
    for (long cx = 0; cx < nc; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy * nc + cx);
      const std::int32_t b = start[c], e = start[c + 1];
      if (b == e) continue;
      for (std::int32_t i = b; i < e; ++i)
        for (std::int32_t j = i + 1; j < e; ++j)
          if (close(i, j)) uf.unite(i, j);
      for (const auto& off : kStencil) {
        const long ox = (cx + off[0] + nc) % nc, oy = (cy + off[1]) % nc;
        const std::size_t o = static_cast<std::size_t>(oy * nc + ox);
        const std::int32_t ob = start[o], oe = start[o + 1];
        for (std::int32_t i = b; i < e; ++i)
          for (std::int32_t j = ob; j < oe; ++j)
            if (close(i, j)) uf.unite(i, j);
      }
    }
  return summarise(n, p, [&](std::size_t i) { return uf.find(sorted_pos[i]); }, uf);
}

}  // namespace granmd::analysis
