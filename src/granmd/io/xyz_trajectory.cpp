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

}  // namespace

XyzTrajectoryWriter::XyzTrajectoryWriter() : TrajectoryWriter("XyzTrajectoryWriter") {}
XyzTrajectoryWriter::~XyzTrajectoryWriter() = default;

std::unique_ptr<TrajectoryWriter> XyzFormat::writer() {
  return std::make_unique<XyzTrajectoryWriter>();
}

bool XyzFormat::detect(const FileHead& head) {
  const std::string_view line = head.first_line;
  const bool count_line =
      !line.empty() && line.find_first_not_of(" \t\r0123456789") == std::string_view::npos;
  return count_line && (head.second_line.find("Lattice=") != std::string_view::npos ||
                        head.second_line.find("Properties=") != std::string_view::npos);
}

void XyzTrajectoryWriter::create(const std::filesystem::path& file, std::size_t, double box_length,
                                 const TrajectoryMetadata&) {
  box_length_ = box_length;
  file_.reset(std::fopen(file.c_str(), "wb"));
  if (!file_) throw_errno(file, "cannot create");
}

void XyzTrajectoryWriter::write_frame(const ParticleState& state,
                                      std::span<const std::size_t> slot) {
  const std::size_t n = slot.size();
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
    const std::size_t i = slot[k];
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
    throw_errno(file_name(), "cannot write");
}

void XyzTrajectoryWriter::finish() {
  if (std::fclose(file_.release()) != 0) throw_errno(file_name(), "cannot write");
}

}  // namespace granmd
