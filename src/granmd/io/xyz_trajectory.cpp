#include "granmd/io/xyz_trajectory.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>

#include "granmd/io/atomic_file.hpp"

namespace granmd {
namespace {

[[noreturn]] void throw_errno(const std::filesystem::path& file, const char* what) {
  throw std::system_error(errno, std::generic_category(), file.string() + ": " + what);
}

constexpr std::size_t kUnset = std::numeric_limits<std::size_t>::max();

}  // namespace

XyzTrajectoryWriter::XyzTrajectoryWriter() = default;
XyzTrajectoryWriter::~XyzTrajectoryWriter() = default;
XyzTrajectoryWriter::XyzTrajectoryWriter(XyzTrajectoryWriter&&) noexcept = default;
XyzTrajectoryWriter& XyzTrajectoryWriter::operator=(XyzTrajectoryWriter&&) noexcept = default;

void XyzTrajectoryWriter::open(const std::filesystem::path& path, std::size_t n_particles,
                               double box_length, std::span<const ParticleState> initial_frames) {
  if (is_open()) throw std::logic_error("XyzTrajectoryWriter::open: already open");
  if (n_particles == 0) throw std::invalid_argument("XyzTrajectoryWriter::open: no particles");
  if (!(std::isfinite(box_length) && box_length > 0))
    throw std::invalid_argument("XyzTrajectoryWriter::open: box length must be positive");
  path_ = path;
  partial_ = partial_path(path);
  writing_ = temporary_path(partial_);
  n_ = n_particles;
  box_length_ = box_length;
  frames_ = 0;
  slot_.assign(n_particles, kUnset);
  file_.reset(std::fopen(writing_.c_str(), "wb"));
  if (!file_) throw_errno(writing_, "cannot create");
  try {
    for (const ParticleState& frame : initial_frames) append(frame);
    commit_file(writing_, partial_);  // the stream keeps writing to the renamed file
    writing_ = partial_;
  } catch (...) {
    file_.reset();
    std::error_code ignored;
    std::filesystem::remove(writing_, ignored);
    throw;
  }
}

void XyzTrajectoryWriter::append(const ParticleState& state) {
  if (!is_open()) throw std::logic_error("XyzTrajectoryWriter::append: not open");
  const std::size_t n = state.size();
  if (n != n_ || state.y.size() != n || state.vx.size() != n || state.vy.size() != n ||
      state.id.size() != n)
    throw std::invalid_argument(fmt::format(
        "XyzTrajectoryWriter::append: the state has {} particles, the trajectory {}", n, n_));
  if (state.box.length != box_length_)
    throw std::invalid_argument(
        fmt::format("XyzTrajectoryWriter::append: box length {} differs from the trajectory's {}",
                    state.box.length, box_length_));
  std::fill(slot_.begin(), slot_.end(), kUnset);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = state.id[i];
    if (id < 0 || static_cast<std::size_t>(id) >= n || slot_[id] != kUnset)
      throw std::invalid_argument(fmt::format(
          "XyzTrajectoryWriter::append: ids are not a permutation of 0..{} (id {} at {})", n - 1,
          id, i));
    slot_[id] = i;
  }

  fmt::memory_buffer out;
  auto put = std::back_inserter(out);
  // "{}" is the shortest text that reads back to the same double. 2D: the cell's third vector
  // is 1 and not periodic (a slab for the viewers); 3D: the cube, periodic in z too.
  const bool three = state.dimension == 3;
  const std::string c = fmt::format("{}", three ? box_length_ : 1.0);
  fmt::format_to(put,
                 "{}\nLattice=\"{} 0 0 0 {} 0 0 0 {}\" "
                 "Properties=species:S:1:pos:R:3:velo:R:3:momenta:R:3:id:I:1 "
                 "Time={} Step={} dissipated_energy={} pbc=\"T T {}\"\n",
                 n, box_length_, box_length_, c, state.time, state.step, state.dissipated,
                 three ? "T" : "F");
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = slot_[k];
    // momenta = m v with m = 1 (ASE's column: atoms.get_velocities() and the kinetic energy come
    // from it; species X has mass 1 there); velo for OVITO, which reads velocities by that name
    if (three)
      fmt::format_to(put, "X {} {} {} {} {} {} {} {} {} {}\n", state.x[i], state.y[i], state.z[i],
                     state.vx[i], state.vy[i], state.vz[i], state.vx[i], state.vy[i], state.vz[i],
                     k);
    else
      fmt::format_to(put, "X {} {} 0 {} {} 0 {} {} 0 {}\n", state.x[i], state.y[i], state.vx[i],
                     state.vy[i], state.vx[i], state.vy[i], k);
  }
  if (std::fwrite(out.data(), 1, out.size(), file_.get()) != out.size() ||
      std::fflush(file_.get()) != 0)
    throw_errno(writing_, "cannot write");
  ++frames_;
}

void XyzTrajectoryWriter::close() {
  if (!is_open()) return;
  if (std::fclose(file_.release()) != 0) throw_errno(partial_, "cannot write");
  commit_file(partial_, path_);
}

}  // namespace granmd
