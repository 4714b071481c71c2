// Reading H5MD files: granmd's own trajectories and other programs' (docs/file-formats.md). The
// elements and their frames are found by h5md_elements.hpp; here: the box, the images, W and the
// state of a frame, and the public readers.
#include "granmd/io/h5md_reader.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <map>
#include <optional>
#include <span>

#include "granmd/core/error.hpp"
#include "granmd/io/foreign_frame.hpp"
#include "granmd/io/h5md_elements.hpp"
#include "granmd/io/h5md_layout.hpp"
#include "granmd/io/hdf5_handle.hpp"

namespace granmd {
namespace {
using namespace h5md_layout;
using namespace h5md_elements;

// The box at frame f of the position: its square side L and, for three-dimensional positions,
// what foreign::frame_dimension needs of the third side.
struct BoxEdges {
  double length = 0;
  std::optional<double> lz;  // the third edge (3D positions)
  bool periodic_z = true;    // box@boundary[2] is "periodic" (or there is no boundary)
  std::string boundary_z;    // box@boundary[2] as written, for messages
  std::string shown;         // the dataset of the edges, for messages
};

// The edges are a dataset [d] (fixed in time), or a time-dependent element
// edges/{value [frames, d], step, time} as LAMMPS's dump h5md writes it; d is the positions'
// dimension; the box must be square in x and y and periodic there.
BoxEdges read_box(const h5::Reader& reader, const Layout& layout, const Element& position,
                  hsize_t f) {
  const std::string box = layout.box();
  const std::string edges_path = join(box, "edges");
  std::vector<double> e;
  std::string shown = edges_path;  // the dataset named in messages
  hsize_t length = 0;
  const std::string_view expected = position.dim == 3 ? "[L, L, L]" : "[L, L]";
  // H5MD allows the edges as a vector [d] (a rectangular box) or as a d x d matrix whose rows
  // are the edge vectors (MDAnalysis writes [frames, 3, 3] always); a matrix with zeros off
  // its diagonal is the rectangular box of its diagonal, any other is triclinic and refused.
  auto diagonal = [&](const std::vector<double>& m, hsize_t d, const std::string& where) {
    std::vector<double> diag(d);
    for (hsize_t i = 0; i < d; ++i)
      for (hsize_t j = 0; j < d; ++j) {
        const double v = m[i * d + j];
        if (i == j)
          diag[i] = v;
        else if (v != 0)
          reader.fail(
              fmt::format("dataset '{}' is a triclinic box (edge matrix element [{}][{}] = "
                          "{}); granmd needs a rectangular box: a matrix with zeros off its "
                          "diagonal, or the edges as a vector",
                          where, i, j, v));
      }
    return diag;
  };
  if (reader.has_group(edges_path)) {
    const h5::Dataset value = reader.dataset(join(edges_path, "value"), kExpected);
    shown = value.path;
    const bool matrix = value.rank() == 3 && value.dims[1] == value.dims[2];
    if ((value.rank() != 2 && !matrix) || value.dims[0] == 0)
      reader.fail(fmt::format(
          "dataset '{}' has shape {}; a time-dependent box [frames, {}] (or "
          "[frames, {}, {}], an edge matrix) is expected",
          value.path, h5::format_dims(value.dims), position.dim, position.dim, position.dim));
    length = value.dims[1];
    if (length == position.dim) {
      const hsize_t b =
          matching_frame(reader, position, f, edges_path, true, value.dims[0], value.path);
      if (matrix) {
        const std::array<hsize_t, 3> start{b, 0, 0}, count{1, length, length};
        e = diagonal(reader.read<double>(value, start, count), length, value.path);
      } else {
        const std::array<hsize_t, 2> start{b, 0}, count{1, length};
        e = reader.read<double>(value, start, count);
      }
    }
  } else {
    const h5::Dataset edges = reader.dataset(edges_path, kExpected);
    const bool matrix = edges.rank() == 2 && edges.dims[0] == edges.dims[1];
    if (edges.rank() != 1 && !matrix)
      reader.fail(
          fmt::format("dataset '{}' has shape {}; a {} box {} (or an edge matrix) is expected",
                      edges_path, h5::format_dims(edges.dims),
                      position.dim == 3 ? "three-dimensional" : "two-dimensional", expected));
    length = edges.dims[0];
    if (length == position.dim)
      e = matrix ? diagonal(reader.read<double>(edges), length, edges_path)
                 : reader.read<double>(edges);
  }
  if (length != position.dim) {
    if (position.dim == 2)
      reader.fail(
          fmt::format("dataset '{}' has shape [{}]; a two-dimensional box [L, L] is "
                      "expected, as the positions '{}' are two-dimensional",
                      shown, length, position.value.path));
    reader.fail(
        fmt::format("dataset '{}' has shape {} (three-dimensional) but the box '{}' has "
                    "{} edge(s); a box of the positions' dimension is expected",
                    position.value.path, h5::format_dims(position.value.dims), shown, length));
  }
  if (reader.has_attribute(box, "dimension")) {
    const auto d = reader.read_attribute<std::int64_t>(box, "dimension");
    if (d.size() != 1 || d[0] != static_cast<std::int64_t>(position.dim))
      reader.fail(
          fmt::format("attribute 'dimension' of '{}' is {}, but the positions '{}' have {} "
                      "components; the positions' dimension (2 or 3) is expected",
                      box, d.empty() ? std::string("empty") : fmt::format("{}", d[0]),
                      position.value.path, position.dim));
  }
  BoxEdges out;
  if (reader.has_attribute(box, "boundary")) {
    const auto b = reader.read_string_attribute(box, "boundary");
    // x and y must be periodic; the third boundary matters for a 3D state only
    // (foreign::frame_dimension: a 2D system stored in 3D may have any).
    const bool periodic = b.size() == position.dim && b[0] == "periodic" && b[1] == "periodic";
    if (!periodic) {
      std::string listed;
      for (const std::string& s : b) listed += (listed.empty() ? "\"" : ", \"") + s + "\"";
      reader.fail(
          fmt::format("attribute 'boundary' of '{}' is [{}]; granmd needs periodic "
                      "boundaries in x and y [\"periodic\", \"periodic\"{}]",
                      box, listed, position.dim == 3 ? ", ..." : ""));
    }
    if (position.dim == 3) {
      out.periodic_z = b[2] == "periodic";
      out.boundary_z = fmt::format("\"{}\" in attribute 'boundary' of '{}'", b[2], box);
    }
  }
  if (!std::isfinite(e[0]) || !std::isfinite(e[1]) || e[0] <= 0 || e[1] <= 0)
    reader.fail(fmt::format("dataset '{}' is [{}, {}{}]; positive finite box lengths are expected",
                            shown, e[0], e[1], position.dim == 3 ? ", ..." : ""));
  if (std::abs(e[0] - e[1]) > foreign::kSquareTolerance * std::max(e[0], e[1]))
    reader.fail(fmt::format(
        "dataset '{}' is [{}, {}{}], not square; granmd simulates a square box "
        "[L, L] (in 3D a cube [L, L, L])",
        shown, e[0], e[1], position.dim == 3 ? fmt::format(", {}", e[2]) : std::string()));
  out.length = e[0];
  if (position.dim == 3) out.lz = e[2];
  out.shown = shown;
  return out;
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

// The image counts of frame f of the position, [N, dim] row-major, from the optional image
// element (granmd's, LAMMPS's `dump h5md ... image`); empty when the file has none. Its shape
// must be the position's, its values integers. `same_index`: frame f of the image too (granmd's
// own trajectory, whose elements are appended together: a kill inside an append may leave one
// value frame more in some of them), else the frame of the same step.
std::vector<std::int64_t> read_images(const h5::Reader& reader, const Layout& layout,
                                      const Element& position, hsize_t f, bool same_index) {
  const std::string path = join(layout.image(), "value");
  if (!reader.has_dataset(path)) return {};
  const h5::Dataset ds = reader.dataset(path);
  if (ds.type_class != H5T_INTEGER)
    reader.fail(
        fmt::format("dataset '{}' does not hold integers; image counts are integers", path));
  const h5::Dims& d = ds.dims;
  const bool fixed = d.size() == 2 && d[0] == position.n && d[1] == position.dim;
  const bool series = d.size() == 3 && d[1] == position.n && d[2] == position.dim;
  if (!fixed && !series)
    reader.fail(fmt::format("dataset '{}' has shape {}; the shape of '{}' ({}) is expected", path,
                            h5::format_dims(d), position.value.path,
                            h5::format_dims(position.value.dims)));
  if (fixed) return reader.read<std::int64_t>(ds);
  if (same_index && f >= d[0])
    reader.fail(fmt::format("dataset '{}' has {} frame(s); frame {} is expected", path, d[0], f));
  const hsize_t fi =
      same_index ? f : matching_frame(reader, position, f, layout.image(), true, d[0], path);
  const std::array<hsize_t, 3> start{fi, 0, 0}, count{1, position.n, position.dim};
  return reader.read<std::int64_t>(ds, start, count);
}

// Positions of frame f and velocities of frame fv as a state in id order; step/time/W are the
// caller's. Three-dimensional values become a 2D or a 3D state by foreign_frame.hpp's rule;
// `granmd_3d` (granmd's own 3D trajectory, granmd_3d below) is a 3D state whatever its z.
ParticleState frame_state(const h5::Reader& reader, const Layout& layout, const Element& position,
                          const Element& velocity, const BoxEdges& box, hsize_t f, hsize_t fv,
                          bool same_index, bool granmd_3d = false) {
  const std::vector<double> r = read_frame(reader, position, f);
  const std::vector<double> v = read_frame(reader, velocity, fv);
  const std::vector<std::int64_t> images = read_images(reader, layout, position, f, same_index);
  const std::size_t d = position.dim, n = static_cast<std::size_t>(position.n);
  const double length = box.length;
  for (std::size_t k = 0; k < n; ++k) {
    const double z = d == 3 ? r[d * k + 2] : 0.0, vz = d == 3 ? v[d * k + 2] : 0.0;
    if (!std::isfinite(r[d * k]) || !std::isfinite(r[d * k + 1]) || !std::isfinite(z))
      reader.fail(
          fmt::format("dataset '{}', frame {}: the position of particle {} is not finite "
                      "({}, {}{})",
                      position.value.path, f, k, r[d * k], r[d * k + 1],
                      d == 3 ? fmt::format(", {}", z) : std::string()));
    if (!std::isfinite(v[d * k]) || !std::isfinite(v[d * k + 1]) || !std::isfinite(vz))
      reader.fail(
          fmt::format("dataset '{}', frame {}: the velocity of particle {} is not finite "
                      "({}, {}{})",
                      velocity.value.path, fv, k, v[d * k], v[d * k + 1],
                      d == 3 ? fmt::format(", {}", vz) : std::string()));
  }
  bool three = false;
  if (d == 3) {
    std::vector<double> z(n), vx(n), vy(n), vz(n);
    for (std::size_t k = 0; k < n; ++k) {
      z[k] = r[3 * k + 2];
      vx[k] = v[3 * k];
      vy[k] = v[3 * k + 1];
      vz[k] = v[3 * k + 2];
    }
    foreign::ThirdDimension third;
    third.z = z;
    third.vz = vz;
    third.z_at = [&](std::size_t k) {
      return fmt::format("{}: dataset '{}', frame {}, particle {}", reader.file(),
                         position.value.path, f, k);
    };
    third.vz_at = [&](std::size_t k) {
      return fmt::format("{}: dataset '{}', frame {}, particle {}", reader.file(),
                         velocity.value.path, fv, k);
    };
    third.lz = box.lz;
    third.periodic = box.periodic_z;
    third.box_at = fmt::format("dataset '{}'", box.shown);
    third.boundary = box.boundary_z;
    three = granmd_3d || foreign::frame_dimension(third, vx, vy, length) == 3;
  }
  ParticleState state;
  state.dimension = three ? 3 : 2;
  state.box = Box(length);
  state.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = r[d * k], y = r[d * k + 1];
    // Unwrapped coordinates (a few box lengths away) are wrapped, the boxes taken off added to
    // the file's image counts; a box with its origin elsewhere (LAMMPS's [-L/2, L/2): H5MD
    // records no origin) is wrapped into [0, L) the same way, in z too for a 3D state.
    std::int64_t image_x = images.empty() ? 0 : images[d * k];
    std::int64_t image_y = images.empty() ? 0 : images[d * k + 1];
    std::int64_t image_z = images.empty() || !three ? 0 : images[d * k + 2];
    if (!foreign::into_box(x, 0.0, state.box, state.x[k], image_x) ||
        !foreign::into_box(y, 0.0, state.box, state.y[k], image_y) ||
        (three && !foreign::into_box(r[d * k + 2], 0.0, state.box, state.z[k], image_z)))
      reader.fail(
          fmt::format("dataset '{}', frame {}: particle {} is at ({}, {}{}), more than 1e6 "
                      "box lengths (L = {}) from the box; positions in or near [0, L) are "
                      "expected",
                      position.value.path, f, k, x, y,
                      three ? fmt::format(", {}", r[d * k + 2]) : std::string(), length));
    state.vx[k] = v[d * k];
    state.vy[k] = v[d * k + 1];
    if (three) state.vz[k] = v[d * k + 2];
    state.id[k] = static_cast<std::int64_t>(k);
    if (!foreign::set_image(image_x, state.image_x[k]) ||
        !foreign::set_image(image_y, state.image_y[k]) ||
        (three && !foreign::set_image(image_z, state.image_z[k])))
      reader.fail(
          fmt::format("dataset '{}', frame {}: particle {} has image counts ({}, {}{}) "
                      "beyond the 32-bit range granmd keeps",
                      join(layout.image(), "value"), f, k, image_x, image_y,
                      three ? fmt::format(", {}", image_z) : std::string()));
  }
  return state;
}

// Whether the file is granmd's own 3D trajectory: box@dimension = 3 with 3-component values,
// written by granmd (h5md/creator@name), in a cube. Its frames are 3D states whatever their z (a
// 3D run of a few spheres might have them in one plane; a restart must not read it back as 2D);
// files of other writers are 2D or 3D by foreign_frame.hpp's rule.
bool granmd_3d(const h5::Reader& reader, const Layout& layout, const Element& position) {
  if (position.dim != 3 || !reader.has_attribute(layout.box(), "dimension")) return false;
  const auto d = reader.read_attribute<std::int64_t>(layout.box(), "dimension");
  if (d.size() != 1 || d[0] != 3) return false;
  if (!reader.has_attribute("h5md/creator", "name") ||
      reader.read_string_attribute("h5md/creator", "name") != std::vector<std::string>{"granmd"})
    return false;
  const std::vector<double> e = reader.read<double>(reader.dataset(join(layout.box(), "edges")));
  if (e.size() != 3 || e[2] != e[0])
    reader.fail(fmt::format("dataset '{}' is not a cube [L, L, L]; granmd's 3D box is a cube",
                            join(layout.box(), "edges")));
  return true;
}

}  // namespace

ParticleState read_h5md_frame(const std::filesystem::path& path, int frame) {
  const h5::Reader reader(path);
  const Layout layout = find_layout(reader);
  const Element position = open_element(reader, layout.position());
  const Element velocity = open_velocity_like(reader, layout, position);
  const hsize_t f = resolve_frame(reader, position, frame);
  const hsize_t fv = matching_frame(reader, position, f, velocity.group, velocity.time_dependent,
                                    velocity.frames, velocity.value.path);
  const BoxEdges box = read_box(reader, layout, position, f);
  ParticleState state = frame_state(reader, layout, position, velocity, box, f, fv, false,
                                    granmd_3d(reader, layout, position));
  state.step = frame_series<std::int64_t>(reader, position, "step")[f];
  state.time = frame_series<double>(reader, position, "time")[f];
  state.dissipated = read_dissipated(reader, position, f);
  return state;
}

std::vector<ParticleState> read_h5md_written_frames(const std::filesystem::path& path,
                                                    std::int64_t max_step) {
  const h5::Reader reader(path);
  const Layout layout{"particles/all"};
  const Element position = open_element(reader, kPosition);
  const Element velocity = open_velocity_like(reader, layout, position);
  if (!position.time_dependent)
    reader.fail(fmt::format("dataset '{}' is not a time series; a granmd trajectory is expected",
                            position.value.path));
  const BoxEdges box = read_box(reader, layout, position, 0);
  const bool three = granmd_3d(reader, layout, position);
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
    ParticleState state = frame_state(reader, layout, position, velocity, box, f, f, true, three);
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
  frames.reserve(by_step.size());
  for (auto& [step, f] : by_step) frames.push_back(std::move(f));
  return frames;
}

int h5md_frame_count(const std::filesystem::path& path) {
  const h5::Reader reader(path);
  const Element position = open_element(reader, find_layout(reader).position());
  if (position.frames > static_cast<hsize_t>(INT_MAX))
    reader.fail("too many frames in '" + position.value.path + "'");
  return static_cast<int>(position.frames);
}

std::vector<double> h5md_frame_times(const std::filesystem::path& path) {
  const h5::Reader reader(path);
  return frame_series<double>(reader, open_element(reader, find_layout(reader).position()), "time");
}

bool h5md_records_times(const std::filesystem::path& path) {
  const h5::Reader reader(path);
  const Element position = open_element(reader, find_layout(reader).position());
  return !position.time_dependent || reader.has_dataset(join(position.group, "time"));
}

}  // namespace granmd
