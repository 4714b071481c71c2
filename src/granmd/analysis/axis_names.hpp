#pragma once
// Names of the Cartesian components, as the input arrays are called in error messages (the
// generic D-dimensional kernels name their d-th input like the 2D functions name theirs).
#include <array>
#include <string_view>

namespace granmd::analysis::detail {

inline constexpr std::array<std::string_view, 3> kPositionNames{"x", "y", "z"};
inline constexpr std::array<std::string_view, 3> kVelocityNames{"vx", "vy", "vz"};

}  // namespace granmd::analysis::detail
