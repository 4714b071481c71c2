// Sustained memory bandwidth of this machine, for the roofline estimate in docs/benchmarks.md.
//   memory_bandwidth [DOUBLES_PER_ARRAY] [REPEATS]
// Triad a[i] = b[i] + s c[i] over three arrays (24 B counted per element; the write also costs
// a read for ownership, not counted, as in STREAM) and a read-only pass (sum of b[i] * c[i]
// in 8 independent partial sums, 16 B per element), on the threads OMP_NUM_THREADS gives.
// Prints the median and the best of REPEATS passes. Arrays of 4e7 doubles (3 x 320 MB) are
// far beyond any cache; 1e5 (2.4 MB) shows the cache.
#include <omp.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 40000000L;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 11;
  if (n <= 0 || repeats <= 0) {
    std::fprintf(stderr, "usage: %s [DOUBLES_PER_ARRAY > 0] [REPEATS > 0]\n", argv[0]);
    return 2;
  }
  std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)  // first touch by the threads that use the pages
  for (long i = 0; i < n; ++i) {
    a[i] = 0.0;
    b[i] = 1.0 + 1e-9 * i;
    c[i] = 2.0;
  }
  std::vector<double> triad, read;
  double sink = 0.0;
  for (int r = 0; r < repeats; ++r) {
    double t = omp_get_wtime();
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) a[i] = b[i] + 0.5 * c[i];
    triad.push_back(24.0 * n / (omp_get_wtime() - t) / 1e9);
    t = omp_get_wtime();
    double s = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : s)
    for (long k = 0; k < n / 8; ++k) {
      double p[8];
      for (int u = 0; u < 8; ++u) p[u] = b[8 * k + u] * c[8 * k + u];
      s += ((p[0] + p[1]) + (p[2] + p[3])) + ((p[4] + p[5]) + (p[6] + p[7]));
    }
    read.push_back(16.0 * (n / 8 * 8) / (omp_get_wtime() - t) / 1e9);
    sink += s + a[n / 2];
  }
  std::printf("threads %d, %ld doubles per array (%.0f MB in all), %d repeats\n",
              omp_get_max_threads(), n, 24.0 * n / 1e6, repeats);
  std::printf("triad  median %.1f GB/s  best %.1f GB/s\n", median(triad),
              *std::max_element(triad.begin(), triad.end()));
  std::printf("read   median %.1f GB/s  best %.1f GB/s   (checksum %.3g)\n", median(read),
              *std::max_element(read.begin(), read.end()), sink);
  return 0;
}
