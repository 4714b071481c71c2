#include "granmd/io/checkpoint.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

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

}  // namespace

void write_checkpoint(const std::filesystem::path& path, const ParticleState& state,
                      const CheckpointExtra& extra) {
  const std::size_t n = state.size();
  for (const DoubleArray& a : kStateArrays)
    if ((state.*a.member).size() != n)
      throw std::invalid_argument(fmt::format("write_checkpoint: state.{} has {} entries, x has {}",
                                              a.name, (state.*a.member).size(), n));
  if (state.id.size() != n)
    throw std::invalid_argument("write_checkpoint: state.id and state.x differ in length");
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
    for (const DoubleArray& a : kStateArrays)
      h5::write_dataset(f, std::string("state/") + a.name, state.*a.member);
    h5::write_dataset(f, "state/id", state.id);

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
  s.time = reader.read_scalar<double>("state/time", kExpected);
  s.dissipated = reader.read_scalar<double>("state/dissipated", kExpected);
  const double length = reader.read_scalar<double>("state/box_length", kExpected);
  if (!std::isfinite(length) || length <= 0)
    reader.fail(fmt::format("dataset 'state/box_length' is {}; a positive box length is expected",
                            length));
  s.box = Box(length);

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
  for (const DoubleArray& a : kStateArrays)
    s.*a.member = read_vector(reader, std::string("state/") + a.name, n);

  CheckpointExtra& e = c.extra;
  e.config_toml = reader.read_string_dataset("config_toml");
  for (const std::string& key : reader.children("scalars"))
    e.scalars[key] = reader.read_scalar<double>("scalars/" + key);
  for (const std::string& key : reader.children("arrays"))
    e.arrays[key] = read_vector(reader, "arrays/" + key, -1);
  return c;
}

}  // namespace granmd
