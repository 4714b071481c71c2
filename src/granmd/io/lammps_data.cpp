// Reading a LAMMPS data file (lammps_data.hpp; the format: https://docs.lammps.org/read_data.html).
#include "granmd/io/lammps_data.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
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

// The columns of an Atoms line of each atom style read (before the optional image flags).
struct Style {
  std::string_view name, layout;
  std::size_t columns, type, x;           // column count, index of type and of x (y, z follow)
  std::size_t diameter = 0, density = 0;  // sphere only
};
constexpr Style kAtomic{"atomic", "id type x y z", 5, 1, 2};
constexpr Style kSphere{"sphere", "id type diameter density x y z", 7, 1, 4, 2, 3};
constexpr Style kFull{"full", "id molecule type q x y z", 7, 2, 4};

constexpr std::string_view kSupported = "atomic, sphere or full";

// A relative tolerance for "mass 1": write_data prints 17 digits, a hand-made file fewer.
constexpr double kMassTolerance = 1e-9;

// Section keywords start with a capital letter (Atoms, Velocities, Pair Coeffs); header and data
// lines start with a number.
bool is_section(const Words& w) {
  return !w.empty() && std::isupper(static_cast<unsigned char>(w[0][0]));
}

bool is_number(std::string_view word) {
  const std::string text(word);
  char* end = nullptr;
  std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size();
}

std::string joined(const Words& w, std::size_t from = 0) {
  std::string s;
  for (std::size_t i = from; i < w.size(); ++i) {
    if (!s.empty()) s += ' ';
    s.append(w[i]);
  }
  return s;
}

struct Header {
  std::int64_t atoms = -1;
  std::size_t atoms_line = 0;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::size_t bounds_line[3] = {0, 0, 0};  // 0: not given
};

constexpr std::string_view kHeaderForms =
    "a header line such as '<N> atoms', '<lo> <hi> xlo xhi' or '<N> atom types', or a section "
    "keyword such as 'Atoms'";

void header_line(const LineReader& in, const Words& w, Header& h) {
  std::size_t numbers = 0;
  while (numbers < w.size() && is_number(w[numbers])) ++numbers;
  if (numbers == 0 || numbers == w.size())
    in.fail(fmt::format("expected {}, got '{}'", kHeaderForms, joined(w)));
  const std::string keyword = joined(w, numbers);
  auto need = [&](std::size_t count, std::string_view form) {
    if (numbers != count)
      in.fail(fmt::format("expected '{}' ({} number{} before '{}'), got '{}'", form, count,
                          count > 1 ? "s" : "", keyword, joined(w)));
  };
  if (keyword == "atoms") {
    need(1, "<N> atoms");
    h.atoms = in.integer(w[0], "the number of atoms");
    h.atoms_line = in.number();
    if (h.atoms < 1) in.fail(fmt::format("expected at least 1 atom, got {}", h.atoms));
    foreign::require_atoms_fit(in, h.atoms, "<N> atoms");
    return;
  }
  constexpr std::string_view kBounds[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
  for (int d = 0; d < 3; ++d) {
    if (keyword != kBounds[d]) continue;
    need(2, fmt::format("<lo> <hi> {}", kBounds[d]));
    h.lo[d] = in.real(w[0], fmt::format("the lower bound {}", kBounds[d].substr(0, 3)));
    h.hi[d] = in.real(w[1], fmt::format("the upper bound {}", kBounds[d].substr(4)));
    h.bounds_line[d] = in.number();
    if (!(h.hi[d] > h.lo[d]))
      in.fail(fmt::format("expected {} with hi > lo, got {} {}", kBounds[d], h.lo[d], h.hi[d]));
    return;
  }
  if (keyword == "xy xz yz") {
    need(3, "<xy> <xz> <yz> xy xz yz");
    for (int k = 0; k < 3; ++k)
      if (in.real(w[k], "a tilt factor") != 0.0)
        in.fail(
            fmt::format("a tilted (triclinic) box, tilt factors {} {} {}; granmd simulates an "
                        "orthogonal square box, or cube (tilt factors 0 0 0, or no 'xy xz yz' "
                        "line)",
                        std::string(w[0]), std::string(w[1]), std::string(w[2])));
    return;
  }
  if (keyword == "avec" || keyword == "bvec" || keyword == "cvec" || keyword == "abc origin")
    in.fail(
        fmt::format("a general triclinic box ('{}'); granmd simulates an orthogonal square box "
                    "('<lo> <hi> xlo xhi' and '<lo> <hi> ylo yhi')",
                    joined(w)));
  // The other header keywords of read_data say how much of what the model does not have
  // follows (types, bonds, ...); the sections say it again, so their counts are not needed.
  constexpr std::string_view kCounts[] = {"atom types",
                                          "bonds",
                                          "bond types",
                                          "angles",
                                          "angle types",
                                          "dihedrals",
                                          "dihedral types",
                                          "impropers",
                                          "improper types",
                                          "extra bond per atom",
                                          "extra angle per atom",
                                          "extra dihedral per atom",
                                          "extra improper per atom",
                                          "extra special per atom",
                                          "ellipsoids",
                                          "lines",
                                          "triangles",
                                          "bodies"};
  for (std::string_view k : kCounts)
    if (keyword == k) {
      need(1, fmt::format("<N> {}", k));
      in.integer(w[0], fmt::format("the number of {}", k));
      return;
    }
  in.fail(fmt::format("unknown header keyword '{}'; expected {}", keyword, kHeaderForms));
}

// Calls entry(words) for every data line of the current section; true when a section keyword
// follows (the reader is on it), false at the end of the file.
template <class Entry>
bool for_each_entry(LineReader& in, Entry&& entry) {
  while (in.next()) {
    const Words w = in.words();
    if (w.empty()) continue;
    if (is_section(w)) return true;
    entry(w);
  }
  return false;
}

struct Atoms {
  std::vector<double> x, y, z, vx, vy, vz;
  std::vector<std::int64_t> image_x, image_y, image_z;  // the optional image flags (0 where absent)
  std::vector<std::size_t> atom_line, velocity_line;    // where each slot's atom / velocity is
  const Style* style = nullptr;
  std::size_t section_line = 0, velocities_line = 0;
  std::int64_t type = 0;     // the one atom type
  std::int64_t type_id = 0;  // the first atom, and its line, for messages
  std::size_t type_line = 0;
  std::optional<double> diameter;  // sphere: the one diameter
  std::size_t diameter_line = 0;
};

const Style& style_of(const LineReader& in, const std::string& comment, std::size_t columns) {
  if (!comment.empty()) {
    const std::string name = comment.substr(0, comment.find_first_of(" \t"));
    for (const Style* s : {&kAtomic, &kSphere, &kFull})
      if (name == s->name) return *s;
    in.fail(fmt::format("the Atoms section is of atom_style '{}'; granmd reads atom_style {}", name,
                        kSupported));
  }
  if (columns == 5 || columns == 8) return kAtomic;
  if (columns == 7 || columns == 10)
    in.fail(
        fmt::format("{} columns without a style comment could be atom_style sphere ({}) or "
                    "full ({}); expected the section line to say which ('Atoms # sphere' or "
                    "'Atoms # full', as write_data writes it)",
                    columns, kSphere.layout, kFull.layout));
  in.fail(
      fmt::format("{} columns; expected atom_style atomic ({} [ix iy iz]: 5 or 8 columns), or "
                  "a style comment 'Atoms # sphere' / 'Atoms # full'",
                  columns, kAtomic.layout));
}

// One line of the Atoms section.
void atom_line(const LineReader& in, const Words& w, Atoms& a, foreign::IdSlots& ids) {
  const Style& s = *a.style;
  if (w.size() != s.columns && w.size() != s.columns + 3)
    in.fail(fmt::format("{} columns; expected {} or {} for atom_style {} ({} [ix iy iz])", w.size(),
                        s.columns, s.columns + 3, s.name, s.layout));
  const std::int64_t id = in.integer(w[0], "an atom id");
  const std::size_t k = ids.take(id, in);
  const std::int64_t type = in.integer(w[s.type], "an atom type");
  if (a.type_line == 0) {
    a.type = type;
    a.type_id = id;
    a.type_line = in.number();
  } else if (type != a.type) {
    in.fail(
        fmt::format("atom id {} has type {}, but atom id {} (line {}) has type {}; granmd "
                    "simulates one kind of disk (unit mass), so one atom type is expected",
                    id, type, a.type_id, a.type_line, a.type));
  }
  if (s.diameter != 0) {
    const double d = in.real(w[s.diameter], "a diameter");
    const double rho = in.real(w[s.density], "a density");
    if (!a.diameter) {
      a.diameter = d;
      a.diameter_line = in.number();
    } else if (std::abs(d - *a.diameter) > 1e-12 * std::abs(*a.diameter)) {
      in.fail(
          fmt::format("atom id {} has diameter {}, but the atom at line {} has {}; granmd "
                      "simulates disks of one size, so one diameter is expected",
                      id, d, a.diameter_line, *a.diameter));
    }
    // LAMMPS gives a sphere the mass density * volume (point particles, d = 0: the density);
    // a 2D code may use the area instead. Either is accepted as long as it makes m = 1.
    const double volume_mass = d > 0 ? rho * std::numbers::pi * d * d * d / 6 : rho;
    const double area_mass = d > 0 ? rho * std::numbers::pi * d * d / 4 : rho;
    if (std::abs(volume_mass - 1) > kMassTolerance && std::abs(area_mass - 1) > kMassTolerance)
      in.fail(fmt::format(
          "atom id {}: diameter {} and density {} give the mass {:.6g} (density * "
          "pi d^3 / 6, LAMMPS's rule) or {:.6g} (density * pi d^2 / 4); granmd's "
          "disks have unit mass, so density = 6 / (pi d^3) = {:.17g} is expected",
          id, d, rho, volume_mass, area_mass, d > 0 ? 6 / (std::numbers::pi * d * d * d) : 1.0));
  }
  a.x[k] = in.real(w[s.x], "the x coordinate");
  a.y[k] = in.real(w[s.x + 1], "the y coordinate");
  a.z[k] = in.real(w[s.x + 2], "the z coordinate");
  std::int64_t flags[3] = {0, 0, 0};
  for (std::size_t i = s.columns; i < w.size(); ++i)
    flags[i - s.columns] = in.integer(w[i], "an image flag");
  a.image_x[k] = flags[0];
  a.image_y[k] = flags[1];
  a.image_z[k] = flags[2];
  a.atom_line[k] = in.number();
}

// One line of the Velocities section: id vx vy vz (sphere: and the angular velocity wx wy wz,
// which the model's disks do not have).
void velocity_line(const LineReader& in, const Words& w, Atoms& a, foreign::IdSlots& ids) {
  const bool sphere = a.style == &kSphere;
  const bool ok = a.style ? w.size() == (sphere ? 7u : 4u) : (w.size() == 4 || w.size() == 7);
  if (!ok)
    in.fail(
        fmt::format("{} columns; expected {}", w.size(),
                    !a.style ? std::string("4 (id vx vy vz) or 7 (sphere: id vx vy vz wx wy wz)")
                    : sphere ? std::string("7 for atom_style sphere (id vx vy vz wx wy wz)")
                             : fmt::format("4 for atom_style {} (id vx vy vz)", a.style->name)));
  const std::size_t k = ids.take(in.integer(w[0], "an atom id"), in);
  a.vx[k] = in.real(w[1], "vx");
  a.vy[k] = in.real(w[2], "vy");
  a.vz[k] = in.real(w[3], "vz");
  for (std::size_t i = 4; i < w.size(); ++i) in.real(w[i], "an angular velocity");
  a.velocity_line[k] = in.number();
}

struct Mass {
  double value;
  std::size_t line;
};

void mass_line(const LineReader& in, const Words& w, std::map<std::int64_t, Mass>& masses) {
  if (w.size() != 2) in.fail(fmt::format("{} columns; expected 2 (type mass)", w.size()));
  const std::int64_t type = in.integer(w[0], "an atom type");
  masses[type] = {in.real(w[1], "a mass"), in.number()};
}

// A section that ended before all N entries were there.
void check_count(const std::string& file, std::string_view section, std::size_t line,
                 std::size_t found, const Header& h) {
  if (found != static_cast<std::size_t>(h.atoms))
    throw InputError(
        fmt::format("{}:{}: the {} section has {} entries; expected one per atom, "
                    "{} (the header's '{} atoms', line {})",
                    file, line, section, found, h.atoms, h.atoms, h.atoms_line));
}

}  // namespace

ParticleState read_lammps_data(const std::filesystem::path& path) {
  LineReader in(path);
  const std::string& file = in.file();
  if (!in.next()) in.fail_at_end("expected a LAMMPS data file (a title line, then the header)");
  // Line 1 is the title, whatever it says.
  Header h;
  bool section = false;
  while (in.next()) {
    const Words w = in.words();
    if (w.empty()) continue;
    if (is_section(w)) {
      section = true;
      break;
    }
    header_line(in, w, h);
  }
  if (h.atoms < 0)
    throw InputError(
        fmt::format("{}: no '<N> atoms' line in the header (lines 2 to {}); a LAMMPS "
                    "data file with the atom count, the box and an Atoms section is "
                    "expected",
                    file, in.number()));
  for (int d = 0; d < 2; ++d)
    if (h.bounds_line[d] == 0)
      throw InputError(
          fmt::format("{}: no '<lo> <hi> {}' line in the header (lines 2 to {}); the "
                      "box bounds are expected",
                      file, d == 0 ? "xlo xhi" : "ylo yhi", in.number()));

  const auto n = static_cast<std::size_t>(h.atoms);
  Atoms a;
  for (auto* v : {&a.x, &a.y, &a.z, &a.vx, &a.vy, &a.vz}) v->assign(n, 0.0);
  for (auto* v : {&a.image_x, &a.image_y, &a.image_z}) v->assign(n, 0);
  a.atom_line.assign(n, 0);
  a.velocity_line.assign(n, 0);
  std::map<std::int64_t, Mass> masses;
  std::size_t masses_line = 0;
  foreign::IdSlots atom_ids(n), velocity_ids(n);
  std::size_t atoms = 0, velocities = 0;
  while (section) {
    const Words w = in.words();
    const std::string name = joined(w);
    const std::size_t line = in.number();
    if (name == "Atoms") {
      if (a.section_line != 0)
        in.fail(fmt::format("a second Atoms section (the first is at line {})", a.section_line));
      a.section_line = line;
      const std::string comment = in.comment();
      section = for_each_entry(in, [&](const Words& entry) {
        if (atoms == n)
          in.fail(
              fmt::format("more atoms than the header's '{} atoms' (line {}) in the Atoms "
                          "section (line {})",
                          n, h.atoms_line, a.section_line));
        if (!a.style) a.style = &style_of(in, comment, entry.size());
        atom_line(in, entry, a, atom_ids);
        ++atoms;
      });
      check_count(file, "Atoms", a.section_line, atoms, h);
    } else if (name == "Velocities") {
      if (a.velocities_line != 0)
        in.fail(fmt::format("a second Velocities section (the first is at line {})",
                            a.velocities_line));
      a.velocities_line = line;
      section = for_each_entry(in, [&](const Words& entry) {
        if (velocities == n)
          in.fail(
              fmt::format("more velocities than the header's '{} atoms' (line {}) in the "
                          "Velocities section (line {})",
                          n, h.atoms_line, a.velocities_line));
        velocity_line(in, entry, a, velocity_ids);
        ++velocities;
      });
      check_count(file, "Velocities", a.velocities_line, velocities, h);
    } else if (name == "Masses") {
      masses_line = line;
      section = for_each_entry(in, [&](const Words& entry) { mass_line(in, entry, masses); });
    } else {
      // Force-field coefficients, bonds, ...: nothing the model reads.
      section = for_each_entry(in, [](const Words&) {});
    }
  }
  if (a.section_line == 0)
    in.fail_at_end(
        fmt::format("no Atoms section; expected a line 'Atoms' followed by the {} atoms "
                    "of the header (line {})",
                    n, h.atoms_line));
  if (a.velocities_line == 0)
    in.fail_at_end(
        fmt::format("no Velocities section; granmd needs every atom's velocity, "
                    "expected a line 'Velocities' followed by {} lines 'id vx vy vz' "
                    "(write_data writes them)",
                    n));
  if (a.style != &kSphere && masses_line != 0) {
    const auto m = masses.find(a.type);
    if (m == masses.end())
      throw InputError(
          fmt::format("{}:{}: the Masses section has no mass for type {}, the type "
                      "of the atoms (line {}); expected 'type mass' lines",
                      file, masses_line, a.type, a.type_line));
    if (std::abs(m->second.value - 1) > kMassTolerance)
      throw InputError(
          fmt::format("{}:{}: type {} has mass {}; granmd's disks have unit mass, so "
                      "mass 1 is expected (rescale the units of the run that wrote "
                      "the file)",
                      file, m->second.line, a.type, m->second.value));
  }

  ParticleState s;
  const double L =
      foreign::square_side(h.hi[0] - h.lo[0], h.hi[1] - h.lo[1],
                           fmt::format("{}:{}-{}", file, h.bounds_line[0], h.bounds_line[1]));
  // 2D or 3D by the shared rule (foreign_frame.hpp): a data file records no boundaries (the
  // input script's `boundary` does), so the box is taken as periodic; without a 'zlo zhi' line it
  // has no z side (LAMMPS's default -0.5 0.5 is a 2D run's).
  foreign::ThirdDimension third;
  third.z = a.z;
  third.vz = a.vz;
  third.z_at = [&](std::size_t k) { return fmt::format("{}:{}", file, a.atom_line[k]); };
  third.vz_at = [&](std::size_t k) { return fmt::format("{}:{}", file, a.velocity_line[k]); };
  if (h.bounds_line[2] != 0) third.lz = h.hi[2] - h.lo[2];
  third.box_at =
      h.bounds_line[2] != 0
          ? fmt::format("lines {}-{}", h.bounds_line[0], h.bounds_line[2])
          : fmt::format("lines {}-{}, no 'zlo zhi' line", h.bounds_line[0], h.bounds_line[1]);
  s.dimension = foreign::frame_dimension(third, a.vx, a.vy, L);
  const bool three = s.dimension == 3;
  s.box = Box(L);
  s.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    // The image flags are kept (x + ix L is the unwrapped position LAMMPS tracked).
    std::int64_t ix = a.image_x[k], iy = a.image_y[k], iz = a.image_z[k];
    if (!foreign::into_box(a.x[k], h.lo[0], s.box, s.x[k], ix) ||
        !foreign::into_box(a.y[k], h.lo[1], s.box, s.y[k], iy) ||
        (three && !foreign::into_box(a.z[k], h.lo[2], s.box, s.z[k], iz)))
      throw InputError(
          fmt::format("{}:{}: atom id {} is at ({}, {}{}), more than {:g} box lengths "
                      "(L = {}) from the box; positions in or near the box are "
                      "expected",
                      file, a.atom_line[k], k + 1, a.x[k], a.y[k],
                      three ? fmt::format(", {}", a.z[k]) : "", foreign::kFarFactor, L));
    if (!foreign::set_image(ix, s.image_x[k]) || !foreign::set_image(iy, s.image_y[k]) ||
        (three && !foreign::set_image(iz, s.image_z[k])))
      throw InputError(
          fmt::format("{}:{}: atom id {} has image flags ({}, {}{}) beyond the 32-bit "
                      "range LAMMPS and granmd keep",
                      file, a.atom_line[k], k + 1, ix, iy, three ? fmt::format(", {}", iz) : ""));
    s.vx[k] = a.vx[k];
    s.vy[k] = a.vy[k];
    s.fx[k] = s.fy[k] = 0.0;
    if (three) {
      s.vz[k] = a.vz[k];
      s.fz[k] = 0.0;
    }
    s.id[k] = static_cast<std::int64_t>(k);
  }
  return s;
}

// ---- The registry's reader ---------------------------------------------------------------------

namespace {

// One state at t = 0 (a data file records no time).
class LammpsDataReader final : public IndexedTrajectoryReader {
 public:
  explicit LammpsDataReader(std::filesystem::path path)
      : IndexedTrajectoryReader(std::move(path), {0.0}, true) {}
  ParticleState frame(std::size_t) const override { return read_lammps_data(path_); }
};

}  // namespace

std::unique_ptr<TrajectoryReader> LammpsDataFormat::reader(const std::filesystem::path& path) {
  return std::make_unique<LammpsDataReader>(path);
}

}  // namespace granmd
