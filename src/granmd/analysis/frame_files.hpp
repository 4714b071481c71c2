#pragma once
// Frame files (analysis/frame_<step>.h5) of either dimension: written by frame_tables and read
// back by walking frame_schema.hpp; defined in frame_files.cpp.
//
// A 3D frame file holds the 2D file's tables with the 3D words (M^3, <v^2>/3, ...), the scalar
// frame/dimension = 3 and velocity/stats/kurtosis_z; u/correlation has mean_x, mean_y, mean_z;
// its `vortices` group holds no number, only the attribute measured = "no" and the reason
// (VorticesNotMeasured). A frame file without frame/dimension is 2D.
#include <cstdint>
#include <filesystem>
#include <span>

#include "granmd/analysis/frame_analysis.hpp"

namespace granmd::analysis {

// Writes one frame's tables (frame_tables) to `file`, with the step as a file attribute.
template <int D>
void write_frame_file(const std::filesystem::path& file, const FrameResult<D>& frame,
                      std::int64_t step);

// One frame of either dimension analysed and written to `file`: positions and velocities in id
// order (z and vz empty in 2D; `dimension` says which), in the box [0, L)^d, lattice M (0: the
// analysis's own). The in-situ observer and the post-hoc analyses call this.
void write_analysed_frame(const std::filesystem::path& file, const FrameAnalysis& analyse,
                          int dimension, std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<const double> vx,
                          std::span<const double> vy, std::span<const double> vz, double L, int M,
                          double time, std::int64_t step);

// A frame file read back: the frame as far as the file stores it (no grid, maps, vortex charges,
// cluster labels or timings).
template <int D>
struct FrameFile {
  std::filesystem::path file;
  std::int64_t step = 0;
  FrameResult<D> frame;
};
// Throws InputError naming the file if it is not a frame file of dimension D (a 2D file where a
// 3D frame is expected, or the other way round, included).
template <int D>
FrameFile<D> read_frame_file(const std::filesystem::path& file);

// 2 or 3: the dimension of the frame in `file` (frame/dimension, 2 when absent). Throws
// InputError naming the file if it cannot be read or states another dimension.
int frame_file_dimension(const std::filesystem::path& file);

}  // namespace granmd::analysis
