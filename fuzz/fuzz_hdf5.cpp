// Structure-aware fuzz targets of the HDF5 readers (hdf5_mutator.hpp says why and how):
// fuzz_h5md_content reads the mutated file as an H5MD trajectory (TrajectorySource: frame index,
// times, the first, second and last frames), fuzz_checkpoint_content as a checkpoint
// (read_checkpoint, which validates every dataset it restores). GRANMD_FUZZ_KIND is "h5md" or
// "checkpoint" (cmake/fuzz.cmake), the folder of fuzz/hdf5-bases/ the base files come from.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "fuzz_input.hpp"
#include "granmd/io/checkpoint.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "hdf5_mutator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmd;
  static const auto bases = fuzz::base_files(GRANMD_FUZZ_KIND);
  const auto& path = fuzz::input_path(".h5");
  fuzz::write_mutated(std::span<const std::uint8_t>(data, size), bases, path);
  fuzz::expect_clean_refusal([&] {
    if constexpr (std::string_view(GRANMD_FUZZ_KIND) == "checkpoint") {
      (void)read_checkpoint(path);
    } else {
      TrajectorySource source(path, TrajectoryFormat::h5md);
      const std::size_t n = source.frames();
      for (std::size_t k : {std::size_t{0}, std::size_t{1}, n - 1})
        if (k < n) (void)source.frame(k);
    }
  });
  return 0;
}
