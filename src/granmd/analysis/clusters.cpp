#include "granmd/analysis/clusters.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granmd/analysis/axis_names.hpp"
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

template <int D>
void validate(std::string_view where, const std::array<std::span<const double>, D>& pos, double L,
              const ClusterParams& p) {
  detail::require_positive(where, "box_length", L);
  detail::require_positive(where, "cut", p.cut);
  if (!(p.cut < 0.5 * L))
    throw InputError(
        fmt::format("{}: cut = {} must be < L/2 = {} (minimum image)", where, p.cut, 0.5 * L));
  for (int d = 1; d < D; ++d)
    detail::require_same_length(where, detail::kPositionNames[0], pos[0].size(),
                                detail::kPositionNames[d], pos[d].size());
  if (pos[0].size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
    throw InputError(
        fmt::format("{}: {} particles; at most 2^31 - 1 supported", where, pos[0].size()));
  for (int d = 0; d < D; ++d)
    detail::require_positions(where, detail::kPositionNames[d], pos[d], L);
}

// The cells (a, a + o) with o in {-1, 0, 1}^D whose last non-zero component is +1: of every pair
// of neighbour offsets o, -o exactly one, so each pair of neighbouring cells is visited once.
// 2D: (1,0), (-1,1), (0,1), (1,1); 3D: 13 offsets.
constexpr int pow3(int d) { return d == 0 ? 1 : 3 * pow3(d - 1); }
template <int D>
constexpr auto half_stencil() {
  std::array<std::array<int, D>, (pow3(D) - 1) / 2> out{};
  std::size_t k = 0;
  for (int code = 0; code < pow3(D); ++code) {
    std::array<int, D> o{};
    for (int d = 0, c = code; d < D; ++d, c /= 3) o[d] = c % 3 - 1;
    int last = 0;
    for (int d = D - 1; d >= 0 && last == 0; --d) last = o[d];
    if (last == 1) out[k++] = o;
  }
  return out;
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

template <int D>
ClusterResult find_clusters_brute_force(const std::array<std::span<const double>, D>& pos, double L,
                                        ClusterParams p) {
  validate<D>("find_clusters_brute_force", pos, L, p);
  const std::size_t n = pos[0].size();
  UnionFind uf(n);
  const double cut2 = p.cut * p.cut;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        double dd = pos[d][i] - pos[d][j];
        dd -= L * std::nearbyint(dd / L);
        r2 += dd * dd;
      }
      if (r2 < cut2) uf.unite(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
    }
  for (std::size_t i = 0; i < n; ++i) uf.find(static_cast<std::int32_t>(i));
  return summarise(
      n, p, [&](std::size_t i) { return uf.find(static_cast<std::int32_t>(i)); }, uf);
}

template <int D>
ClusterResult find_clusters(const std::array<std::span<const double>, D>& pos, double L,
                            ClusterParams p) {
  validate<D>("find_clusters", pos, L, p);
  const std::size_t n = pos[0].size();
  // Cells of side L/nc >= cut; at most 8N + 1024 of them (see clusters.hpp).
  long nc = static_cast<long>(std::floor(L / p.cut));
  const double max_cells = 8.0 * static_cast<double>(n) + 1024.0;
  nc = std::min(nc, static_cast<long>(std::floor(std::pow(max_cells, 1.0 / D))) + 1);
  while (nc >= 3 && std::pow(static_cast<double>(nc), D) > max_cells) --nc;
  if (nc < 3) return find_clusters_brute_force<D>(pos, L, p);
  const double inv = static_cast<double>(nc) / L;
  std::size_t ncell = 1;
  for (int d = 0; d < D; ++d) ncell *= static_cast<std::size_t>(nc);

  // Counting sort of the particles by cell (x fastest); sorted copies for locality.
  std::vector<std::int32_t> cell(n);
  std::vector<std::int32_t> start(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    long c = 0;
    for (int d = D - 1; d >= 0; --d) {
      long cd = static_cast<long>(pos[d][i] * inv);
      if (cd >= nc) cd = nc - 1;
      c = c * nc + cd;
    }
    cell[i] = static_cast<std::int32_t>(c);
    ++start[cell[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) start[c + 1] += start[c];
  std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
  std::array<std::vector<double>, D> sorted;
  for (auto& s : sorted) s.resize(n);
  std::vector<std::int32_t> sorted_pos(n);  // original index -> sorted slot
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t s = fill[cell[i]]++;
    for (int d = 0; d < D; ++d) sorted[d][s] = pos[d][i];
    sorted_pos[i] = s;
  }

  UnionFind uf(n);
  const double cut2 = p.cut * p.cut;
  const double half = 0.5 * L;
  auto close = [&](std::int32_t i, std::int32_t j) {
    double r2 = 0;
    for (int d = 0; d < D; ++d) {
      double dd = sorted[d][i] - sorted[d][j];
      if (dd > half)
        dd -= L;
      else if (dd < -half)
        dd += L;
      r2 += dd * dd;
    }
    return r2 < cut2;
  };
  static constexpr auto kStencil = half_stencil<D>();
  for (std::size_t c = 0; c < ncell; ++c) {
    const std::int32_t b = start[c], e = start[c + 1];
    if (b == e) continue;
    std::array<long, D> cc{};
    for (long d = 0, rest = static_cast<long>(c); d < D; ++d, rest /= nc) cc[d] = rest % nc;
    for (std::int32_t i = b; i < e; ++i)
      for (std::int32_t j = i + 1; j < e; ++j)
        if (close(i, j)) uf.unite(i, j);
    for (const auto& off : kStencil) {
      std::size_t o = 0;
      for (int d = D - 1; d >= 0; --d)
        o = o * static_cast<std::size_t>(nc) + static_cast<std::size_t>((cc[d] + off[d] + nc) % nc);
      const std::int32_t ob = start[o], oe = start[o + 1];
      for (std::int32_t i = b; i < e; ++i)
        for (std::int32_t j = ob; j < oe; ++j)
          if (close(i, j)) uf.unite(i, j);
    }
  }
  return summarise(
      n, p, [&](std::size_t i) { return uf.find(sorted_pos[i]); }, uf);
}

template ClusterResult find_clusters<2>(const std::array<std::span<const double>, 2>&, double,
                                        ClusterParams);
template ClusterResult find_clusters<3>(const std::array<std::span<const double>, 3>&, double,
                                        ClusterParams);
template ClusterResult find_clusters_brute_force<2>(const std::array<std::span<const double>, 2>&,
                                                    double, ClusterParams);
template ClusterResult find_clusters_brute_force<3>(const std::array<std::span<const double>, 3>&,
                                                    double, ClusterParams);

ClusterResult find_clusters(std::span<const double> x, std::span<const double> y, double L,
                            ClusterParams p) {
  return find_clusters<2>({x, y}, L, p);
}

ClusterResult find_clusters_brute_force(std::span<const double> x, std::span<const double> y,
                                        double L, ClusterParams p) {
  return find_clusters_brute_force<2>({x, y}, L, p);
}

}  // namespace granmd::analysis
