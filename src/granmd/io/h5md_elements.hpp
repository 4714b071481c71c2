#pragma once
// The elements of an H5MD file as h5md_reader.cpp reads them (internal to io/): the particles
// group, a particles/<group>/<name> element and its frames, the step or time series of the
// frames, and the frame of a second element (velocity, box, image) that goes with a frame of the
// position. Every problem -> InputError through h5::Reader::fail, naming the file and dataset.
#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "granmd/io/h5md_layout.hpp"
#include "granmd/io/hdf5_handle.hpp"

namespace granmd::h5md_elements {
using h5md_layout::join;

inline constexpr std::string_view kExpected =
    " (an H5MD 1.1 file with particles/all/{box,position,velocity} is expected)";

// The particles group: particles/all (granmd, and LAMMPS's `dump ID all h5md`), else the one
// group under particles/ (LAMMPS names it after the dump's atom group).
struct Layout {
  std::string group;
  std::string position() const { return group + "/position"; }
  std::string velocity() const { return group + "/velocity"; }
  std::string box() const { return group + "/box"; }
  std::string image() const { return group + "/image"; }
};

Layout find_layout(const h5::Reader& reader);

// A particles/<group>/<name> element: value is [N, d] (fixed in time) or [frames, N, d], d = 2 or
// 3 (a 3D file: a 2D or a 3D state by foreign_frame.hpp's rule).
struct Element {
  std::string group;
  h5::Dataset value;
  bool time_dependent = false;
  hsize_t frames = 1;
  hsize_t n = 0;
  hsize_t dim = 2;
};

Element open_element(const h5::Reader& reader, const std::string& group);

// The values of one frame, [N, dim] row-major.
std::vector<double> read_frame(const h5::Reader& reader, const Element& e, hsize_t frame);

// The step or time of every frame of an element whose value has `frames` frames. H5MD stores
// them as a dataset [frames], or as a scalar interval with an optional `offset` attribute (value
// of frame i = offset + i * interval). Absent (allowed for time, and for a fixed-in-time element)
// -> zeros.
template <class T>
std::vector<T> frame_series(const h5::Reader& reader, const std::string& group, bool time_dependent,
                            hsize_t frames, const std::string& value_path,
                            const std::string& name) {
  const std::string path = join(group, name);
  std::vector<T> values(frames, T{0});
  if (!time_dependent || !reader.has_dataset(path)) return values;
  const h5::Dataset ds = reader.dataset(path);
  if (ds.rank() == 0) {
    const T interval = reader.read<T>(ds).front();
    T offset{0};
    if (reader.has_attribute(path, "offset")) {
      const std::vector<T> o = reader.template read_attribute<T>(path, "offset");
      if (o.size() != 1) reader.fail("attribute 'offset' of '" + path + "' is not one value");
      offset = o.front();
    }
    for (hsize_t i = 0; i < frames; ++i) values[i] = offset + static_cast<T>(i) * interval;
    return values;
  }
  if (ds.rank() != 1 || ds.dims[0] != frames)
    reader.fail(
        fmt::format("dataset '{}' has shape {}; [{}] is expected (one entry per frame of "
                    "'{}')",
                    path, h5::format_dims(ds.dims), frames, value_path));
  return reader.read<T>(ds);
}

template <class T>
std::vector<T> frame_series(const h5::Reader& reader, const Element& e, const std::string& name) {
  return frame_series<T>(reader, e.group, e.time_dependent, e.frames, e.value.path, name);
}

// The index of `frame` (negative: from the end) among e's frames.
hsize_t resolve_frame(const h5::Reader& reader, const Element& e, int frame);

// The frame of a second element (the velocity, the box) that goes with frame f of the position:
// the one of the same step where both record steps (LAMMPS samples each element on its own
// interval), else the same index, which then must exist.
hsize_t matching_frame(const h5::Reader& reader, const Element& position, hsize_t f,
                       const std::string& group, bool time_dependent, hsize_t frames,
                       const std::string& value_path);

// The velocity element, checked against the position's particles, dimension and frames.
Element open_velocity_like(const h5::Reader& reader, const Layout& layout, const Element& position);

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

}  // namespace granmd::h5md_elements
