#include "granmd/io/h5md.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numeric>
#include <span>
#include <stdexcept>
#include <string_view>

#include "granmd/core/units.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/h5md_layout.hpp"
#include "granmd/io/hdf5_handle.hpp"

// The writer; the reader is in h5md_reader.cpp.
namespace granmd {
namespace {
using namespace h5md_layout;
}  // namespace

// ---- Writer ----

struct H5mdTrajectoryWriter::Impl {
  std::size_t n = 0;
  std::size_t d = 2;        // components per particle in the file
  int state_dimension = 2;  // of the states appended (2 with d = 3: metadata.flat_z_edge)
  std::vector<double> positions, velocities;  // one frame in id order, [N, d] row-major
  std::vector<int> images;                    // the frame's image counts, [N, d]
  // The file is declared before the datasets so that it is destroyed (closed) after them.
  h5::Handle file;
  h5::Handle step, time, position, velocity, image, dissipated;
  h5::Handle edges;               // flat_z_edge: box/edges/value, [frames, 3]; else not used
  std::vector<double> box_edges;  // the edges of every frame

  void close_datasets() {
    for (h5::Handle* h : {&step, &time, &position, &velocity, &image, &dissipated, &edges})
      h->reset();
  }
};

H5mdTrajectoryWriter::H5mdTrajectoryWriter() : TrajectoryWriter("H5mdTrajectoryWriter") {}
H5mdTrajectoryWriter::~H5mdTrajectoryWriter() = default;

std::unique_ptr<TrajectoryWriter> H5mdFormat::writer() {
  return std::make_unique<H5mdTrajectoryWriter>();
}

void H5mdTrajectoryWriter::check_open(std::size_t, const TrajectoryMetadata& metadata) const {
  if (metadata.flat_z_edge != 0.0 &&
      !(metadata.dimension == 2 && std::isfinite(metadata.flat_z_edge) && metadata.flat_z_edge > 0))
    throw std::invalid_argument(
        "H5mdTrajectoryWriter::open: flat_z_edge must be positive, for a 2D system");
}

void H5mdTrajectoryWriter::create(const std::filesystem::path& building, std::size_t n_particles,
                                  double box_length, const TrajectoryMetadata& metadata) {
  const bool flat = metadata.flat_z_edge != 0.0;
  impl_ = std::make_unique<Impl>();
  Impl& w = *impl_;
  w.n = n_particles;
  w.state_dimension = metadata.dimension;
  w.d = flat ? 3 : static_cast<std::size_t>(metadata.dimension);
  w.positions.resize(w.d * n_particles);
  w.velocities.resize(w.d * n_particles);
  w.images.resize(w.d * n_particles);
  w.file = h5::create_file(building);
  const hid_t f = w.file.get();
  using I64 = h5::TypeOf<std::int64_t>;
  using F64 = h5::TypeOf<double>;

  const std::array<int, 2> version{1, 1};
  h5::create_group(f, "h5md");
  h5::write_attribute<int>(f, "h5md", "version", version);
  h5::create_group(f, "h5md/author");
  h5::write_string_attribute(f, "h5md/author", "name",
                             metadata.author.empty() ? "unknown" : metadata.author);
  h5::create_group(f, "h5md/creator");
  h5::write_string_attribute(f, "h5md/creator", "name", flat ? kFlatCreator : "granmd");
  h5::write_string_attribute(f, "h5md/creator", "version", metadata.version);

  h5::create_group(f, kBox);
  h5::write_attribute<int>(f, kBox, "dimension", static_cast<int>(w.d));
  std::vector<std::string> boundary(w.d, "periodic");
  w.box_edges.assign(w.d, box_length);
  if (flat) {
    // z is not a direction of the system: no boundary there, and an edge only so that the
    // box is a box (a zero edge makes the cell singular for MDAnalysis and OVITO).
    boundary[2] = "none";
    w.box_edges[2] = metadata.flat_z_edge;
  }
  h5::write_string_attribute(f, kBox, "boundary", boundary);
  // MDAnalysis reads the box of a frame from box/edges/value only (a time-dependent element),
  // so the flat flavour writes it so, sampled with the positions; granmd's layout keeps the
  // fixed dataset (its box never changes).
  if (!flat) h5::write_dataset(f, join(kBox, "edges"), w.box_edges);
  // Identity and kind of each row, fixed in time (H5MD's id and species elements): row k is
  // particle id k, and every disk is of the one species 0.
  std::vector<std::int64_t> ids(n_particles);
  std::iota(ids.begin(), ids.end(), std::int64_t{0});
  h5::write_dataset<std::int64_t>(f, "particles/all/id", ids);
  h5::write_dataset<int>(f, "particles/all/species", std::vector<int>(n_particles, 0));
  // The hard-core diameter (potential.r1: the contact distance of two cores), for viewers that
  // draw disks; a fixed element in R1.
  h5::write_dataset(f, "particles/all/diameter",
                    std::vector<double>(n_particles, metadata.diameter));
  h5::write_string_attribute(f, "particles/all/diameter", "unit", units::kLength);

  // Position, image, velocity and W are sampled together, so they share one step and one time
  // dataset through hard links (allowed by H5MD; h5py sees ordinary datasets).
  const std::array<hsize_t, 2> frame{n_particles, w.d};
  w.step = h5::create_series(f, join(kPosition, "step"), I64::file(), {});
  w.time = h5::create_series(f, join(kPosition, "time"), F64::file(), {});
  w.position = h5::create_series(f, join(kPosition, "value"), F64::file(), frame);
  for (const char* element : {kVelocity, kImage, kDissipated})
    for (const char* shared : {"step", "time"})
      h5::hard_link(f, join(kPosition, shared), join(element, shared));
  w.velocity = h5::create_series(f, join(kVelocity, "value"), F64::file(), frame);
  // H5MD's image element: the periodic images crossed, so that position + image * edges is
  // the unwrapped position (for displacements and the MSD).
  w.image = h5::create_series(f, join(kImage, "value"), h5::TypeOf<int>::file(), frame);
  w.dissipated = h5::create_series(f, join(kDissipated, "value"), F64::file(), {});
  const std::string box_edges = join(kBox, "edges");
  if (flat) {
    w.edges =
        h5::create_series(f, join(box_edges, "value"), F64::file(), std::array<hsize_t, 1>{3});
    for (const char* shared : {"step", "time"})
      h5::hard_link(f, join(kPosition, shared), join(box_edges, shared));
  }
  // H5MD units module: declared under h5md/modules, then a `unit` attribute on each value, in
  // granmd's units (core/units.hpp, the one statement of them); steps are counts, no unit.
  h5::create_group(f, "h5md/modules/units");
  h5::write_attribute<int>(f, "h5md/modules/units", "version", std::array<int, 2>{1, 0});
  h5::write_string_attribute(f, "h5md/modules/units", "system", units::kStatement);
  // The flat flavour is for MDAnalysis, which refuses a unit it does not know (R1, tau: a
  // RuntimeError) on position, velocity, time and box edges: those go without `unit` (open it
  // with convert_units=False); the units statement above still says what they are.
  if (!flat)
    for (const auto& [object, unit] :
         {std::pair{join(kPosition, "value"), units::kLength}, std::pair{box_edges, units::kLength},
          std::pair{join(kVelocity, "value"), units::kVelocity},
          std::pair{join(kPosition, "time"), units::kTime}})
      h5::write_string_attribute(f, object, "unit", unit);
  h5::write_string_attribute(f, join(kDissipated, "value"), "unit", units::kEnergy);

  h5::write_string_dataset(f, "parameters/config_toml", metadata.config_toml);
  h5::write_attribute<std::uint64_t>(f, "parameters", "seed", metadata.seed);
  h5::write_string_attribute(f, "parameters", "version", metadata.version);
  h5::write_string_attribute(f, "parameters", "git_revision", metadata.git_revision);
}

void H5mdTrajectoryWriter::write_frame(const ParticleState& state,
                                       std::span<const std::size_t> slot) {
  Impl& w = *impl_;
  // A state without image counts (built by hand) has crossed nothing.
  const bool images = state.has_images();
  for (std::size_t id = 0; id < w.n; ++id) {
    const std::size_t i = slot[id];
    const std::size_t k = w.d * id;
    w.positions[k] = state.x[i];
    w.positions[k + 1] = state.y[i];
    w.velocities[k] = state.vx[i];
    w.velocities[k + 1] = state.vy[i];
    w.images[k] = images ? state.image_x[i] : 0;
    w.images[k + 1] = images ? state.image_y[i] : 0;
    if (w.state_dimension == 3) {
      w.positions[k + 2] = state.z[i];
      w.velocities[k + 2] = state.vz[i];
      w.images[k + 2] = images ? state.image_z[i] : 0;
    } else if (w.d == 3) {  // a flat system in a 3D box: the plane z = 0
      w.positions[k + 2] = 0.0;
      w.velocities[k + 2] = 0.0;
      w.images[k + 2] = 0;
    }
  }
  // Values first, step/time last: a frame counts once its step is there.
  h5::append<double>(w.position, w.positions);
  h5::append<double>(w.velocity, w.velocities);
  h5::append<int>(w.image, w.images);
  h5::append<double>(w.dissipated, std::span<const double>(&state.dissipated, 1));
  if (w.edges) h5::append<double>(w.edges, w.box_edges);
  h5::append<double>(w.time, std::span<const double>(&state.time, 1));
  h5::append<std::int64_t>(w.step, std::span<const std::int64_t>(&state.step, 1));
  // Hand the frame to the operating system now, so that it survives a crash of the run.
  h5::flush_file(w.file);
}

void H5mdTrajectoryWriter::flush_created() { h5::flush_file(impl_->file); }

void H5mdTrajectoryWriter::finish() {
  impl_->close_datasets();
  h5::close_file(impl_->file);
}

void H5mdTrajectoryWriter::abandon() {
  if (!impl_) return;
  impl_->close_datasets();
  impl_->file.reset();
}

// ---- The registry's reader (h5md_reader.hpp) ----------------------------------------------------

namespace {

class H5mdReader final : public IndexedTrajectoryReader {
 public:
  explicit H5mdReader(const std::filesystem::path& path)
      : IndexedTrajectoryReader(path, times(path), h5md_records_times(path)) {}
  ParticleState frame(std::size_t k) const override {
    return read_h5md_frame(path_, static_cast<int>(k));
  }

 private:
  // The frame count first: it refuses a count past INT_MAX before one time per frame is allocated.
  static std::vector<double> times(const std::filesystem::path& path) {
    (void)h5md_frame_count(path);
    return h5md_frame_times(path);
  }
};

}  // namespace

std::unique_ptr<TrajectoryReader> H5mdFormat::reader(const std::filesystem::path& path) {
  return std::make_unique<H5mdReader>(path);
}

bool H5mdFormat::detect(const FileHead& head) {
  // HDF5's signature is at offset 0 for every file granmd and LAMMPS write (HDF5 also allows
  // 512, 1024, ... after a user block; h5py and these writers do not make one).
  return head.bytes == std::string_view("\x89HDF\r\n\x1a\n", 8);
}

}  // namespace granmd
