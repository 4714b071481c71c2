#include "granmd/analysis/run_reduction.hpp"

#include <stdexcept>
#include <string>

namespace granmd::analysis {

void write_frame_file(const std::filesystem::path& file, const FrameResult& frame,
                      std::int64_t step) {
  write_hdf5(file, frame_tables(frame), {{"step", std::to_string(step)}});
}

// TRANSITIONAL (replaced this session by the run reduction).
void reduce_run_directory(const std::filesystem::path&) {}
void reduce_ensemble(const std::vector<std::filesystem::path>&, const std::filesystem::path&) {
  throw std::runtime_error("ensemble reduction not built yet");
}

}  // namespace granmd::analysis
