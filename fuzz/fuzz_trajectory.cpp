// Fuzz target for the trajectory readers, one executable per format (GRANMD_FUZZ_FORMAT, set by
// cmake/fuzz.cmake): fuzz_gsd, fuzz_h5md, fuzz_lammps_data, fuzz_lammps_dump, and fuzz_detect,
// which tells the format from the bytes as `granmd analyze FILE` does (and so also meets the
// refusals of XYZ, compressed and binary files). Each input is opened as a TrajectorySource (which
// reads its frame index and times), and its first, second and last frames are decoded into
// states: every per-frame path, without reading a long file whole.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "granmd/io/trajectory_source.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmd;
  const auto& path = fuzz::write_input(data, size, GRANMD_FUZZ_SUFFIX);
  fuzz::expect_clean_refusal([&] {
    TrajectorySource source(path, GRANMD_FUZZ_FORMAT);
    const std::size_t n = source.frames();
    for (std::size_t k : {std::size_t{0}, std::size_t{1}, n - 1}) {
      if (k >= n) continue;
      const ParticleState s = source.frame(k);
      (void)s;
    }
  });
  return 0;
}
