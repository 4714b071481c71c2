#include "granmd/analysis/fft_plans.hpp"

#include <array>
#include <cmath>
#include <map>
#include <new>
#include <stdexcept>

namespace granmd::analysis {

std::mutex& fftw_planner_mutex() {
  static std::mutex m;
  return m;
}

namespace detail {

RealBuffer make_real_buffer(std::size_t n) {
  auto* p = fftw_alloc_real(n);
  if (p == nullptr) throw std::bad_alloc();
  return RealBuffer(p);
}

ComplexBuffer make_complex_buffer(std::size_t n) {
  auto* p = fftw_alloc_complex(n);
  if (p == nullptr) throw std::bad_alloc();
  return ComplexBuffer(p);
}

namespace {
// n = round(|m|) from the exact integer |m|^2 (sqrt of an integer below 2^53 is correctly
// rounded, and no |m| lies within rounding of a half-integer: see lattice_shell).
int shell_of_norm2(long m2) {
  const double r = std::sqrt(static_cast<double>(m2));
  return static_cast<int>(std::floor(r + 0.5));
}
}  // namespace

int lattice_shell(long mx, long my) { return shell_of_norm2(mx * mx + my * my); }
int lattice_shell(long mx, long my, long mz) { return shell_of_norm2(mx * mx + my * my + mz * mz); }

template <int D>
SpectralPlan<D>::~SpectralPlan() {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  if (r2c != nullptr) fftw_destroy_plan(r2c);
  if (c2r != nullptr) fftw_destroy_plan(c2r);
}

template struct SpectralPlan<2>;
template struct SpectralPlan<3>;

namespace {

// Minimum-image component of an index in [0, M): in (-M/2, M/2].
long min_image(int i, int M) { return 2 * i > M ? static_cast<long>(i) - M : i; }

// Shell of the integer vector whose minimum-image components are m[0..D).
template <int D>
int shell_of(const std::array<long, D>& m) {
  if constexpr (D == 2)
    return lattice_shell(m[0], m[1]);
  else
    return lattice_shell(m[0], m[1], m[2]);
}

template <int D>
std::unique_ptr<SpectralPlan<D>> build_plan(int M) {
  auto p = std::make_unique<SpectralPlan<D>>();
  p->M = M;
  p->nkx = M / 2 + 1;
  p->max_shell = (M - 1) / 2;
  const std::size_t slab = D == 2 ? static_cast<std::size_t>(M)
                                  : static_cast<std::size_t>(M) * static_cast<std::size_t>(M);
  p->sites = slab * static_cast<std::size_t>(M);
  p->half = slab * static_cast<std::size_t>(p->nkx);
  const std::size_t sites = p->sites, half = p->half;
  {
    RealBuffer real = make_real_buffer(sites);
    ComplexBuffer cplx = make_complex_buffer(half);
    // The rank-D interface; fftw_plan_dft_r2c_2d is this call with rank 2 (the same plan).
    int n[D];
    for (int d = 0; d < D; ++d) n[d] = M;
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    p->r2c = fftw_plan_dft_r2c(D, n, real.get(), cplx.get(), FFTW_ESTIMATE);
    p->c2r = fftw_plan_dft_c2r(D, n, cplx.get(), real.get(), FFTW_ESTIMATE);
  }
  if (p->r2c == nullptr || p->c2r == nullptr) throw std::runtime_error("FFTW planning failed");

  const int nmax = p->max_shell;
  p->r_shell.assign(sites, -1);
  p->r_count.assign(nmax + 1, 0);
  for (std::size_t i = 0; i < sites; ++i) {
    std::array<long, D> m{};
    std::size_t rest = i;
    for (int d = 0; d < D; ++d, rest /= M) m[d] = min_image(static_cast<int>(rest % M), M);
    const int n = shell_of<D>(m);
    if (n <= nmax) {
      p->r_shell[i] = n;
      ++p->r_count[n];
    }
  }
  p->k_shell.assign(half, -1);
  p->k_weight.assign(half, 0.0);
  p->k_count.assign(nmax + 1, 0);
  for (std::size_t j = 0; j < half; ++j) {
    const int kx = static_cast<int>(j % p->nkx);
    std::array<long, D> m{};
    m[0] = kx;  // 0..M/2: already its own minimum image
    std::size_t rest = j / p->nkx;
    for (int d = 1; d < D; ++d, rest /= M) m[d] = min_image(static_cast<int>(rest % M), M);
    const bool self_mirror = kx == 0 || (M % 2 == 0 && kx == M / 2);
    p->k_weight[j] = self_mirror ? 1.0 : 2.0;
    const int n = shell_of<D>(m);
    if (n <= nmax) {
      p->k_shell[j] = n;
      p->k_count[n] += self_mirror ? 1 : 2;
    }
  }
  return p;
}

}  // namespace

template <int D>
const SpectralPlan<D>& spectral_plan(int M) {
  // Plans live until the process ends (deliberately never destroyed: no static-destruction-order
  // hazard with the planner mutex, and FFTW needs no cleanup at exit).
  static std::mutex cache_mutex;
  static auto* cache = new std::map<int, std::unique_ptr<SpectralPlan<D>>>();
  std::lock_guard<std::mutex> lock(cache_mutex);
  auto it = cache->find(M);
  if (it == cache->end()) it = cache->emplace(M, build_plan<D>(M)).first;
  return *it->second;
}

template const SpectralPlan<2>& spectral_plan<2>(int M);
template const SpectralPlan<3>& spectral_plan<3>(int M);

}  // namespace detail
}  // namespace granmd::analysis
