#include "granmd/io/lammps_data_writer.hpp"

#include <fmt/format.h>

#include <iterator>
#include <limits>
#include <stdexcept>
#include <vector>

#include "granmd/io/atomic_file.hpp"
#include "granmd/io/lammps_data.hpp"

namespace granmd {

std::string lammps_data_text(const ParticleState& state, std::string_view version,
                             std::string_view source) {
  const std::size_t n = state.size();
  if (n == 0) throw std::invalid_argument("lammps_data_text: no particles");
  const bool three = state.dimension == 3;
  // Memory order -> id order (LAMMPS does not need it, but a file in id order reads and diffs
  // well).
  constexpr std::size_t kUnset = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> slot(n, kUnset);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = state.id[i];
    if (id < 0 || static_cast<std::size_t>(id) >= n || slot[id] != kUnset)
      throw std::invalid_argument(fmt::format(
          "lammps_data_text: ids are not a permutation of 0..{} (id {} at {})", n - 1, id, i));
    slot[id] = i;
  }
  const bool images = state.has_images();
  const double L = state.box.length;
  fmt::memory_buffer out;
  auto put = std::back_inserter(out);
  fmt::format_to(put,
                 "LAMMPS data file from granmd {}: {}, step {}, t = {} tau (units lj: sigma = R1, "
                 "epsilon = eps, m = 1; dimension {})\n\n",
                 version, source, state.step, state.time, three ? 3 : 2);
  fmt::format_to(put, "{} atoms\n1 atom types\n\n", n);
  // A 2D LAMMPS run (`dimension 2`) needs zlo < 0 < zhi with every z = 0: the default slab
  // -0.5 0.5 that LAMMPS itself writes for 2D boxes.
  fmt::format_to(put, "0 {} xlo xhi\n0 {} ylo yhi\n{} zlo zhi\n\n", L, L,
                 three ? fmt::format("0 {}", L) : std::string("-0.5 0.5"));
  fmt::format_to(put, "Masses\n\n1 1\n\nAtoms # atomic\n\n");
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = slot[k];
    const int ix = images ? state.image_x[i] : 0, iy = images ? state.image_y[i] : 0;
    if (three)
      fmt::format_to(put, "{} 1 {} {} {} {} {} {}\n", k + 1, state.x[i], state.y[i], state.z[i], ix,
                     iy, images ? state.image_z[i] : 0);
    else
      fmt::format_to(put, "{} 1 {} {} 0 {} {} 0\n", k + 1, state.x[i], state.y[i], ix, iy);
  }
  fmt::format_to(put, "\nVelocities\n\n");
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = slot[k];
    fmt::format_to(put, "{} {} {} {}\n", k + 1, state.vx[i], state.vy[i],
                   three ? state.vz[i] : 0.0);
  }
  return fmt::to_string(out);
}

void write_lammps_data(const std::filesystem::path& path, const ParticleState& state,
                       std::string_view version, std::string_view source) {
  write_text_atomically(path, lammps_data_text(state, version, source));
}

void LammpsDataFormat::write_state(const std::filesystem::path& path, const ParticleState& state,
                                   const TrajectoryMetadata& metadata, std::string_view source) {
  write_lammps_data(path, state, metadata.version, source);
}

}  // namespace granmd
