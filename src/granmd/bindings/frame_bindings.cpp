// The per-frame analysis for Python: FrameAnalysis on numpy columns, its result as the frame
// file's tables (frame_tables: names, units, definitions), and the readers' rule that puts a
// coordinate into the box [0, L) (foreign::into_box), and the descriptions of the per-frame
// numbers (frame_schema.hpp) so that Python does not retype them. python/granmd/analyses.py builds
// the analysis classes on these; nothing here computes physics of its own.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/analysis/observables.hpp"
#include "granmd/bindings/bindings.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/box.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/foreign_frame.hpp"

namespace py = pybind11;

namespace granmd::python {
namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A 1D float64 array of n values, viewed in place (forcecast has made it contiguous doubles; the
// caller's reference keeps it alive for the call).
std::span<const double> column(const Doubles& a, const char* name, py::ssize_t n) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw InputError(std::string(name) + ": expected a 1D array of " + std::to_string(n) +
                     " values");
  return {a.data(), static_cast<std::size_t>(n)};
}

py::array_t<double> numpy_of(const std::vector<double>& v) {
  py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

// An M^D lattice field (row-major, x fastest: analysis/coarse_grain.hpp) as a numpy array
// [y, x] (D = 2) or [z, y, x] (D = 3).
template <class T>
py::array_t<T> field_of(const std::vector<T>& v, int m, int dimension) {
  py::array_t<T> out(std::vector<py::ssize_t>(static_cast<std::size_t>(dimension), m));
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

// One table as {"definition", "columns": {name: array}, "scalars": {name: value},
// "units": {name: unit}, "definitions": {name: text}}: column and scalar names never collide
// within a table (analysis_file.cpp checks), so one units dict serves both.
py::dict dict_of(const analysis::Table& t) {
  py::dict columns, scalars, units, definitions;
  for (const auto& c : t.columns) {
    columns[py::str(c.name)] = numpy_of(c.values);
    units[py::str(c.name)] = c.units;
    definitions[py::str(c.name)] = c.definition;
  }
  for (const auto& s : t.scalars) {
    scalars[py::str(s.name)] = s.value;
    units[py::str(s.name)] = s.units;
    definitions[py::str(s.name)] = s.definition;
  }
  py::dict d;
  d["definition"] = t.definition;
  d["columns"] = columns;
  d["scalars"] = scalars;
  d["units"] = units;
  d["definitions"] = definitions;
  return d;
}

// The analysis parameters, checked here so that a bad one is a ValueError naming it, never a
// silent default: M = 0 is "round(L / cell_side)" (analysis.lattice = 0 in a config), a negative
// M is refused (FrameAnalysis itself would take any M <= 0 as "derive it").
analysis::FrameAnalysisParams frame_params(int lattice, double cell_side, double cluster_cut,
                                           bool clusters, bool fields) {
  if (lattice < 0)
    throw InputError(
        fmt::format("lattice = {}: expected M >= 2 boxes per side, or 0 for "
                    "round(L / cell_side)",
                    lattice));
  if (!(std::isfinite(cell_side) && cell_side > 0))
    throw InputError(fmt::format("cell_side = {}: expected a finite length > 0", cell_side));
  if (!(std::isfinite(cluster_cut) && cluster_cut > 0))
    throw InputError(fmt::format("cluster_cut = {}: expected a finite length > 0", cluster_cut));
  analysis::FrameAnalysisParams params;
  params.cell_side = cell_side;
  params.cluster_cut = cluster_cut;
  params.clusters = clusters;
  params.keep_grid = fields;
  return params;
}

void check_frame(double box_length, double time) {
  if (!(std::isfinite(box_length) && box_length > 0))
    throw InputError(fmt::format("box_length = {}: expected a finite side > 0", box_length));
  finite(time, "time");
}

// A frame's result as Python sees it: its tables (those of a frame file), M, the box side and,
// with `fields`, the lattice fields count, psi, u and v by component (ux, uy[, uz], vx, ...).
template <int D>
py::dict frame_dict(const analysis::FrameResult<D>& r, double box_length, bool fields) {
  py::dict tables;
  for (const analysis::Table& t : analysis::frame_tables(r)) tables[py::str(t.name)] = dict_of(t);
  py::dict out;
  out["tables"] = tables;
  out["lattice"] = r.lattice;
  out["cell_side"] = box_length / r.lattice;
  out["dimension"] = D;
  if (fields) {
    const int m = r.grid.lattice.size();
    py::dict f;
    f["count"] = field_of(r.grid.count, m, D);
    f["psi"] = field_of(r.grid.psi, m, D);
    const char* axis[] = {"x", "y", "z"};
    for (int d = 0; d < D; ++d) {
      f[py::str(std::string("u") + axis[d])] = field_of(r.grid.u[d], m, D);
      f[py::str(std::string("v") + axis[d])] = field_of(r.grid.v[d], m, D);
    }
    out["fields"] = f;
  }
  return out;
}

// x, y in [0, L) (python/granmd wraps them with wrap_into_box), id order.
py::dict analyze_frame(const Doubles& x, const Doubles& y, const Doubles& vx, const Doubles& vy,
                       double box_length, double time, int lattice, double cell_side,
                       double cluster_cut, bool clusters, bool fields) {
  check_frame(box_length, time);
  const py::ssize_t n = x.ndim() == 1 ? x.shape(0) : -1;
  if (n < 0) throw InputError("x: expected a 1D array");
  const std::span<const double> xs = column(x, "x", n), ys = column(y, "y", n);
  const std::span<const double> vxs = column(vx, "vx", n), vys = column(vy, "vy", n);
  const analysis::FrameAnalysis analyse(
      frame_params(lattice, cell_side, cluster_cut, clusters, fields));
  analysis::FrameResult<2> r;
  {
    py::gil_scoped_release unlocked;  // the analysis touches no Python object
    r = analyse.compute<2>({xs, ys}, {vxs, vys}, box_length, lattice, time);
  }
  return frame_dict(r, box_length, fields);
}

// The same for a 3D frame: x, y, z in [0, L) (a cube), id order; no vortices (FrameResult<3>).
py::dict analyze_frame3(const Doubles& x, const Doubles& y, const Doubles& z, const Doubles& vx,
                        const Doubles& vy, const Doubles& vz, double box_length, double time,
                        int lattice, double cell_side, double cluster_cut, bool clusters,
                        bool fields) {
  check_frame(box_length, time);
  const py::ssize_t n = x.ndim() == 1 ? x.shape(0) : -1;
  if (n < 0) throw InputError("x: expected a 1D array");
  const std::span<const double> xs = column(x, "x", n), ys = column(y, "y", n),
                                zs = column(z, "z", n);
  const std::span<const double> vxs = column(vx, "vx", n), vys = column(vy, "vy", n),
                                vzs = column(vz, "vz", n);
  const analysis::FrameAnalysis analyse(
      frame_params(lattice, cell_side, cluster_cut, clusters, fields));
  analysis::FrameResult<3> r;
  {
    py::gil_scoped_release unlocked;
    r = analyse.compute<3>({xs, ys, zs}, {vxs, vys, vzs}, box_length, lattice, time);
  }
  return frame_dict(r, box_length, fields);
}

// One coordinate column into [0, L) from the box's lower corner `origin`, by the rule of every
// granmd reader (foreign::into_box: x - origin, folded by Box::wrap), with the box lengths taken
// off as images. A value that is not finite or lies more than foreign::kFarFactor (1e6) box
// lengths away is refused naming `name` and the row: 1e300 mod L keeps no digit of the position.
std::pair<py::array_t<double>, py::array_t<std::int64_t>> wrap_into_box(const Doubles& c,
                                                                        double box_length,
                                                                        double origin,
                                                                        const std::string& name) {
  if (!(std::isfinite(box_length) && box_length > 0))
    throw InputError(fmt::format("box: the side must be finite and > 0, got {}", box_length));
  finite(origin, "origin");
  if (c.ndim() != 1) throw InputError(name + ": expected a 1D array");
  const py::ssize_t n = c.shape(0);
  py::array_t<double> out(n);
  py::array_t<std::int64_t> images(n);
  const Box box(box_length);
  const double* in = c.data();
  double* u = out.mutable_data();
  std::int64_t* k = images.mutable_data();
  for (py::ssize_t i = 0; i < n; ++i) {
    k[i] = 0;
    if (!foreign::into_box(in[i], origin, box, u[i], k[i]))
      throw InputError(
          fmt::format("{}: row {} is {}, {} box lengths (L = {}) from the box [{}, {}); "
                      "positions must be finite and within {:g} box lengths",
                      name, i, in[i], (in[i] - origin) / box_length, box_length, origin,
                      origin + box_length, foreign::kFarFactor));
  }
  return {out, images};
}

using analysis::FieldDescription;
using analysis::FieldNumber;
using analysis::FrameNumber;
using analysis::InSummary;
using analysis::kFieldNumbers;
using analysis::kFields;
using analysis::kFrameNumbers;
using analysis::Reduced;

// The reduction's table of a Reduced group, as its CSV is named (run_layout::kTableFiles).
py::object reduced_table(Reduced r) {
  switch (r) {
    case Reduced::velocity: return py::str("velocity_stats");
    case Reduced::vortices: return py::str("lengths");
    case Reduced::clusters: return py::str("clusters");
    case Reduced::no: break;
  }
  return py::none();
}

const char* summary_word(InSummary s) {
  switch (s) {
    case InSummary::value: return "value";
    case InSummary::value_and_stderr: return "value_and_stderr";
    case InSummary::no: break;
  }
  return "no";
}

// Every single-valued number of a D-dimensional frame (kFrameNumbers<D>, then kFieldNumbers<D>
// for psi and u), as the frame files and the reductions name and define them.
template <int D>
py::list observables() {
  py::list out;
  for (const FrameNumber<D>& n : kFrameNumbers<D>) {
    py::dict o;
    o["name"] = std::string(n.name);
    o["table"] = n.stored() ? py::object(py::str(std::string(n.table))) : py::none();
    o["units"] = std::string(n.units);
    o["definition"] = std::string(n.definition);
    o["reduced_table"] = reduced_table(n.reduced);
    o["reduced_column"] =
        n.reduced == Reduced::no ? py::object(py::none()) : py::str(std::string(n.reduced_name()));
    o["stderr_column"] = n.table_stderr;
    o["summary"] = summary_word(n.summary);
    out.append(o);
  }
  for (const FieldDescription<D>& field : kFields<D>)
    for (const FieldNumber<D>& n : kFieldNumbers<D>)
      for (int d = 0; d < (n.per_component ? field.components : 1); ++d) {
        py::dict o;
        o["name"] = analysis::field_number_name(n, d, field.components);
        o["table"] = std::string(field.name) + "/" + std::string(n.table);
        o["units"] = std::string(n.units);
        o["definition"] = std::string(n.definition);
        o["reduced_table"] = py::none();
        o["reduced_column"] = py::none();
        o["stderr_column"] = false;
        o["summary"] = "no";
        out.append(o);
      }
  return out;
}

}  // namespace

void register_frame_analysis(py::module_& m) {
  const Config d = default_config();
  m.def("analyze_frame", &analyze_frame, py::arg("x"), py::arg("y"), py::arg("vx"), py::arg("vy"),
        py::arg("box_length"), py::arg("time") = 0.0, py::arg("lattice") = d.analysis.lattice,
        py::arg("cell_side") = d.analysis.cell_side,
        py::arg("cluster_cut") = d.analysis.cluster_cut, py::arg("clusters") = true,
        py::arg("fields") = false,
        "FrameAnalysis of one 2D frame, as `granmd analyze` runs it.\n\n"
        "x, y: positions in [0, L) (R1), vx, vy: velocities (R1/tau), 1D float64 arrays in id\n"
        "order; box_length: L (R1); time: the frame's t (tau, finite); lattice: M boxes per side\n"
        "(>= 2), 0 for round(L / cell_side); cell_side, cluster_cut: lengths (R1, > 0);\n"
        "clusters: run friends-of-friends; fields: also return the lattice fields.\n"
        "Returns {'tables': the frame file's tables, 'lattice', 'cell_side', 'dimension',\n"
        "['fields']}. Raises ValueError naming a bad argument.");
  m.def("analyze_frame3", &analyze_frame3, py::arg("x"), py::arg("y"), py::arg("z"), py::arg("vx"),
        py::arg("vy"), py::arg("vz"), py::arg("box_length"), py::arg("time") = 0.0,
        py::arg("lattice") = d.analysis.lattice, py::arg("cell_side") = d.analysis.cell_side,
        py::arg("cluster_cut") = d.analysis.cluster_cut, py::arg("clusters") = true,
        py::arg("fields") = false,
        "FrameAnalysis of one 3D frame (positions in the cube [0, L)^3, id order): as\n"
        "analyze_frame, on the M^3 lattice, without vortices (a 3D frame file's tables).");
  m.def(
      "observables",
      [](int dimension) {
        if (dimension != 2 && dimension != 3)
          throw InputError(fmt::format("dimension = {}: expected 2 or 3", dimension));
        return dimension == 2 ? observables<2>() : observables<3>();
      },
      py::arg("dimension") = 2,
      "The single-valued numbers of a frame of this dimension (2 or 3), each once, as C++ states\n"
      "them (analysis/frame_schema.hpp): a list of dicts with 'name', 'table' (its frame-file\n"
      "table; None: derived by the reductions only), 'units', 'definition', 'reduced_table'\n"
      "(the reduction's per-time table that averages it over runs, or None), 'reduced_column',\n"
      "'stderr_column' (that table also has <column>_stderr) and 'summary' ('no', 'value',\n"
      "'value_and_stderr': what summary.json shows).");
  m.def("wrap_into_box", &wrap_into_box, py::arg("column"), py::arg("box_length"),
        py::arg("origin"), py::arg("name") = "positions",
        "One coordinate column (1D float64, any length unit) put into [0, L) from the box's\n"
        "lower corner `origin` by the rule of granmd's file readers (same bits as `granmd\n"
        "analyze` reading the same numbers). Returns (wrapped column, images as int64): the\n"
        "column equals wrapped + images * L up to rounding. Raises ValueError naming `name` and\n"
        "the row for a value that is not finite or lies more than 1e6 box lengths away.");
}

}  // namespace granmd::python
