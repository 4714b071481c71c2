// Reading LAMMPS text dumps (lammps_dump.hpp; the format: https://docs.lammps.org/dump.html).
#include "granmd/io/lammps_dump.hpp"

#include <cmath>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "granmd/core/error.hpp"
#include "granmd/io/foreign_frame.hpp"
#include "granmd/io/line_reader.hpp"

namespace granmd {
namespace {

using Words = std::vector<std::string_view>;

constexpr std::string_view kItems =
    "ITEM: TIMESTEP, TIME, UNITS, NUMBER OF ATOMS, BOX BOUNDS or ATOMS (a LAMMPS text dump, "
    "dump custom)";

bool starts_with(std::string_view s, std::string_view prefix) {
  return s.substr(0, prefix.size()) == prefix;
}

// What the ITEM lines of one frame say.
struct Header {
  std::optional<std::int64_t> step;
  std::optional<double> time;
  std::optional<std::size_t> atoms;
  bool box = false;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::size_t box_line = 0;
  std::string boundary_z;  // the z flag of ITEM: BOX BOUNDS ("pp", "ff", ...; "" when not written)
  std::vector<std::string> columns;
  std::size_t atoms_line = 0;  // the ITEM: ATOMS line
};

// The line after an ITEM line, which holds its value.
void value_line(LineReader& in, std::string_view item) {
  if (!in.next()) in.fail_at_end(fmt::format("expected the value of '{}' on the next line", item));
}

// The words that follow `item` in an ITEM line's name ("BOX BOUNDS pp pp pp" -> pp pp pp),
// whatever the spacing after "ITEM:"; a name that runs on into the item's last word
// ("BOX BOUNDS0", "ATOMSx") is refused, naming the line. (Counting the words of the whole line
// instead read past their end for "ITEM:BOX BOUNDS0": the fuzzer's find.)
Words words_after(const LineReader& in, std::string_view name, std::string_view item) {
  std::string_view rest = name.substr(item.size());
  if (!rest.empty() && rest.front() != ' ' && rest.front() != '\t' && rest.front() != '#')
    in.fail(fmt::format("expected 'ITEM: {}' followed by a space or the end of the line, got '{}'",
                        item, in.line()));
  return LineReader::split_words(rest);
}

void box_bounds(LineReader& in, std::string_view flags_text, Header& h) {
  h.box_line = in.number();
  const Words flags = words_after(in, flags_text, "BOX BOUNDS");
  for (std::string_view f : flags)
    if (f == "xy" || f == "xz" || f == "yz" || f == "abc" || f == "origin")
      in.fail(
          fmt::format("a triclinic box ('{}'); granmd simulates an orthogonal square box, "
                      "or cube (ITEM: BOX BOUNDS pp pp pp)",
                      flags_text));
  // Old dumps write no flags; where they are, x and y must be periodic ("pp"); z must be for a 3D
  // system (foreign::frame_dimension, once the atoms are read).
  if (!flags.empty() && (flags.size() != 3 || flags[0] != "pp" || flags[1] != "pp"))
    in.fail(
        fmt::format("box boundaries '{}'; granmd needs a box periodic in x and y (ITEM: BOX "
                    "BOUNDS pp pp <z>), and in z for a 3D system (pp pp pp)",
                    flags_text));
  if (!flags.empty()) h.boundary_z = std::string(flags[2]);
  constexpr std::string_view kAxis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    if (!in.next())
      in.fail_at_end(
          fmt::format("expected the {} bounds '<{}lo> <{}hi>' after ITEM: BOX BOUNDS "
                      "(line {})",
                      kAxis[d], kAxis[d], kAxis[d], h.box_line));
    const Words w = in.words();
    if (w.size() != 2)
      in.fail(fmt::format("expected the {} bounds '<{}lo> <{}hi>' (two numbers), got '{}'",
                          kAxis[d], kAxis[d], kAxis[d], in.line()));
    h.lo[d] = in.real(w[0], fmt::format("{}lo", kAxis[d]));
    h.hi[d] = in.real(w[1], fmt::format("{}hi", kAxis[d]));
    if (!(h.hi[d] > h.lo[d]))
      in.fail(fmt::format("expected {}hi > {}lo, got {} {}", kAxis[d], kAxis[d], h.lo[d], h.hi[d]));
  }
  h.box = true;
}

// Reads the ITEM lines of the next frame, up to and including ITEM: ATOMS. False at the end of
// the file before any; `start` gets where the frame begins.
bool read_header(LineReader& in, Header& h, LammpsDumpFrame& start) {
  bool first = true;
  while (in.next()) {
    const std::string& line = in.line();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (first) {
      start.offset = in.offset();
      start.line = in.number() - 1;
      first = false;
    }
    if (!starts_with(line, "ITEM:")) in.fail(fmt::format("expected {}, got '{}'", kItems, line));
    const std::string_view item = std::string_view(line).substr(5);
    const std::string_view name = item.substr(item.find_first_not_of(' ') == std::string_view::npos
                                                  ? item.size()
                                                  : item.find_first_not_of(' '));
    if (name == "TIMESTEP") {
      value_line(in, "ITEM: TIMESTEP");
      const Words w = in.words();
      if (w.size() != 1)
        in.fail(fmt::format("expected the step (one integer), got '{}'", in.line()));
      h.step = in.integer(w[0], "the step");
    } else if (name == "TIME") {
      value_line(in, "ITEM: TIME");
      const Words w = in.words();
      if (w.size() != 1)
        in.fail(fmt::format("expected the time (one number), got '{}'", in.line()));
      h.time = in.real(w[0], "the time");
    } else if (name == "UNITS") {
      value_line(in, "ITEM: UNITS");
      // One rule for every format: granmd's particles have unit mass (a data file's masses are
      // checked, lammps_data.cpp). Only lj units can say that; real, metal, si, ... give masses
      // in g/mol or kg and velocities in A/fs or m/s, which no rescaling of lengths fixes.
      const Words w = in.words();
      if (w.size() != 1 || w[0] != "lj")
        in.fail(fmt::format(
            "the dump is in LAMMPS units '{}'; granmd's particles have unit mass and it "
            "reads LAMMPS files in lj units only (units lj, every mass 1), as it does "
            "data files: rerun with units lj, or convert the positions and velocities to "
            "reduced units first",
            in.line()));
    } else if (name == "NUMBER OF ATOMS") {
      value_line(in, "ITEM: NUMBER OF ATOMS");
      const Words w = in.words();
      if (w.size() != 1)
        in.fail(fmt::format("expected the number of atoms (one integer), got '{}'", in.line()));
      const std::int64_t n = in.integer(w[0], "the number of atoms");
      if (n < 1) in.fail(fmt::format("expected at least 1 atom, got {}", n));
      foreign::require_atoms_fit(in, n, "ITEM: NUMBER OF ATOMS");
      h.atoms = static_cast<std::size_t>(n);
    } else if (starts_with(name, "BOX BOUNDS")) {
      box_bounds(in, name, h);
    } else if (starts_with(name, "ATOMS")) {
      h.atoms_line = in.number();
      for (std::string_view column : words_after(in, name, "ATOMS")) h.columns.emplace_back(column);
      const char* missing = !h.step    ? "ITEM: TIMESTEP"
                            : !h.atoms ? "ITEM: NUMBER OF ATOMS"
                            : !h.box   ? "ITEM: BOX BOUNDS"
                                       : nullptr;
      if (missing) in.fail(fmt::format("ITEM: ATOMS before {}; every frame needs it", missing));
      return true;
    } else {
      in.fail(fmt::format("expected {}, got '{}'", kItems, line));
    }
  }
  if (!first) in.fail_at_end(fmt::format("a frame without ITEM: ATOMS; expected {}", kItems));
  return false;
}

// Where a quantity is among the columns: the first of `names` present, or npos.
std::size_t column(const Header& h, std::initializer_list<std::string_view> names) {
  for (std::string_view n : names)
    for (std::size_t i = 0; i < h.columns.size(); ++i)
      if (h.columns[i] == n) return i;
  return std::string::npos;
}

constexpr std::size_t npos = std::string::npos;

std::string columns_text(const Header& h) {
  std::string s;
  for (const std::string& c : h.columns) {
    if (!s.empty()) s += ' ';
    s += c;
  }
  return s;
}

// Skips the atom lines of a frame (for the index): they must all be there.
void skip_atoms(LineReader& in, const Header& h) {
  for (std::size_t k = 0; k < *h.atoms; ++k)
    if (!in.next())
      in.fail_at_end(
          fmt::format("the frame of step {} has {} of the {} atom lines expected after "
                      "ITEM: ATOMS (line {})",
                      *h.step, k, *h.atoms, h.atoms_line));
}

}  // namespace

std::vector<LammpsDumpFrame> index_lammps_dump(const std::filesystem::path& path) {
  LineReader in(path);
  std::vector<LammpsDumpFrame> frames;
  for (;;) {
    Header h;
    LammpsDumpFrame f;
    if (!read_header(in, h, f)) break;
    f.step = *h.step;
    f.time = h.time;
    f.atoms = *h.atoms;
    skip_atoms(in, h);
    frames.push_back(f);
  }
  if (frames.empty())
    throw InputError(
        fmt::format("{}: no frames; a LAMMPS text dump (ITEM: TIMESTEP, ..., ITEM: "
                    "ATOMS id x y vx vy ...) is expected",
                    in.file()));
  return frames;
}

ParticleState read_lammps_dump_frame(const std::filesystem::path& path,
                                     const LammpsDumpFrame& frame) {
  LineReader in(path);
  in.seek(frame.offset, frame.line);
  Header h;
  LammpsDumpFrame here;
  if (!read_header(in, h, here))
    in.fail_at_end(fmt::format("expected the frame of step {} here", frame.step));
  const std::string& file = in.file();
  const std::size_t n = *h.atoms;

  // The columns: positions as written (x), unwrapped (xu) or scaled by the box (xs, xsu).
  const std::size_t id = column(h, {"id"});
  std::size_t pos[3], vel[3], image[3];
  bool scaled[3];
  constexpr std::string_view kAxis[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    const std::string a(kAxis[d]);
    const std::string& plain = a;
    const std::string unwrapped = a + "u", s = a + "s", su = a + "su", v = "v" + a;
    pos[d] = column(h, {plain, unwrapped, s, su});
    scaled[d] = pos[d] != npos && (h.columns[pos[d]] == s || h.columns[pos[d]] == su);
    vel[d] = column(h, {v});
    // Image flags (ix iy) go with wrapped columns; unwrapped ones (xu, xsu) already hold them.
    const bool unwrapped_column =
        pos[d] != npos && (h.columns[pos[d]] == unwrapped || h.columns[pos[d]] == su);
    image[d] = unwrapped_column ? npos : column(h, {"i" + a});
  }
  const std::size_t type = column(h, {"type"}), mass = column(h, {"mass"});
  const std::string have = columns_text(h);
  if (id == npos)
    in.fail(
        fmt::format("no 'id' column in 'ITEM: ATOMS {}'; expected the atom ids (dump custom "
                    "... id x y vx vy)",
                    have));
  if (pos[0] == npos || pos[1] == npos)
    in.fail(
        fmt::format("no x and y columns in 'ITEM: ATOMS {}'; expected x y (or xu yu, xs ys, "
                    "xsu ysu)",
                    have));
  if (vel[0] == npos || vel[1] == npos)
    in.fail(
        fmt::format("no vx and vy columns in 'ITEM: ATOMS {}'; granmd needs the velocities "
                    "(dump custom ... id x y vx vy)",
                    have));

  std::vector<double> x(n), y(n), z(pos[2] != npos ? n : 0), vx(n), vy(n),
      vz(vel[2] != npos ? n : 0);
  std::vector<std::int64_t> image_x(n, 0), image_y(n, 0), image_z(n, 0);
  std::vector<std::size_t> line(n);
  foreign::IdSlots ids(n);
  std::int64_t first_type = 0;
  std::size_t first_type_line = 0;
  for (std::size_t a = 0; a < n; ++a) {
    if (!in.next())
      in.fail_at_end(
          fmt::format("the frame of step {} has {} of the {} atom lines expected after "
                      "ITEM: ATOMS (line {})",
                      *h.step, a, n, h.atoms_line));
    const Words w = in.words();
    if (w.size() != h.columns.size())
      in.fail(fmt::format("{} values; expected {}, one per column of 'ITEM: ATOMS {}' (line {})",
                          w.size(), h.columns.size(), have, h.atoms_line));
    const std::size_t k = ids.take(in.integer(w[id], "an atom id"), in);
    line[k] = in.number();
    auto coordinate = [&](int d) {
      const double value = in.real(w[pos[d]], h.columns[pos[d]]);
      return scaled[d] ? h.lo[d] + value * (h.hi[d] - h.lo[d]) : value;
    };
    x[k] = coordinate(0);
    y[k] = coordinate(1);
    if (!z.empty()) z[k] = coordinate(2);
    vx[k] = in.real(w[vel[0]], "vx");
    vy[k] = in.real(w[vel[1]], "vy");
    if (!vz.empty()) vz[k] = in.real(w[vel[2]], "vz");
    if (image[0] != npos) image_x[k] = in.integer(w[image[0]], "an image flag ix");
    if (image[1] != npos) image_y[k] = in.integer(w[image[1]], "an image flag iy");
    if (image[2] != npos) image_z[k] = in.integer(w[image[2]], "an image flag iz");
    if (type != npos) {
      const std::int64_t t = in.integer(w[type], "an atom type");
      if (first_type_line == 0) {
        first_type = t;
        first_type_line = in.number();
      } else if (t != first_type) {
        in.fail(
            fmt::format("type {} here, but type {} at line {}; granmd simulates one kind of "
                        "disk (unit mass), so one atom type is expected",
                        t, first_type, first_type_line));
      }
    }
    if (mass != npos) {
      const double m = in.real(w[mass], "a mass");
      if (std::abs(m - 1) > 1e-9)
        in.fail(fmt::format("mass {}; granmd's disks have unit mass, so mass 1 is expected", m));
    }
  }

  ParticleState s;
  const double L = foreign::square_side(h.hi[0] - h.lo[0], h.hi[1] - h.lo[1],
                                        fmt::format("{}:{}", file, h.box_line));
  // 2D or 3D by the shared rule (foreign_frame.hpp); the dump's z flag says whether z is periodic
  // (old dumps write no flags: periodic).
  const auto at = [&](std::size_t k) { return fmt::format("{}:{}", file, line[k]); };
  foreign::ThirdDimension third;
  third.z = z;
  third.vz = vz;
  third.z_at = at;
  third.vz_at = at;
  third.lz = h.hi[2] - h.lo[2];
  third.periodic = h.boundary_z.empty() || h.boundary_z == "pp";
  third.box_at = fmt::format("line {}", h.box_line);
  third.boundary = fmt::format("'{}' in ITEM: BOX BOUNDS", h.boundary_z);
  s.dimension = foreign::frame_dimension(third, vx, vy, L);
  const bool three = s.dimension == 3;
  s.box = Box(L);
  s.resize(n);
  s.step = *h.step;
  s.time = h.time ? *h.time : static_cast<double>(*h.step);
  for (std::size_t k = 0; k < n; ++k) {
    if (!foreign::into_box(x[k], h.lo[0], s.box, s.x[k], image_x[k]) ||
        !foreign::into_box(y[k], h.lo[1], s.box, s.y[k], image_y[k]) ||
        (three && !foreign::into_box(z[k], h.lo[2], s.box, s.z[k], image_z[k])))
      throw InputError(
          fmt::format("{}:{}: atom id {} is at ({}, {}{}), more than {:g} box lengths "
                      "(L = {}) from the box; positions in or near the box are "
                      "expected",
                      file, line[k], k + 1, x[k], y[k], three ? fmt::format(", {}", z[k]) : "",
                      foreign::kFarFactor, s.box.length));
    if (!foreign::set_image(image_x[k], s.image_x[k]) ||
        !foreign::set_image(image_y[k], s.image_y[k]) ||
        (three && !foreign::set_image(image_z[k], s.image_z[k])))
      throw InputError(
          fmt::format("{}:{}: atom id {} has image flags ({}, {}{}) beyond the 32-bit "
                      "range LAMMPS and granmd keep",
                      file, line[k], k + 1, image_x[k], image_y[k],
                      three ? fmt::format(", {}", image_z[k]) : ""));
    s.vx[k] = vx[k];
    s.vy[k] = vy[k];
    s.fx[k] = s.fy[k] = 0.0;
    if (three) {
      s.vz[k] = vz[k];
      s.fz[k] = 0.0;
    }
    s.id[k] = static_cast<std::int64_t>(k);
  }
  return s;
}

// ---- The registry's reader ---------------------------------------------------------------------

namespace {

// The dump's index (where each frame starts) is read once, when the file is opened.
class LammpsDumpReader final : public IndexedTrajectoryReader {
 public:
  LammpsDumpReader(std::filesystem::path path, std::vector<LammpsDumpFrame> index,
                   std::vector<double> times, bool has_times)
      : IndexedTrajectoryReader(std::move(path), std::move(times), has_times),
        index_(std::move(index)) {}
  ParticleState frame(std::size_t k) const override {
    return read_lammps_dump_frame(path_, index_[k]);
  }

 private:
  std::vector<LammpsDumpFrame> index_;
};

}  // namespace

// A frame's time is ITEM: TIME; the file records times only if every frame has one, else every
// frame's time is its step.
std::unique_ptr<TrajectoryReader> LammpsDumpFormat::reader(const std::filesystem::path& path) {
  std::vector<LammpsDumpFrame> index = index_lammps_dump(path);
  std::vector<double> times;
  bool has_times = true;
  for (const LammpsDumpFrame& f : index) {
    has_times = has_times && f.time.has_value();
    times.push_back(f.time ? *f.time : static_cast<double>(f.step));
  }
  return std::make_unique<LammpsDumpReader>(path, std::move(index), std::move(times), has_times);
}

bool LammpsDumpFormat::detect(const FileHead& head) { return head.first_line.starts_with("ITEM:"); }

}  // namespace granmd
