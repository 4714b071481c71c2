#pragma once
// Shared fixtures for the analysis tests: seeded random fields and configurations.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include "granmd/core/error.hpp"
#include "granmd/core/rng.hpp"

namespace granmd::analysis::testing {

inline double gaussian(Rng& rng) {  // Box-Muller, one value per call (simple, seeded)
  const double u1 = 1.0 - rng.uniform(), u2 = rng.uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

inline std::vector<double> gaussian_field(std::size_t n, std::uint64_t seed, double mean = 0.3) {
  Rng rng(seed);
  std::vector<double> f(n);
  for (auto& v : f) v = mean + gaussian(rng);
  return f;
}

inline std::vector<double> sign_field(std::size_t n, std::uint64_t seed, double p_plus = 0.5) {
  Rng rng(seed);
  std::vector<double> f(n);
  for (auto& v : f) v = rng.uniform() < p_plus ? 1.0 : -1.0;
  return f;
}

struct Gas {
  std::vector<double> x, y, vx, vy;
};

// Uniform random positions in [0, L)^2 and Gaussian velocities of variance T per component.
inline Gas random_gas(std::size_t n, double L, std::uint64_t seed, double T = 0.5) {
  Rng rng(seed);
  Gas g;
  g.x.resize(n);
  g.y.resize(n);
  g.vx.resize(n);
  g.vy.resize(n);
  const double sd = std::sqrt(T);
  for (std::size_t i = 0; i < n; ++i) {
    g.x[i] = rng.uniform() * L;
    g.y[i] = rng.uniform() * L;
    g.vx[i] = sd * gaussian(rng);
    g.vy[i] = sd * gaussian(rng);
  }
  return g;
}

// A fresh directory granmd_<name>_<pid> under the system temp dir, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              fmt::format("granmd_{}_{}", name, static_cast<long>(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Runs `f`, expects an InputError whose message contains every string in `parts`.
template <class F>
void expect_input_error(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected granmd::InputError";
  } catch (const granmd::InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message '" << msg << "' lacks '" << p << "'";
  }
}

}  // namespace granmd::analysis::testing
