#include "granmd/io/checkpoint.hpp"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <stdexcept>

#include "granmd/core/error.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/hdf5_handle.hpp"
#include "granmd/version.hpp"

namespace granmd {
namespace {

constexpr const char* kFormat = "granmd-checkpoint";
constexpr std::int64_t kFormatVersion = 1;
constexpr std::string_view kExpected = " (a granmd checkpoint is expected)";

// The per-particle arrays, in the order they are written; one table for writing and reading.
struct DoubleArray {
  const char* name;
  std::vector<double> ParticleState::*member;
};
constexpr DoubleArray kStateArrays[] = {
    {"x", &ParticleState::x},   {"y", &ParticleState::y},   {"vx", &ParticleState::vx},
    {"vy", &ParticleState::vy}, {"fx", &ParticleState::fx}, {"fy", &ParticleState::fy},
};
// The third components, written and read for a 3D state only (state/dimension = 3).
constexpr DoubleArray kStateArrays3[] = {
    {"z", &ParticleState::z}, {"vz", &ParticleState::vz}, {"fz", &ParticleState::fz}};

// The image-count arrays of a state of dimension d, in the order written.
std::vector<std::pair<const char*, std::vector<std::int32_t> ParticleState::*>> image_arrays(
    int d) {
  std::vector<std::pair<const char*, std::vector<std::int32_t> ParticleState::*>> a = {
      {"state/image_x", &ParticleState::image_x}, {"state/image_y", &ParticleState::image_y}};
  if (d == 3) a.emplace_back("state/image_z", &ParticleState::image_z);
  return a;
}

// Map keys become HDF5 link names: '/' would make a path, "." and ".." are not names.
void check_key(const std::string& key, const char* map) {
  if (key.empty() || key == "." || key == ".." || key.find('/') != std::string::npos ||
      key.find('\0') != std::string::npos)
    throw std::invalid_argument(fmt::format(
        "write_checkpoint: CheckpointExtra::{} key '{}' is not a valid name (non-empty, no '/')",
        map, key));
}

// A 1D float64 dataset, of exactly `length` entries unless length < 0.
std::vector<double> read_vector(const h5::Reader& reader, const std::string& path,
                                long long length) {
  const h5::Dataset ds = reader.dataset(path, kExpected);
  if (ds.rank() != 1 || (length >= 0 && ds.dims[0] != static_cast<hsize_t>(length)))
    reader.fail(fmt::format("dataset '{}' has shape {}; {} is expected", path,
                            h5::format_dims(ds.dims),
                            length >= 0 ? fmt::format("[{}]", length) : std::string("[K]")));
  return reader.read<double>(ds);
}

// A scalar that must be finite (state/time, state/dissipated).
double read_finite_scalar(const h5::Reader& reader, const std::string& path) {
  const double v = reader.read_scalar<double>(path, kExpected);
  if (!std::isfinite(v))
    reader.fail(fmt::format("dataset '{}' is {}; a finite number is expected", path, v));
  return v;
}

// Every entry finite and, for positions, inside the box [0, L] (up to the slack of the wrap).
void check_state_array(const h5::Reader& reader, const std::string& path,
                       const std::vector<double>& v, bool position, double length) {
  const double lo = -kPositionSlack * length;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool ok = position ? (v[i] >= lo && v[i] <= length) : std::isfinite(v[i]);
    if (ok) continue;
    reader.fail(position
                    ? fmt::format("dataset '{}': particle {} (memory order) is at {}; a finite "
                                  "position inside the box [0, L = {}] is expected",
                                  path, i, v[i], length)
                    : fmt::format("dataset '{}': particle {} (memory order) has {}; a finite "
                                  "number is expected",
                                  path, i, v[i]));
  }
}

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const ParticleState& state,
                      const CheckpointExtra& extra) {
  const std::size_t n = state.size();
  if (state.dimension != 2 && state.dimension != 3)
    throw std::invalid_argument(fmt::format("write_checkpoint: dimension {}", state.dimension));
  std::vector<DoubleArray> arrays(std::begin(kStateArrays), std::end(kStateArrays));
  if (state.dimension == 3)
    arrays.insert(arrays.end(), std::begin(kStateArrays3), std::end(kStateArrays3));
  for (const DoubleArray& a : arrays)
    if ((state.*a.member).size() != n)
      throw std::invalid_argument(fmt::format("write_checkpoint: state.{} has {} entries, x has {}",
                                              a.name, (state.*a.member).size(), n));
  if (state.id.size() != n)
    throw std::invalid_argument("write_checkpoint: state.id and state.x differ in length");
  if (!state.image_x.empty() || !state.image_y.empty())
    if (!state.has_images())
      throw std::invalid_argument(
          "write_checkpoint: the image counts and state.x differ in length");
  for (const auto& [key, value] : extra.scalars) check_key(key, "scalars");
  for (const auto& [key, value] : extra.arrays) check_key(key, "arrays");

  write_file_atomically(path, [&](const std::filesystem::path& tmp) {
    h5::Handle file = h5::create_file(tmp);
    const hid_t f = file.get();
    h5::write_string_attribute(f, ".", "format", kFormat);
    h5::write_attribute<std::int64_t>(f, ".", "format_version", kFormatVersion);
    h5::write_string_attribute(f, ".", "granmd_version", kVersion);
    h5::write_string_attribute(f, ".", "git_revision", kGitRevision);

    h5::write_scalar<std::int64_t>(f, "state/step", state.step);
    h5::write_scalar<double>(f, "state/time", state.time);
    h5::write_scalar<double>(f, "state/dissipated", state.dissipated);
    h5::write_scalar<double>(f, "state/box_length", state.box.length);
    for (const DoubleArray& a : arrays)
      h5::write_dataset(f, std::string("state/") + a.name, state.*a.member);
    h5::write_dataset(f, "state/id", state.id);
    // Image counts (memory order, as every state array): all zero for a state without them.
    for (const auto& [name, member] : image_arrays(state.dimension)) {
      const std::vector<std::int32_t>& image = state.*member;
      h5::write_dataset<int>(f, name, image.empty() ? std::vector<int>(n, 0) : image);
    }
    // The dimension only for 3D: a 2D checkpoint is the file it always was.
    if (state.dimension == 3) h5::write_scalar<std::int64_t>(f, "state/dimension", 3);

    h5::write_string_dataset(f, "config_toml", extra.config_toml);
    h5::create_group(f, "scalars");
    for (const auto& [key, value] : extra.scalars) h5::write_scalar(f, "scalars/" + key, value);
    h5::create_group(f, "arrays");
    for (const auto& [key, values] : extra.arrays) h5::write_dataset(f, "arrays/" + key, values);
    h5::close_file(file);
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const h5::Reader reader(path);
  if (!reader.has_attribute(".", "format") ||
      reader.read_string_attribute(".", "format") != std::vector<std::string>{kFormat})
    reader.fail(std::string("not a granmd checkpoint (the root attribute 'format' is not '") +
                kFormat + "')");
  const auto version = reader.read_attribute<std::int64_t>(".", "format_version");
  if (version.size() != 1 || version[0] != kFormatVersion)
    reader.fail(fmt::format("checkpoint format_version {} is not supported (this granmd reads {})",
                            version.empty() ? -1 : version[0], kFormatVersion));

  Checkpoint c;
  ParticleState& s = c.state;
  s.step = reader.read_scalar<std::int64_t>("state/step", kExpected);
  s.time = read_finite_scalar(reader, "state/time");
  s.dissipated = read_finite_scalar(reader, "state/dissipated");
  const double length = reader.read_scalar<double>("state/box_length", kExpected);
  if (!std::isfinite(length) || length <= 0)
    reader.fail(
        fmt::format("dataset 'state/box_length' is {}; a positive box length is expected", length));
  s.box = Box(length);
  if (reader.has_dataset("state/dimension")) {
    const auto d = reader.read_scalar<std::int64_t>("state/dimension", kExpected);
    if (d != 2 && d != 3)
      reader.fail(fmt::format("dataset 'state/dimension' is {}; 2 or 3 is expected", d));
    s.dimension = static_cast<int>(d);
  }

  const h5::Dataset id = reader.dataset("state/id", kExpected);
  if (id.rank() != 1)
    reader.fail("dataset 'state/id' has shape " + h5::format_dims(id.dims) + "; [N] is expected");
  s.id = reader.read<std::int64_t>(id);
  const auto n = static_cast<long long>(s.id.size());
  std::vector<unsigned char> seen(s.id.size(), 0);
  for (std::int64_t i : s.id) {
    if (i < 0 || i >= n || seen[i])
      reader.fail(fmt::format("dataset 'state/id' is not a permutation of 0..{}", n - 1));
    seen[i] = 1;
  }
  std::vector<DoubleArray> arrays(std::begin(kStateArrays), std::end(kStateArrays));
  if (s.dimension == 3)
    arrays.insert(arrays.end(), std::begin(kStateArrays3), std::end(kStateArrays3));
  for (const DoubleArray& a : arrays) {
    const std::string name = std::string("state/") + a.name;
    s.*a.member = read_vector(reader, name, n);
    const bool position = a.member == &ParticleState::x || a.member == &ParticleState::y ||
                          a.member == &ParticleState::z;
    check_state_array(reader, name, s.*a.member, position, length);
  }
  // Image counts; a checkpoint written before granmd counted them has none: zero from there on.
  for (const auto& [name, member] : image_arrays(s.dimension)) {
    std::vector<std::int32_t>* image = &(s.*member);
    if (!reader.has_dataset(name)) {
      image->assign(s.id.size(), 0);
      continue;
    }
    const h5::Dataset ds = reader.dataset(name, kExpected);
    if (ds.rank() != 1 || ds.dims[0] != static_cast<hsize_t>(n))
      reader.fail(fmt::format("dataset '{}' has shape {}; [{}] is expected", name,
                              h5::format_dims(ds.dims), n));
    *image = reader.read<int>(ds);
  }

  CheckpointExtra& e = c.extra;
  e.config_toml = reader.read_string_dataset("config_toml");
  for (const std::string& key : reader.children("scalars"))
    e.scalars[key] = reader.read_scalar<double>("scalars/" + key);
  for (const std::string& key : reader.children("arrays"))
    e.arrays[key] = read_vector(reader, "arrays/" + key, -1);
  return c;
}

}  // namespace granmd

namespace granmd {

void check_checkpoint_for_run(const Checkpoint& c, const Config& config,
                              std::span<const std::string> thermo_columns,
                              std::span<const std::string> scalar_keys,
                              const std::filesystem::path& path) {
  auto fail = [&](const std::string& message) {
    throw InputError(fmt::format("{}: {}", path.string(), message));
  };
  const ParticleState& s = c.state;
  const auto n = static_cast<std::int64_t>(s.size());
  if (n != config.system.n_particles)
    fail(fmt::format("dataset 'state/x' holds {} particles; system.n_particles = {} is expected", n,
                     config.system.n_particles));
  if (s.dimension != config.system.dimension)
    fail(fmt::format("the checkpoint holds a {}D state; system.dimension = {} is expected",
                     s.dimension, config.system.dimension));
  const double L = config.box_length();
  if (!(std::abs(s.box.length - L) <= 1e-12 * L))
    fail(
        fmt::format("dataset 'state/box_length' is {}; the configuration's box length {} is "
                    "expected (relative 1e-12)",
                    s.box.length, L));
  // t = step * dt exactly as the run computes it; the tolerance only forgives a dt written with
  // fewer digits. Near t = 0 a relative test is meaningless: 1e-9 dt absolute there.
  const double dt = config.integrator.dt;
  const double expected_time = static_cast<double>(s.step) * dt;
  if (!(std::abs(s.time - expected_time) <= 1e-9 * std::max(std::abs(expected_time), dt)))
    fail(
        fmt::format("dataset 'state/time' is {} at state/step = {}; step * integrator.dt = {} "
                    "is expected (relative 1e-9)",
                    s.time, s.step, expected_time));

  for (const std::string& key : scalar_keys) {
    const auto it = c.extra.scalars.find(key);
    if (it == c.extra.scalars.end())
      fail(fmt::format("missing dataset 'scalars/{}'; a granmd run's checkpoint is expected", key));
    if (!std::isfinite(it->second))
      fail(fmt::format("dataset 'scalars/{}' is {}; a finite number is expected", key, it->second));
  }

  std::optional<std::size_t> rows;
  std::string first;
  for (const std::string& column : thermo_columns) {
    const std::string key = "thermo_" + column;
    const auto it = c.extra.arrays.find(key);
    if (it == c.extra.arrays.end())
      fail(
          fmt::format("missing dataset 'arrays/{}' (thermo column '{}'); a granmd run's "
                      "checkpoint is expected",
                      key, column));
    const std::vector<double>& v = it->second;
    if (!rows) {
      rows = v.size();
      first = key;
    } else if (v.size() != *rows) {
      fail(fmt::format("dataset 'arrays/{}' has {} rows; {} rows (as 'arrays/{}') are expected",
                       key, v.size(), *rows, first));
    }
    if (column != "step") continue;
    for (std::size_t r = 0; r < v.size(); ++r) {
      if (!std::isfinite(v[r]))
        fail(fmt::format("dataset 'arrays/{}': row {} is {}; a finite step is expected", key, r,
                         v[r]));
      if (r > 0 && v[r] < v[r - 1])
        fail(
            fmt::format("dataset 'arrays/{}': row {} (step {}) comes after step {}; steps in "
                        "non-decreasing order are expected",
                        key, r, v[r], v[r - 1]));
    }
    // The log ends at or before the checkpoint's step: its rows were written by the run so far.
    if (!v.empty() && v.back() > static_cast<double>(s.step))
      fail(
          fmt::format("dataset 'arrays/{}': the last row is step {}, after the checkpoint's "
                      "state/step = {}; rows up to that step are expected",
                      key, v.back(), s.step));
  }
}

}  // namespace granmd
