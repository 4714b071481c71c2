#pragma once
// Internal to the io module: the group names of granmd's H5MD layout (docs/file-formats.md),
// shared by the trajectory writer (h5md.cpp) and reader (h5md_reader.cpp).
#include <string>
#include <string_view>

namespace granmd::h5md_layout {

constexpr const char* kPosition = "particles/all/position";
constexpr const char* kVelocity = "particles/all/velocity";
constexpr const char* kImage = "particles/all/image";
constexpr const char* kBox = "particles/all/box";
constexpr const char* kDissipated = "observables/dissipated_energy";

inline std::string join(std::string_view group, std::string_view name) {
  return std::string(group) + "/" + std::string(name);
}

}  // namespace granmd::h5md_layout
