#include "granmd/io/h5md.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <map>
#include <span>
#include <stdexcept>

#include "granmd/core/error.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/hdf5_handle.hpp"

namespace granmd {
namespace {

// Group names of the layout (docs/file-formats.md).
constexpr const char* kPosition = "particles/all/position";
constexpr const char* kVelocity = "particles/all/velocity";
constexpr const char* kBox = "particles/all/box";
constexpr const char* kDissipated = "observables/dissipated_energy";

constexpr std::string_view kExpected =
    " (an H5MD 1.1 file with particles/all/{box,position,velocity} is expected)";

std::string join(std::string_view group, std::string_view name) {
  return std::string(group) + "/" + std::string(name);
}

// ---- Reading ----

// A particles/all/<name> element: value is [N, 2] (fixed in time) or [frames, N, 2].
struct Element {
  std::string group;
  h5::Dataset value;
  bool time_dependent = false;
  hsize_t frames = 1;
  hsize_t n = 0;
};

Element open_element(const h5::Reader& reader, const std::string& group) {
  Element e;
  e.group = group;
  e.value = reader.dataset(join(group, "value"), kExpected);
  const h5::Dims& d = e.value.dims;
  if (d.size() == 2 && d[1] == 2) {
    e.n = d[0];
  } else if (d.size() == 3 && d[2] == 2) {
    e.time_dependent = true;
    e.frames = d[0];
    e.n = d[1];
  } else {
    reader.fail(fmt::format("dataset '{}' has shape {}; [N, 2] or [frames, N, 2] is expected "
                            "(granmd is two-dimensional)",
                            e.value.path, h5::format_dims(d)));
  }
  if (e.value.type_class != H5T_FLOAT)
    reader.fail(fmt::format("dataset '{}' does not hold floating-point values; float32 or "
                            "float64 is expected",
                            e.value.path));
  if (e.n == 0) reader.fail(fmt::format("dataset '{}' holds no particles", e.value.path));
  return e;
}

// The values of one frame, [N, 2] row-major.
std::vector<double> read_frame(const h5::Reader& reader, const Element& e, hsize_t frame) {
  if (!e.time_dependent) return reader.read<double>(e.value);
  const std::array<hsize_t, 3> start{frame, 0, 0}, count{1, e.n, 2};
  return reader.read<double>(e.value, start, count);
}

// The element's step or time of every frame. H5MD stores them as a dataset [frames], or as a
// scalar interval with an optional `offset` attribute (value of frame i = offset + i * interval).
// Absent (allowed for time, and for a fixed-in-time element) -> zeros.
template <class T>
std::vector<T> frame_series(const h5::Reader& reader, const Element& e, const std::string& name) {
  const std::string path = join(e.group, name);
  std::vector<T> values(e.frames, T{0});
  if (!e.time_dependent || !reader.has_dataset(path)) return values;
  const h5::Dataset ds = reader.dataset(path);
  if (ds.rank() == 0) {
    const T interval = reader.read<T>(ds).front();
    T offset{0};
    if (reader.has_attribute(path, "offset")) {
      const std::vector<T> o = reader.template read_attribute<T>(path, "offset");
      if (o.size() != 1) reader.fail("attribute 'offset' of '" + path + "' is not one value");
      offset = o.front();
    }
    for (hsize_t i = 0; i < e.frames; ++i) values[i] = offset + static_cast<T>(i) * interval;
    return values;
  }
  if (ds.rank() != 1 || ds.dims[0] != e.frames)
    reader.fail(fmt::format("dataset '{}' has shape {}; [{}] is expected (one entry per frame of "
                            "'{}')",
                            path, h5::format_dims(ds.dims), e.frames, e.value.path));
  return reader.read<T>(ds);
}

hsize_t resolve_frame(const h5::Reader& reader, const Element& e, int frame) {
  const long long frames = static_cast<long long>(e.frames);
  if (frames == 0) reader.fail(fmt::format("dataset '{}' holds no frames", e.value.path));
  const long long index = frame < 0 ? frames + frame : frame;
  if (index < 0 || index >= frames)
    reader.fail(fmt::format("frame {} requested, but dataset '{}' has {} frame(s) (0..{}, or -1 "
                            "for the last)",
                            frame, e.value.path, frames, frames - 1));
  return static_cast<hsize_t>(index);
}

double read_box_length(const h5::Reader& reader) {
  const std::string edges_path = join(kBox, "edges");
  if (reader.has_group(edges_path))
    reader.fail("'" + edges_path + "' is a time-dependent box; granmd needs a fixed square box "
                "(a dataset [L, L])");
  const h5::Dataset edges = reader.dataset(edges_path, kExpected);
  if (reader.has_attribute(kBox, "dimension")) {
    const auto d = reader.read_attribute<std::int64_t>(kBox, "dimension");
    if (d.size() != 1 || d[0] != 2)
      reader.fail(fmt::format("attribute 'dimension' of '{}' is {}; granmd is two-dimensional "
                              "(dimension = 2)",
                              kBox, d.empty() ? std::string("empty") : fmt::format("{}", d[0])));
  }
  if (reader.has_attribute(kBox, "boundary")) {
    const auto b = reader.read_string_attribute(kBox, "boundary");
    const bool periodic =
        b.size() == 2 && std::all_of(b.begin(), b.end(), [](auto& s) { return s == "periodic"; });
    if (!periodic) {
      std::string listed;
      for (const std::string& s : b) listed += (listed.empty() ? "\"" : ", \"") + s + "\"";
      reader.fail(fmt::format("attribute 'boundary' of '{}' is [{}]; granmd needs periodic "
                              "boundaries [\"periodic\", \"periodic\"]",
                              kBox, listed));
    }
  }
  if (edges.rank() != 1 || edges.dims[0] != 2)
    reader.fail(fmt::format("dataset '{}' has shape {}; a two-dimensional box [L, L] is expected",
                            edges_path, h5::format_dims(edges.dims)));
  const std::vector<double> e = reader.read<double>(edges);
  if (!std::isfinite(e[0]) || !std::isfinite(e[1]) || e[0] <= 0 || e[1] <= 0)
    reader.fail(fmt::format("dataset '{}' is [{}, {}]; positive finite box lengths are expected",
                            edges_path, e[0], e[1]));
  if (e[0] != e[1])
    reader.fail(fmt::format("dataset '{}' is [{}, {}], not square; granmd simulates a square box "
                            "[L, L]",
                            edges_path, e[0], e[1]));
  return e[0];
}

// W at the frame: observables/dissipated_energy/value ([frames] or a scalar), 0 if absent.
double read_dissipated(const h5::Reader& reader, const Element& position, hsize_t frame) {
  const std::string path = join(kDissipated, "value");
  if (!reader.has_dataset(path)) return 0.0;
  const h5::Dataset ds = reader.dataset(path);
  if (ds.rank() == 0) return reader.read<double>(ds).front();
  if (ds.rank() != 1 || ds.dims[0] != position.frames)
    reader.fail(fmt::format("dataset '{}' has shape {}; [{}] is expected (one entry per frame)",
                            path, h5::format_dims(ds.dims), position.frames));
  const std::array<hsize_t, 1> start{frame}, count{1};
  return reader.read<double>(ds, start, count).front();
}

}  // namespace

// ---- Writer ----

struct H5mdTrajectoryWriter::Impl {
  std::filesystem::path path, partial;
  std::size_t n = 0;
  double box_length = 0.0;
  std::size_t frames = 0;
  std::vector<double> positions, velocities;  // one frame in id order, [N, 2] row-major
  std::vector<unsigned char> seen;            // id-permutation check
  // The file is declared before the datasets so that it is destroyed (closed) after them.
  h5::Handle file;
  h5::Handle step, time, position, velocity, dissipated;

  void close_datasets() {
    for (h5::Handle* h : {&step, &time, &position, &velocity, &dissipated}) h->reset();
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

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->partial = partial_path(path);
  impl->n = n_particles;
  impl->box_length = box_length;
  impl->positions.resize(2 * n_particles);
  impl->velocities.resize(2 * n_particles);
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
    h5::write_string_attribute(f, "h5md/creator", "name", "granmd");
    h5::write_string_attribute(f, "h5md/creator", "version", metadata.version);

    h5::create_group(f, kBox);
    h5::write_attribute<int>(f, kBox, "dimension", 2);
    h5::write_string_attribute(f, kBox, "boundary",
                               std::vector<std::string>{"periodic", "periodic"});
    h5::write_dataset(f, join(kBox, "edges"), std::vector<double>{box_length, box_length});

    // Position, velocity and W are sampled together, so they share one step and one time
    // dataset through hard links (allowed by H5MD; h5py sees ordinary datasets).
    const std::array<hsize_t, 2> frame{n_particles, 2};
    impl->step = h5::create_series(f, join(kPosition, "step"), I64::file(), {});
    impl->time = h5::create_series(f, join(kPosition, "time"), F64::file(), {});
    impl->position = h5::create_series(f, join(kPosition, "value"), F64::file(), frame);
    for (const char* element : {kVelocity, kDissipated})
      for (const char* shared : {"step", "time"})
        h5::hard_link(f, join(kPosition, shared), join(element, shared));
    impl->velocity = h5::create_series(f, join(kVelocity, "value"), F64::file(), frame);
    impl->dissipated = h5::create_series(f, join(kDissipated, "value"), F64::file(), {});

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
  if (state.box.length != w.box_length)
    throw std::invalid_argument(fmt::format(
        "H5mdTrajectoryWriter::append: box length {} differs from the trajectory's {}",
        state.box.length, w.box_length));

  // Scatter memory order -> id order, checking that ids are a permutation of 0..N-1.
  std::fill(w.seen.begin(), w.seen.end(), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = state.id[i];
    if (id < 0 || static_cast<std::size_t>(id) >= n || w.seen[id])
      throw std::invalid_argument(fmt::format(
          "H5mdTrajectoryWriter::append: ids are not a permutation of 0..{} (id {} at {})", n - 1,
          id, i));
    w.seen[id] = 1;
    const std::size_t k = 2 * static_cast<std::size_t>(id);
    w.positions[k] = state.x[i];
    w.positions[k + 1] = state.y[i];
    w.velocities[k] = state.vx[i];
    w.velocities[k + 1] = state.vy[i];
  }
  // Values first, step/time last: a frame counts once its step is there.
  h5::append<double>(w.position, w.positions);
  h5::append<double>(w.velocity, w.velocities);
  h5::append<double>(w.dissipated, std::span<const double>(&state.dissipated, 1));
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

// ---- Reader ----

namespace {

Element open_velocity_like(const h5::Reader& reader, const Element& position) {
  Element velocity = open_element(reader, kVelocity);
  if (velocity.n != position.n)
    reader.fail(fmt::format("dataset '{}' has {} particles but '{}' has {}", position.value.path,
                            position.n, velocity.value.path, velocity.n));
  return velocity;
}

// Positions and velocities of frame f as a state in id order; step/time/W are the caller's.
ParticleState frame_state(const h5::Reader& reader, const Element& position,
                          const Element& velocity, double length, hsize_t f) {
  const std::vector<double> r = read_frame(reader, position, f);
  const std::vector<double> v = read_frame(reader, velocity, f);
  ParticleState state;
  state.box = Box(length);
  state.resize(static_cast<std::size_t>(position.n));
  for (std::size_t k = 0; k < state.size(); ++k) {
    if (!std::isfinite(r[2 * k]) || !std::isfinite(r[2 * k + 1]))
      reader.fail(fmt::format("dataset '{}', frame {}: the position of particle {} is not finite "
                              "({}, {})",
                              position.value.path, f, k, r[2 * k], r[2 * k + 1]));
    if (!std::isfinite(v[2 * k]) || !std::isfinite(v[2 * k + 1]))
      reader.fail(fmt::format("dataset '{}', frame {}: the velocity of particle {} is not finite "
                              "({}, {})",
                              velocity.value.path, f, k, v[2 * k], v[2 * k + 1]));
    // Unwrapped coordinates (a few box lengths away) are wrapped; a coordinate 1e6 box lengths
    // away is not a position in this box (and wrapping it would keep none of its digits).
    if (std::abs(r[2 * k]) > 1e6 * length || std::abs(r[2 * k + 1]) > 1e6 * length)
      reader.fail(fmt::format("dataset '{}', frame {}: particle {} is at ({}, {}), more than 1e6 "
                              "box lengths (L = {}) from the box; positions in or near [0, L) are "
                              "expected",
                              position.value.path, f, k, r[2 * k], r[2 * k + 1], length));
    state.x[k] = state.box.wrap(r[2 * k]);
    state.y[k] = state.box.wrap(r[2 * k + 1]);
    state.vx[k] = v[2 * k];
    state.vy[k] = v[2 * k + 1];
    state.id[k] = static_cast<std::int64_t>(k);
  }
  return state;
}

// The first `count` entries of a 1D series dataset (shorter -> InputError).
template <class T>
std::vector<T> series_head(const h5::Reader& reader, const std::string& path, hsize_t count) {
  const h5::Dataset ds = reader.dataset(path, kExpected);
  if (ds.rank() != 1 || ds.dims[0] < count)
    reader.fail(fmt::format("dataset '{}' has shape {}; at least [{}] is expected", path,
                            h5::format_dims(ds.dims), count));
  const std::array<hsize_t, 1> start{0}, n{count};
  return reader.read<T>(ds, start, n);
}

}  // namespace

ParticleState read_h5md_frame(const std::filesystem::path& path, int frame) {
  const h5::Reader reader(path);
  const Element position = open_element(reader, kPosition);
  const Element velocity = open_velocity_like(reader, position);
  if (velocity.frames != position.frames)
    reader.fail(fmt::format("dataset '{}' has {} frame(s) but '{}' has {}", position.value.path,
                            position.frames, velocity.value.path, velocity.frames));
  const double length = read_box_length(reader);
  const hsize_t f = resolve_frame(reader, position, frame);
  ParticleState state = frame_state(reader, position, velocity, length, f);
  state.step = frame_series<std::int64_t>(reader, position, "step")[f];
  state.time = frame_series<double>(reader, position, "time")[f];
  state.dissipated = read_dissipated(reader, position, f);
  return state;
}

std::vector<ParticleState> read_h5md_written_frames(const std::filesystem::path& path,
                                                    std::int64_t max_step) {
  const h5::Reader reader(path);
  const Element position = open_element(reader, kPosition);
  const Element velocity = open_velocity_like(reader, position);
  if (!position.time_dependent)
    reader.fail(fmt::format("dataset '{}' is not a time series; a granmd trajectory is expected",
                            position.value.path));
  const double length = read_box_length(reader);
  // The writer appends values first and the step last, so the step dataset's length counts the
  // complete frames; a kill inside an append leaves at most one extra value frame.
  const h5::Dataset step_ds = reader.dataset(join(kPosition, "step"), kExpected);
  if (step_ds.rank() != 1)
    reader.fail(fmt::format("dataset '{}' has shape {}; [frames] is expected", step_ds.path,
                            h5::format_dims(step_ds.dims)));
  const hsize_t count = std::min({step_ds.dims[0], position.frames, velocity.frames});
  const std::vector<std::int64_t> steps = series_head<std::int64_t>(reader, step_ds.path, count);
  const std::vector<double> times = series_head<double>(reader, join(kPosition, "time"), count);
  const std::vector<double> w = series_head<double>(reader, join(kDissipated, "value"), count);
  std::vector<ParticleState> frames;
  for (hsize_t f = 0; f < count; ++f) {
    if (steps[f] > max_step) continue;
    ParticleState state = frame_state(reader, position, velocity, length, f);
    state.step = steps[f];
    state.time = times[f];
    state.dissipated = w[f];
    frames.push_back(std::move(state));
  }
  return frames;
}

std::vector<ParticleState> read_frames_of_legs(std::span<const std::filesystem::path> files,
                                               std::int64_t max_step,
                                               std::vector<std::string>* unreadable) {
  std::map<std::int64_t, ParticleState> by_step;
  for (const std::filesystem::path& p : files) {
    if (!std::filesystem::exists(p)) continue;
    try {
      for (ParticleState& f : read_h5md_written_frames(p, max_step))
        by_step.try_emplace(f.step, std::move(f));
    } catch (const InputError& e) {
      if (unreadable) unreadable->push_back(e.what());
    }
  }
  std::vector<ParticleState> frames;
  for (auto& [step, f] : by_step) frames.push_back(std::move(f));
  return frames;
}

int h5md_frame_count(const std::filesystem::path& path) {
  const h5::Reader reader(path);
  const Element position = open_element(reader, kPosition);
  if (position.frames > static_cast<hsize_t>(INT_MAX))
    reader.fail("too many frames in '" + position.value.path + "'");
  return static_cast<int>(position.frames);
}

std::vector<double> h5md_frame_times(const std::filesystem::path& path) {
  const h5::Reader reader(path);
  return frame_series<double>(reader, open_element(reader, kPosition), "time");
}

}  // namespace granmd
