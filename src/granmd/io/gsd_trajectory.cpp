#include "granmd/io/gsd_trajectory.hpp"

#include <fmt/format.h>

#include <array>
#include <climits>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <vector>

#include "granmd/io/atomic_file.hpp"
#include "granmd/io/foreign_frame.hpp"
#include "granmd/io/gsd_file.hpp"

namespace granmd {
namespace {

// Chunk names of the HOOMD schema (gsd's doc/schema-hoomd.rst) and granmd's log entries.
constexpr const char* kStep = "configuration/step";
constexpr const char* kDimensions = "configuration/dimensions";
constexpr const char* kBox = "configuration/box";
constexpr const char* kN = "particles/N";
constexpr const char* kTypes = "particles/types";
constexpr const char* kTypeid = "particles/typeid";
constexpr const char* kDiameter = "particles/diameter";
constexpr const char* kPosition = "particles/position";
constexpr const char* kVelocity = "particles/velocity";
constexpr const char* kImage = "particles/image";
constexpr const char* kTime = "log/granmd/time";
constexpr const char* kDissipated = "log/granmd/dissipated_energy";

constexpr const char* kTypeName = "disk";
const gsd::Schema kSchema{"hoomd", 1, 4};

}  // namespace

// ---- Writer -------------------------------------------------------------------------------------

struct GsdTrajectoryWriter::Impl {
  std::size_t n = 0;
  double box_length = 0.0;
  double diameter = 1.0;
  gsd::GsdFileWriter file;
  std::vector<float> position, velocity;  // one frame in id order, N x 3
  std::vector<std::int32_t> image;        // N x 3, z = 0
};

GsdTrajectoryWriter::GsdTrajectoryWriter() : TrajectoryWriter("GsdTrajectoryWriter") {}
GsdTrajectoryWriter::~GsdTrajectoryWriter() = default;

std::unique_ptr<TrajectoryWriter> GsdFormat::writer() {
  return std::make_unique<GsdTrajectoryWriter>();
}

void GsdTrajectoryWriter::check_open(std::size_t n_particles, const TrajectoryMetadata&) const {
  if (n_particles > std::numeric_limits<std::uint32_t>::max())
    throw std::invalid_argument("GsdTrajectoryWriter::open: particles/N is a uint32 > 0");
}

void GsdTrajectoryWriter::create(const std::filesystem::path& building, std::size_t n_particles,
                                 double box_length, const TrajectoryMetadata& metadata) {
  impl_ = std::make_unique<Impl>();
  Impl& w = *impl_;
  w.n = n_particles;
  w.box_length = box_length;
  w.diameter = metadata.diameter;
  w.position.assign(3 * n_particles, 0.0f);
  w.velocity.assign(3 * n_particles, 0.0f);
  w.image.assign(3 * n_particles, 0);
  w.file = gsd::GsdFileWriter(building, fmt::format("granmd {}", metadata.version), kSchema);
}

void GsdTrajectoryWriter::check_frame(const ParticleState& state) const {
  if (state.step < 0)
    throw std::invalid_argument(fmt::format(
        "GsdTrajectoryWriter::append: step {} is negative; GSD's configuration/step is unsigned",
        state.step));
}

void GsdTrajectoryWriter::write_frame(const ParticleState& state,
                                      std::span<const std::size_t> slot) {
  Impl& w = *impl_;
  const std::size_t n = w.n;
  // HOOMD's box is [-L/2, L/2) in float32 (Lf = float(L)). Centring in double and then rounding
  // can land on +Lf/2 exactly; that point is -Lf/2 of the periodic box, which is written instead.
  // Each such fold by one box length is added to the image count (`image`), so that
  // position + image L stays the unwrapped position.
  const double half = 0.5 * w.box_length;
  const float half_f = 0.5f * static_cast<float>(w.box_length);
  const auto centred = [&](double x, std::int32_t& image) {
    double c = x - half;
    const double fold = std::floor(c / w.box_length + 0.5);  // 0, or 1 for c = L/2
    c -= w.box_length * fold;                                // into [-L/2, L/2) for x near [0, L]
    image += static_cast<std::int32_t>(fold);
    const float f = static_cast<float>(c);
    if (f >= half_f) {
      image += 1;
      return -half_f;
    }
    return f < -half_f ? -half_f : f;  // c = -L/2 - (an ulp of L): rounding, not a position
  };
  const bool images = state.has_images();
  for (std::size_t id = 0; id < n; ++id) {
    const std::size_t i = slot[id];
    const std::size_t k = 3 * id;
    w.image[k] = images ? state.image_x[i] : 0;
    w.image[k + 1] = images ? state.image_y[i] : 0;
    w.position[k] = centred(state.x[i], w.image[k]);
    w.position[k + 1] = centred(state.y[i], w.image[k + 1]);
    if (state.dimension == 3) {  // 2D: z, vz and the z image stay 0
      w.image[k + 2] = images ? state.image_z[i] : 0;
      w.position[k + 2] = centred(state.z[i], w.image[k + 2]);
      w.velocity[k + 2] = static_cast<float>(state.vz[i]);
    }
    w.velocity[k] = static_cast<float>(state.vx[i]);
    w.velocity[k + 1] = static_cast<float>(state.vy[i]);
  }

  gsd::GsdFileWriter& f = w.file;
  const bool first = f.frames() == 0;
  const auto step = static_cast<std::uint64_t>(state.step);
  const std::uint8_t dimensions = state.dimension == 3 ? 3 : 2;
  const float lf = static_cast<float>(w.box_length);
  // Lz = 0 marks a 2D box (HOOMD >= 3, freud); 3D: the cube.
  const std::array<float, 6> box{lf, lf, dimensions == 3 ? lf : 0.0f, 0.0f, 0.0f, 0.0f};
  const auto n32 = static_cast<std::uint32_t>(n);
  f.write_chunk<std::uint64_t>(kStep, std::span(&step, 1), 1, 1);
  f.write_chunk<std::uint8_t>(kDimensions, std::span(&dimensions, 1), 1, 1);
  f.write_chunk<float>(kBox, box, 6, 1);
  f.write_chunk<std::uint32_t>(kN, std::span(&n32, 1), 1, 1);
  if (first) {
    const std::string type(kTypeName);
    std::vector<std::int8_t> types(type.begin(), type.end());
    types.push_back(0);
    f.write_chunk<std::int8_t>(kTypes, types, 1, static_cast<std::uint32_t>(types.size()));
    f.write_chunk<std::uint32_t>(kTypeid, std::vector<std::uint32_t>(n, 0), n, 1);
    f.write_chunk<float>(kDiameter, std::vector<float>(n, static_cast<float>(w.diameter)), n, 1);
  }
  f.write_chunk<float>(kPosition, w.position, n, 3);
  f.write_chunk<float>(kVelocity, w.velocity, n, 3);
  f.write_chunk<std::int32_t>(kImage, w.image, n, 3);
  f.write_chunk<double>(kTime, std::span(&state.time, 1), 1, 1);
  f.write_chunk<double>(kDissipated, std::span(&state.dissipated, 1), 1, 1);
  f.end_frame();
}

void GsdTrajectoryWriter::finish() { impl_->file.close(); }

void GsdTrajectoryWriter::abandon() { impl_.reset(); }  // closes the descriptor

// ---- Reader -------------------------------------------------------------------------------------

namespace {

// The frame's chunk, else frame 0's (the HOOMD schema's rule for chunks left out of a frame).
std::optional<gsd::ChunkInfo> chunk_at(const gsd::GsdFileReader& r, std::uint64_t frame,
                                       const char* name) {
  if (auto c = r.find(frame, name)) return c;
  return r.find(0, name);
}

void expect_shape(const gsd::GsdFileReader& r, const gsd::ChunkInfo& c, std::uint64_t n,
                  std::uint32_t m, const std::string& why) {
  if (c.n != n || c.m != m)
    r.fail(c, fmt::format("is {} x {}; {} x {} is expected ({})", c.n, c.m, n, m, why));
}

double scalar_real(const gsd::GsdFileReader& r, const gsd::ChunkInfo& c) {
  expect_shape(r, c, 1, 1, "one value");
  const double v = r.read_real(c).front();
  if (!std::isfinite(v)) r.fail(c, fmt::format("is {}; a finite value is expected", v));
  return v;
}

}  // namespace

int gsd_frame_count(const std::filesystem::path& path) {
  const gsd::GsdFileReader r(path);
  if (r.frames() > static_cast<std::uint64_t>(INT_MAX)) r.fail("too many frames");
  return static_cast<int>(r.frames());
}

GsdFrameTimes gsd_frame_times(const std::filesystem::path& path) {
  const gsd::GsdFileReader r(path);
  GsdFrameTimes out;
  out.recorded = r.frames() > 0;
  for (std::uint64_t f = 0; f < r.frames(); ++f) {
    if (const auto t = r.find(f, kTime)) {
      out.times.push_back(scalar_real(r, *t));
      continue;
    }
    out.recorded = false;
    const auto s = chunk_at(r, f, kStep);
    out.times.push_back(s ? static_cast<double>(r.read<std::uint64_t>(*s).front()) : 0.0);
  }
  return out;
}

ParticleState read_gsd_frame(const std::filesystem::path& path, int frame) {
  const gsd::GsdFileReader r(path);
  if (r.schema().name != "hoomd" || r.schema().major != 1)
    r.fail(fmt::format("schema '{}' {}.{}; a HOOMD-schema file (schema 'hoomd' 1.x) is expected",
                       r.schema().name, r.schema().major, r.schema().minor));
  const auto frames = static_cast<long long>(r.frames());
  if (frames == 0) r.fail("holds no frames");
  const long long index = frame < 0 ? frames + frame : frame;
  if (index < 0 || index >= frames)
    r.fail(
        fmt::format("frame {} requested, but the file has {} frame(s) (0..{}, or -1 for the last)",
                    frame, frames, frames - 1));
  const auto f = static_cast<std::uint64_t>(index);

  // The box: square, untilted; 2D by configuration/dimensions = 2 or, without it, Lz = 0; 3D
  // (the schema's default) a 2D or a 3D state by foreign_frame.hpp's rule, below.
  const auto box = chunk_at(r, f, kBox);
  if (!box) r.fail(fmt::format("no chunk '{}' in frame {} or frame 0; a box is required", kBox, f));
  expect_shape(r, *box, 6, 1, "Lx, Ly, Lz, xy, xz, yz");
  const std::vector<double> b = r.read_real(*box);
  std::uint8_t dimensions = 3;  // the schema's default
  if (const auto d = chunk_at(r, f, kDimensions)) {
    expect_shape(r, *d, 1, 1, "one value");
    dimensions = r.read<std::uint8_t>(*d).front();
  } else if (b[2] == 0) {
    dimensions = 2;
  }
  if (dimensions != 2 && dimensions != 3)
    r.fail(fmt::format("chunk '{}' of frame {} says {} dimensions; 2 or 3 is expected", kDimensions,
                       f, dimensions));
  for (double v : b)
    if (!std::isfinite(v)) r.fail(*box, "holds a value that is not finite");
  if (!(b[0] > 0 && b[1] > 0))
    r.fail(*box, fmt::format("has Lx = {}, Ly = {}; positive lengths are expected", b[0], b[1]));
  if (b[0] != b[1])
    r.fail(*box, fmt::format("has Lx = {}, Ly = {}, not square; granmd simulates a square box (in "
                             "3D a cube Lx = Ly = Lz)",
                             b[0], b[1]));
  if (b[3] != 0 || b[4] != 0 || b[5] != 0)
    r.fail(*box, fmt::format("has tilts xy = {}, xz = {}, yz = {}; granmd needs a rectangular box "
                             "(tilts 0)",
                             b[3], b[4], b[5]));
  const double length = b[0];

  const auto n_chunk = chunk_at(r, f, kN);
  if (!n_chunk)
    r.fail(
        fmt::format("no chunk '{}' in frame {} or frame 0: the frame holds no particles", kN, f));
  expect_shape(r, *n_chunk, 1, 1, "one value");
  const std::uint32_t n = r.read<std::uint32_t>(*n_chunk).front();
  if (n == 0) r.fail(*n_chunk, "is 0: the frame holds no particles");

  // Per-particle chunks from frame 0 count only if frame 0 has the same N (the schema's rule).
  const auto per_particle = [&](const char* name) -> std::optional<gsd::ChunkInfo> {
    if (auto c = r.find(f, name)) return c;
    if (f == 0) return std::nullopt;
    const auto n0 = r.find(0, kN);
    if (!n0 || n0->n != 1 || n0->m != 1 || r.read<std::uint32_t>(*n0).front() != n)
      return std::nullopt;
    return r.find(0, name);
  };
  const auto pos = per_particle(kPosition);
  if (!pos) r.fail(fmt::format("no chunk '{}' for frame {}; positions are required", kPosition, f));
  expect_shape(r, *pos, n, 3, fmt::format("particles/N = {} rows of x, y, z", n));
  const std::vector<double> p = r.read_real(*pos);
  std::vector<double> v(3 * static_cast<std::size_t>(n), 0.0);
  std::optional<gsd::ChunkInfo> vel = per_particle(kVelocity);
  // GSD's rule gives a frame without a chunk frame 0's; for positions and types that is how
  // static data is stored, but velocities change every step: frame 0's are not this frame's.
  // HOOMD-blue's write.GSD stores them only in frame 0 unless asked (dynamic 'momentum').
  if (vel && vel->frame != f)
    r.fail(
        fmt::format("frame {} has no chunk '{}' of its own; by the GSD rule it would take frame "
                    "0's velocities, which are not this frame's (HOOMD-blue's write.GSD stores "
                    "velocities in frame 0 only unless dynamic=['property', 'momentum']); "
                    "granmd needs each frame's velocities: write them in every frame, or "
                    "analyse frame 0 alone",
                    f, kVelocity));
  if (vel) {
    expect_shape(r, *vel, n, 3, fmt::format("particles/N = {} rows of vx, vy, vz", n));
    v = r.read_real(*vel);
  }

  // One rule for every format: granmd's particles have unit mass (HOOMD's default, which gsd
  // does not even store); other masses would make T = <v^2>/d wrong.
  if (const auto mass = per_particle("particles/mass")) {
    expect_shape(r, *mass, n, 1, fmt::format("particles/N = {} masses", n));
    const std::vector<double> m = r.read_real(*mass);
    for (std::size_t k = 0; k < m.size(); ++k)
      if (m[k] != 1.0)
        r.fail(*mass, fmt::format("particle {} has mass {}; granmd's particles have unit mass (as "
                                  "HOOMD's default): scale the file to reduced units with m = 1",
                                  k, m[k]));
  }
  std::vector<std::int64_t> image(3 * static_cast<std::size_t>(n), 0);
  if (const auto im = per_particle(kImage)) {
    expect_shape(r, *im, n, 3, fmt::format("particles/N = {} rows of image counts", n));
    if (im->type != static_cast<std::uint8_t>(gsd::Type::int32))
      r.fail(*im, "is not int32; the HOOMD schema stores image counts as int32");
    const std::vector<std::int32_t> read = r.read<std::int32_t>(*im);
    image.assign(read.begin(), read.end());
  }

  const double half = 0.5 * length;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = p[3 * k], y = p[3 * k + 1], z = p[3 * k + 2];
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
      r.fail(*pos,
             fmt::format("the position of particle {} is not finite ({}, {}, {})", k, x, y, z));
    if (dimensions == 2 && z != 0)
      r.fail(*pos, fmt::format("particle {} has z = {}; a 2D frame has z = 0", k, z));
    if (vel && (!std::isfinite(v[3 * k]) || !std::isfinite(v[3 * k + 1]) ||
                !std::isfinite(v[3 * k + 2]) || (dimensions == 2 && v[3 * k + 2] != 0)))
      r.fail(*vel, fmt::format("the velocity of particle {} is ({}, {}, {}); finite values{} are "
                               "expected",
                               k, v[3 * k], v[3 * k + 1], v[3 * k + 2],
                               dimensions == 2 ? " with vz = 0" : ""));
  }
  // A 3D frame (HOOMD's own, granmd's 3D trajectory.gsd) is a 2D state when it holds a flat
  // system, else a 3D state in the cube Lx = Ly = Lz (HOOMD's boxes are periodic in every
  // direction); z is compared as stored, centred, which moves every z alike.
  bool three = false;
  if (dimensions == 3) {
    std::vector<double> z(n), vx(n), vy(n), vz(n);
    for (std::size_t k = 0; k < n; ++k) {
      z[k] = p[3 * k + 2];
      vx[k] = v[3 * k];
      vy[k] = v[3 * k + 1];
      vz[k] = v[3 * k + 2];
    }
    const auto at = [&](const gsd::ChunkInfo& c) {
      return [&path, c](std::size_t k) {
        return fmt::format("{}: chunk '{}' of frame {}, particle {}", path.string(), c.name,
                           c.frame, k);
      };
    };
    foreign::ThirdDimension third;
    third.z = z;
    third.vz = vz;  // zero without a velocity chunk (the schema's default)
    third.z_at = at(*pos);
    if (vel) third.vz_at = at(*vel);
    third.lz = b[2];
    third.box_at = fmt::format("chunk '{}' of frame {}", box->name, box->frame);
    three = foreign::frame_dimension(third, vx, vy, length) == 3;
  }

  ParticleState state;
  state.dimension = three ? 3 : 2;
  state.box = Box(length);
  state.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = p[3 * k], y = p[3 * k + 1], z = p[3 * k + 2];
    if (std::abs(x) > foreign::kFarFactor * length || std::abs(y) > foreign::kFarFactor * length ||
        (three && std::abs(z) > foreign::kFarFactor * length))
      r.fail(*pos, fmt::format("particle {} is at ({}, {}{}), more than 1e6 box lengths (L = {}) "
                               "from the box",
                               k, x, y, three ? fmt::format(", {}", z) : std::string(), length));
    // HOOMD's [-L/2, L/2) back to granmd's [0, L); a fold adds to the file's image count.
    std::int64_t ix = image[3 * k], iy = image[3 * k + 1], iz = three ? image[3 * k + 2] : 0;
    if (!foreign::into_box(x, -half, state.box, state.x[k], ix) ||
        !foreign::into_box(y, -half, state.box, state.y[k], iy) ||
        (three && !foreign::into_box(z, -half, state.box, state.z[k], iz)) ||
        !foreign::set_image(ix, state.image_x[k]) || !foreign::set_image(iy, state.image_y[k]) ||
        (three && !foreign::set_image(iz, state.image_z[k])))
      r.fail(fmt::format("particle {} has image counts ({}, {}{}) beyond int32", k, ix, iy,
                         three ? fmt::format(", {}", iz) : std::string()));
    state.vx[k] = v[3 * k];
    state.vy[k] = v[3 * k + 1];
    if (three) state.vz[k] = v[3 * k + 2];
    state.id[k] = static_cast<std::int64_t>(k);
  }
  if (const auto s = chunk_at(r, f, kStep)) {
    expect_shape(r, *s, 1, 1, "one value");
    const std::uint64_t step = r.read<std::uint64_t>(*s).front();
    if (step > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
      r.fail(*s, fmt::format("is {}, beyond granmd's int64 step counter", step));
    state.step = static_cast<std::int64_t>(step);
  }
  if (const auto t = r.find(f, kTime)) state.time = scalar_real(r, *t);
  if (const auto w = r.find(f, kDissipated)) state.dissipated = scalar_real(r, *w);
  return state;
}

// ---- The registry's reader
// -----------------------------------------------------------------------

namespace {

class GsdReader final : public IndexedTrajectoryReader {
 public:
  GsdReader(const std::filesystem::path& path, GsdFrameTimes t)
      : IndexedTrajectoryReader(path, std::move(t.times), t.recorded) {}
  ParticleState frame(std::size_t k) const override {
    // A HOOMD-written GSD has no log/granmd/time: the frame's time is its step, as the index
    // says (times_), not 0 (which made every later frame "after" the first at t = 0).
    ParticleState s = read_gsd_frame(path_, static_cast<int>(k));
    if (!has_times_) s.time = times_[k];
    return s;
  }
};

}  // namespace

std::unique_ptr<TrajectoryReader> GsdFormat::reader(const std::filesystem::path& path) {
  return std::make_unique<GsdReader>(path, gsd_frame_times(path));
}

bool GsdFormat::detect(const FileHead& head) {
  // GSD's magic number 0x65DF65DF65DF65DF, little-endian, at offset 0 (gsd_file.hpp)
  return head.bytes == std::string_view("\xdf\x65\xdf\x65\xdf\x65\xdf\x65", 8);
}

}  // namespace granmd
