#include "granmd/io/h5md_elements.hpp"

#include <algorithm>

namespace granmd::h5md_elements {

Layout find_layout(const h5::Reader& reader) {
  constexpr std::string_view kAll = "particles/all";
  if (reader.has_group(std::string(kAll)) || !reader.has_group("particles"))
    return {std::string(kAll)};
  std::vector<std::string> groups;
  for (const std::string& child : reader.children("particles"))
    if (reader.has_group("particles/" + child)) groups.push_back("particles/" + child);
  if (groups.size() == 1) return {groups.front()};
  std::string listed;
  for (const std::string& g : groups) listed += (listed.empty() ? "'" : ", '") + g + "'";
  reader.fail(
      fmt::format("no 'particles/all' group, and {} other particles groups ({}); one "
                  "particles group (particles/all) is expected",
                  groups.size(), groups.empty() ? std::string("none") : listed));
}

Element open_element(const h5::Reader& reader, const std::string& group) {
  Element e;
  e.group = group;
  e.value = reader.dataset(join(group, "value"), kExpected);
  const h5::Dims& d = e.value.dims;
  const bool planar = !d.empty() && (d.back() == 2 || d.back() == 3);
  if (d.size() == 2 && planar) {
    e.n = d[0];
  } else if (d.size() == 3 && planar) {
    e.time_dependent = true;
    e.frames = d[0];
    e.n = d[1];
  } else {
    reader.fail(
        fmt::format("dataset '{}' has shape {}; [N, d] or [frames, N, d] with d = 2 or 3 "
                    "is expected",
                    e.value.path, h5::format_dims(d)));
  }
  e.dim = d.back();
  if (e.value.type_class != H5T_FLOAT)
    reader.fail(
        fmt::format("dataset '{}' does not hold floating-point values; float32 or "
                    "float64 is expected",
                    e.value.path));
  if (e.n == 0) reader.fail(fmt::format("dataset '{}' holds no particles", e.value.path));
  return e;
}

std::vector<double> read_frame(const h5::Reader& reader, const Element& e, hsize_t frame) {
  if (!e.time_dependent) return reader.read<double>(e.value);
  const std::array<hsize_t, 3> start{frame, 0, 0}, count{1, e.n, e.dim};
  return reader.read<double>(e.value, start, count);
}

hsize_t resolve_frame(const h5::Reader& reader, const Element& e, int frame) {
  const long long frames = static_cast<long long>(e.frames);
  if (frames == 0) reader.fail(fmt::format("dataset '{}' holds no frames", e.value.path));
  const long long index = frame < 0 ? frames + frame : frame;
  if (index < 0 || index >= frames)
    reader.fail(
        fmt::format("frame {} requested, but dataset '{}' has {} frame(s) (0..{}, or -1 "
                    "for the last)",
                    frame, e.value.path, frames, frames - 1));
  return static_cast<hsize_t>(index);
}

hsize_t matching_frame(const h5::Reader& reader, const Element& position, hsize_t f,
                       const std::string& group, bool time_dependent, hsize_t frames,
                       const std::string& value_path) {
  if (!time_dependent) return 0;
  const std::string step = join(group, "step");
  if (position.time_dependent && reader.has_dataset(join(position.group, "step")) &&
      reader.has_dataset(step)) {
    const auto wanted = frame_series<std::int64_t>(reader, position, "step")[f];
    const auto steps = frame_series<std::int64_t>(reader, group, true, frames, value_path, "step");
    const auto it = std::find(steps.begin(), steps.end(), wanted);
    if (it == steps.end())
      reader.fail(
          fmt::format("frame {} of '{}' is step {}, and '{}' has no frame of that step "
                      "({} frame(s), steps {} to {}); every element must be sampled at "
                      "the frame that is read",
                      f, position.value.path, wanted, value_path, steps.size(),
                      steps.empty() ? 0 : steps.front(), steps.empty() ? 0 : steps.back()));
    return static_cast<hsize_t>(it - steps.begin());
  }
  if (frames != position.frames)
    reader.fail(fmt::format("dataset '{}' has {} frame(s) but '{}' has {}", position.value.path,
                            position.frames, value_path, frames));
  return f;
}

Element open_velocity_like(const h5::Reader& reader, const Layout& layout,
                           const Element& position) {
  Element velocity = open_element(reader, layout.velocity());
  if (velocity.n != position.n)
    reader.fail(fmt::format("dataset '{}' has {} particles but '{}' has {}", position.value.path,
                            position.n, velocity.value.path, velocity.n));
  if (velocity.dim != position.dim)
    reader.fail(fmt::format("dataset '{}' has shape {} but '{}' has {}; one dimension is expected",
                            position.value.path, h5::format_dims(position.value.dims),
                            velocity.value.path, h5::format_dims(velocity.value.dims)));
  if (velocity.time_dependent != position.time_dependent)
    reader.fail(fmt::format("dataset '{}' has {} frame(s) but '{}' has {}", position.value.path,
                            position.frames, velocity.value.path, velocity.frames));
  return velocity;
}

}  // namespace granmd::h5md_elements
