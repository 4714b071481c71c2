#include "granmd/io/trajectory_writer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "granmd/io/atomic_file.hpp"

namespace granmd {
namespace {
constexpr std::size_t kUnset = std::numeric_limits<std::size_t>::max();
}  // namespace

TrajectoryWriter::~TrajectoryWriter() = default;

void TrajectoryWriter::open(const std::filesystem::path& path, std::size_t n_particles,
                            double box_length, const TrajectoryMetadata& metadata,
                            std::span<const ParticleState> initial_frames) {
  if (open_) throw std::logic_error(fmt::format("{}::open: already open", name_));
  if (n_particles == 0) throw std::invalid_argument(fmt::format("{}::open: no particles", name_));
  if (!(std::isfinite(box_length) && box_length > 0))
    throw std::invalid_argument(fmt::format("{}::open: box length must be positive", name_));
  if (metadata.dimension != 2 && metadata.dimension != 3)
    throw std::invalid_argument(fmt::format("{}::open: dimension must be 2 or 3", name_));
  check_open(n_particles, metadata);
  path_ = path;
  const std::filesystem::path partial = partial_path(path);
  writing_ = temporary_path(partial);
  n_ = n_particles;
  box_length_ = box_length;
  dimension_ = metadata.dimension;
  frames_ = 0;
  slot_.assign(n_particles, kUnset);
  try {
    create(writing_, n_particles, box_length, metadata);
    open_ = true;
    for (const ParticleState& frame : initial_frames) append(frame);
    flush_created();
    commit_file(writing_, partial);  // fsync + rename; the open descriptor follows the rename
    writing_ = partial;
  } catch (...) {
    // Nothing useful was written: no stub is left behind, and an older .partial is untouched.
    open_ = false;
    abandon();
    std::error_code ignored;
    std::filesystem::remove(writing_, ignored);
    throw;
  }
}

void TrajectoryWriter::append(const ParticleState& state) {
  if (!open_) throw std::logic_error(fmt::format("{}::append: not open", name_));
  const std::size_t n = state.size();
  if (n != n_ || state.y.size() != n || state.vx.size() != n || state.vy.size() != n ||
      state.id.size() != n)
    throw std::invalid_argument(
        fmt::format("{}::append: the state has {} particles, the trajectory {}", name_, n, n_));
  if (state.dimension != dimension_)
    throw std::invalid_argument(fmt::format("{}::append: a {}D state for a {}D trajectory", name_,
                                            state.dimension, dimension_));
  if (state.box.length != box_length_)
    throw std::invalid_argument(
        fmt::format("{}::append: box length {} differs from the trajectory's {}", name_,
                    state.box.length, box_length_));
  check_frame(state);
  // Memory order -> id order, checking that the ids are a permutation of 0..N-1.
  std::fill(slot_.begin(), slot_.end(), kUnset);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = state.id[i];
    if (id < 0 || static_cast<std::size_t>(id) >= n || slot_[id] != kUnset)
      throw std::invalid_argument(fmt::format(
          "{}::append: ids are not a permutation of 0..{} (id {} at {})", name_, n - 1, id, i));
    slot_[id] = i;
  }
  write_frame(state, slot_);
  ++frames_;
}

void TrajectoryWriter::close() {
  if (!open_) return;
  open_ = false;
  finish();
  commit_file(writing_, path_);
}

}  // namespace granmd
