#pragma once
// FFTW plans and shell tables, cached per lattice size M and dimension D (2 or 3), shared by all
// threads.
//
// FFTW's planner is not thread-safe: every fftw_plan_* / fftw_destroy_plan call in granmd must
// hold fftw_planner_mutex(). Executing a plan (fftw_execute_dft_r2c / _c2r on new arrays) is
// thread-safe, so callers use the cached plans on their own fftw_malloc'ed buffers (same SIMD
// alignment as the planning buffers). Plans use FFTW_ESTIMATE: planning is deterministic, so a
// given M gives bit-identical transforms in every run (FFTW_MEASURE would not).
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include <fftw3.h>

namespace granmd::analysis {

std::mutex& fftw_planner_mutex();

namespace detail {

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
using RealBuffer = std::unique_ptr<double[], FftwFree>;
using ComplexBuffer = std::unique_ptr<fftw_complex[], FftwFree>;
RealBuffer make_real_buffer(std::size_t n);
ComplexBuffer make_complex_buffer(std::size_t n);

// The r2c layout in D dimensions: the real array is M^D, row-major, x fastest; the half spectrum
// keeps nkx = M/2 + 1 values of qx (the last, fastest FFTW dimension) for every (qy[, qz]):
// index ((qz*M + qy) * nkx + qx) (qz absent in 2D), M^(D-1) nkx values.
template <int D>
struct SpectralPlan {
  int M = 0;
  int nkx = 0;              // M/2 + 1 qx values of the r2c half spectrum
  int max_shell = 0;        // floor((M-1)/2)
  std::size_t sites = 0;    // M^D
  std::size_t half = 0;     // M^(D-1) nkx
  fftw_plan r2c = nullptr;  // M^D real -> half complex
  fftw_plan c2r = nullptr;  // inverse (unnormalised), destroys its input
  // Real space: shell of the displacement (dx, dy[, dz]) stored at its site index (minimum
  // image), -1 beyond max_shell; r_count[n] = number of lattice vectors in shell n.
  std::vector<int> r_shell;
  std::vector<std::size_t> r_count;
  // Half spectrum: shell of (qx, qy[, qz]) at its half-spectrum index, -1 beyond max_shell;
  // k_weight = 2 for 0 < qx < M/2 (the entry stands for q and -q), else 1; k_count[n] = vectors
  // of the full zone in shell n.
  std::vector<int> k_shell;
  std::vector<double> k_weight;
  std::vector<std::size_t> k_count;

  SpectralPlan() = default;
  SpectralPlan(const SpectralPlan&) = delete;
  SpectralPlan& operator=(const SpectralPlan&) = delete;
  ~SpectralPlan();
};

// The cached plan for lattice size M in D dimensions (created on first use, under
// fftw_planner_mutex()).
template <int D>
const SpectralPlan<D>& spectral_plan(int M);

// Shell index n of a lattice vector with integer components: n - 1/2 <= |m| < n + 1/2.
// 4|m|^2 is even and (2n+1)^2 odd, so no vector lies on a shell boundary: the rule is exact in
// any dimension.
int lattice_shell(long mx, long my);
int lattice_shell(long mx, long my, long mz);

extern template struct SpectralPlan<2>;
extern template struct SpectralPlan<3>;

}  // namespace detail
}  // namespace granmd::analysis
