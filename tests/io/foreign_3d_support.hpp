#pragma once
// Shared by the 3D foreign-frame tests (test_foreign_3d.cpp, test_foreign_3d_h5md_gsd.cpp):
// the LAMMPS-written 3D data fixture, the checks every 3D state read from another writer must
// pass, and the fixture class both files' TEST_F use (one class, so gtest sees one test suite).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "granmd/core/particle_state.hpp"
#include "io_test_support.hpp"

namespace granmd::test {

inline const fs::path kDir = fs::path(GRANMD_SOURCE_DIR) / "tests/io/data/lammps3d";
inline const fs::path kData = kDir / "gas3d.data";

// Folds u into [0, L) by whole boxes, counted in `image` (the expectation, written with a plain
// floor division rather than the reader's Box::wrap).
inline double folded(double u, double L, std::int64_t& image) {
  const double boxes = std::floor(u / L);
  image += static_cast<std::int64_t>(boxes);
  return u - boxes * L;
}

inline void expect_3d(const ParticleState& s, std::size_t n, double L) {
  EXPECT_EQ(s.dimension, 3);
  ASSERT_EQ(s.size(), n);
  EXPECT_EQ(s.box.length, L);
  ASSERT_EQ(s.z.size(), n);
  ASSERT_EQ(s.vz.size(), n);
  ASSERT_EQ(s.fz.size(), n);
  ASSERT_EQ(s.image_z.size(), n);
  EXPECT_TRUE(s.has_images());
  for (std::size_t k = 0; k < n; ++k) {
    EXPECT_EQ(s.id[k], static_cast<std::int64_t>(k));
    EXPECT_EQ(s.fx[k], 0.0);
    EXPECT_EQ(s.fz[k], 0.0);
    for (double c : {s.x[k], s.y[k], s.z[k]}) {
      EXPECT_GE(c, 0.0) << k;
      EXPECT_LT(c, L) << k;
    }
  }
}

class Foreign3dTest : public IoTest {
 protected:
  // The data fixture with lines replaced (1-based numbers).
  fs::path edited(const std::string& name, const std::map<std::size_t, std::string>& replace) {
    std::vector<std::string> lines = lines_of(kData);
    for (const auto& [number, text] : replace) lines.at(number - 1) = text;
    std::string out;
    for (const std::string& l : lines) out += l + "\n";
    const fs::path p = file(name);
    write_bytes(p, out);
    return p;
  }
};

}  // namespace granmd::test
