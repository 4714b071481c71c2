#include "granmd/io/h5md.hpp"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <numeric>
#include <span>
#include <stdexcept>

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
  std::filesystem::path path, partial;
  std::size_t n = 0;
  std::size_t d = 2;        // components per particle in the file
  int state_dimension = 2;  // of the states appended (2 with d = 3: metadata.flat_z_edge)
  double box_length = 0.0;
  std::size_t frames = 0;
  std::vector<double> positions, velocities;  // one frame in id order, [N, d] row-major
  std::vector<int> images;                    // the frame's image counts, [N, d]
  std::vector<unsigned char> seen;            // id-permutation check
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

H5mdTrajectoryWriter::H5mdTrajectoryWriter() = default;
H5mdTrajectoryWriter::~H5mdTrajectoryWriter() = default;
H5mdTrajectoryWriter::H5mdTrajectoryWriter(H5mdTrajectoryWriter&&) noexcept = default;
H5mdTrajectoryWriter& H5mdTrajectoryWriter::operator=(H5mdTrajectoryWriter&&) noexcept = default;

bool H5mdTrajectoryWriter::is_open() const { return impl_ && impl_->file; }
std::size_t H5mdTrajectoryWriter::frames() const { return impl_ ? impl_->frames : 0; }

void H5mdTrajectoryWriter::open(const std::filesystem::path& path, std::size_t n_particles,
                                double box_length, const H5mdMetadata& metadata,
                                std::span<const ParticleState> initial_frames) {
  if (is_open()) throw std::logic_error("H5mdTrajectoryWriter::open: already open");
  if (n_particles == 0) throw std::invalid_argument("H5mdTrajectoryWriter::open: no particles");
  if (!(std::isfinite(box_length) && box_length > 0))
    throw std::invalid_argument("H5mdTrajectoryWriter::open: box length must be positive");

  if (metadata.dimension != 2 && metadata.dimension != 3)
    throw std::invalid_argument("H5mdTrajectoryWriter::open: dimension must be 2 or 3");
  const bool flat = metadata.flat_z_edge != 0.0;
  if (flat &&
      !(metadata.dimension == 2 && std::isfinite(metadata.flat_z_edge) && metadata.flat_z_edge > 0))
    throw std::invalid_argument(
        "H5mdTrajectoryWriter::open: flat_z_edge must be positive, for a 2D system");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->partial = partial_path(path);
  impl->n = n_particles;
  impl->state_dimension = metadata.dimension;
  impl->d = flat ? 3 : static_cast<std::size_t>(metadata.dimension);
  impl->box_length = box_length;
  impl->positions.resize(impl->d * n_particles);
  impl->velocities.resize(impl->d * n_particles);
  impl->images.resize(impl->d * n_particles);
  impl->seen.resize(n_particles);
  // Built under a temporary name and renamed to "<path>.partial" only once the frames carried
  // over from an earlier leg are in it: a stale .partial from that leg is replaced whole, never
  // truncated first (a kill in between would lose its frames).
  const std::filesystem::path building = temporary_path(impl->partial);
  try {
    impl->file = h5::create_file(building);
    const hid_t f = impl->file.get();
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
    h5::write_attribute<int>(f, kBox, "dimension", static_cast<int>(impl->d));
    std::vector<std::string> boundary(impl->d, "periodic");
    impl->box_edges.assign(impl->d, box_length);
    if (flat) {
      // z is not a direction of the system: no boundary there, and an edge only so that the
      // box is a box (a zero edge makes the cell singular for MDAnalysis and OVITO).
      boundary[2] = "none";
      impl->box_edges[2] = metadata.flat_z_edge;
    }
    h5::write_string_attribute(f, kBox, "boundary", boundary);
    // MDAnalysis reads the box of a frame from box/edges/value only (a time-dependent element),
    // so the flat flavour writes it so, sampled with the positions; granmd's layout keeps the
    // fixed dataset (its box never changes).
    if (!flat) h5::write_dataset(f, join(kBox, "edges"), impl->box_edges);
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
    const std::array<hsize_t, 2> frame{n_particles, impl->d};
    impl->step = h5::create_series(f, join(kPosition, "step"), I64::file(), {});
    impl->time = h5::create_series(f, join(kPosition, "time"), F64::file(), {});
    impl->position = h5::create_series(f, join(kPosition, "value"), F64::file(), frame);
    for (const char* element : {kVelocity, kImage, kDissipated})
      for (const char* shared : {"step", "time"})
        h5::hard_link(f, join(kPosition, shared), join(element, shared));
    impl->velocity = h5::create_series(f, join(kVelocity, "value"), F64::file(), frame);
    // H5MD's image element: the periodic images crossed, so that position + image * edges is
    // the unwrapped position (for displacements and the MSD).
    impl->image = h5::create_series(f, join(kImage, "value"), h5::TypeOf<int>::file(), frame);
    impl->dissipated = h5::create_series(f, join(kDissipated, "value"), F64::file(), {});
    const std::string box_edges = join(kBox, "edges");
    if (flat) {
      impl->edges =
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
      for (const auto& [object, unit] : {std::pair{join(kPosition, "value"), units::kLength},
                                         std::pair{box_edges, units::kLength},
                                         std::pair{join(kVelocity, "value"), units::kVelocity},
                                         std::pair{join(kPosition, "time"), units::kTime}})
        h5::write_string_attribute(f, object, "unit", unit);
    h5::write_string_attribute(f, join(kDissipated, "value"), "unit", units::kEnergy);

    h5::write_string_dataset(f, "parameters/config_toml", metadata.config_toml);
    h5::write_attribute<std::uint64_t>(f, "parameters", "seed", metadata.seed);
    h5::write_string_attribute(f, "parameters", "version", metadata.version);
    h5::write_string_attribute(f, "parameters", "git_revision", metadata.git_revision);
    impl_ = std::move(impl);
    for (const ParticleState& frame : initial_frames) append(frame);
    h5::flush_file(impl_->file);
    commit_file(building, impl_->partial);  // fsync + rename; HDF5 keeps writing through its fd
  } catch (...) {
    // Nothing useful was written: do not leave a stub behind; an older .partial is untouched.
    if (!impl) impl = std::move(impl_);
    impl->close_datasets();
    impl->file.reset();
    std::error_code ignored;
    std::filesystem::remove(building, ignored);
    throw;
  }
}

void H5mdTrajectoryWriter::append(const ParticleState& state) {
  if (!is_open()) throw std::logic_error("H5mdTrajectoryWriter::append: not open");
  Impl& w = *impl_;
  const std::size_t n = state.size();
  if (n != w.n || state.y.size() != n || state.vx.size() != n || state.vy.size() != n ||
      state.id.size() != n)
    throw std::invalid_argument(fmt::format(
        "H5mdTrajectoryWriter::append: the state has {} particles, the trajectory {}", n, w.n));
  if (state.dimension != w.state_dimension)
    throw std::invalid_argument(
        fmt::format("H5mdTrajectoryWriter::append: a {}D state for a {}D trajectory",
                    state.dimension, w.state_dimension));
  if (state.box.length != w.box_length)
    throw std::invalid_argument(
        fmt::format("H5mdTrajectoryWriter::append: box length {} differs from the trajectory's {}",
                    state.box.length, w.box_length));

  // A state without image counts (built by hand) has crossed nothing.
  const bool images = state.has_images();
  // Scatter memory order -> id order, checking that ids are a permutation of 0..N-1.
  std::fill(w.seen.begin(), w.seen.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = state.id[i];
    if (id < 0 || static_cast<std::size_t>(id) >= n || w.seen[id])
      throw std::invalid_argument(fmt::format(
          "H5mdTrajectoryWriter::append: ids are not a permutation of 0..{} (id {} at {})", n - 1,
          id, i));
    w.seen[id] = 1;
    const std::size_t k = w.d * static_cast<std::size_t>(id);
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
  ++w.frames;
}

void H5mdTrajectoryWriter::close() {
  if (!is_open()) return;
  impl_->close_datasets();
  h5::close_file(impl_->file);
  commit_file(impl_->partial, impl_->path);
}

}  // namespace granmd
