#include "granmd/analysis/fft_plans.hpp"

#include <cmath>
#include <map>
#include <new>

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

int lattice_shell(long mx, long my) {
  const double r = std::sqrt(static_cast<double>(mx * mx + my * my));
  return static_cast<int>(std::floor(r + 0.5));
}

SpectralPlan::~SpectralPlan() {
  std::lock_guard<std::mutex> lock(fftw_planner_mutex());
  if (r2c != nullptr) fftw_destroy_plan(r2c);
  if (c2r != nullptr) fftw_destroy_plan(c2r);
}

namespace {

// Minimum-image component of an index in [0, M): in (-M/2, M/2].
long min_image(int i, int M) { return 2 * i > M ? static_cast<long>(i) - M : i; }

std::unique_ptr<SpectralPlan> build_plan(int M) {
  auto p = std::make_unique<SpectralPlan>();
  p->M = M;
  p->nkx = M / 2 + 1;
  p->max_shell = (M - 1) / 2;
  const std::size_t sites = static_cast<std::size_t>(M) * M;
  const std::size_t half = static_cast<std::size_t>(M) * p->nkx;
  {
    RealBuffer real = make_real_buffer(sites);
    ComplexBuffer cplx = make_complex_buffer(half);
    std::lock_guard<std::mutex> lock(fftw_planner_mutex());
    p->r2c = fftw_plan_dft_r2c_2d(M, M, real.get(), cplx.get(), FFTW_ESTIMATE);
    p->c2r = fftw_plan_dft_c2r_2d(M, M, cplx.get(), real.get(), FFTW_ESTIMATE);
  }
  if (p->r2c == nullptr || p->c2r == nullptr) throw std::runtime_error("FFTW planning failed");

  const int nmax = p->max_shell;
  p->r_shell.assign(sites, -1);
  p->r_count.assign(nmax + 1, 0);
  for (int dy = 0; dy < M; ++dy)
    for (int dx = 0; dx < M; ++dx) {
      const int n = lattice_shell(min_image(dx, M), min_image(dy, M));
      if (n <= nmax) {
        p->r_shell[static_cast<std::size_t>(dy) * M + dx] = n;
        ++p->r_count[n];
      }
    }
  p->k_shell.assign(half, -1);
  p->k_weight.assign(half, 0.0);
  p->k_count.assign(nmax + 1, 0);
  for (int ky = 0; ky < M; ++ky)
    for (int kx = 0; kx < p->nkx; ++kx) {
      const std::size_t j = static_cast<std::size_t>(ky) * p->nkx + kx;
      const bool self_mirror = kx == 0 || (M % 2 == 0 && kx == M / 2);
      p->k_weight[j] = self_mirror ? 1.0 : 2.0;
      const int n = lattice_shell(kx, min_image(ky, M));
      if (n <= nmax) {
        p->k_shell[j] = n;
        p->k_count[n] += self_mirror ? 1 : 2;
      }
    }
  return p;
}

}  // namespace

const SpectralPlan& spectral_plan(int M) {
  // Plans live until the process ends (deliberately never destroyed: no static-destruction-order
  // hazard with the planner mutex, and FFTW needs no cleanup at exit).
  static std::mutex cache_mutex;
  static auto* cache = new std::map<int, std::unique_ptr<SpectralPlan>>();
  std::lock_guard<std::mutex> lock(cache_mutex);
  auto it = cache->find(M);
  if (it == cache->end()) it = cache->emplace(M, build_plan(M)).first;
  return *it->second;
}

}  // namespace detail
}  // namespace granmd::analysis
