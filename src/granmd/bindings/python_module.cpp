// granmd._granmd: the C++ engine and the per-frame analysis for Python (pybind11, Debian's
// pybind11-dev). python/granmd/__init__.py is the public face: it checks and converts the user's
// arrays (any box origin, 2 or 3 columns) and calls these functions with positions in [0, L).
//
// Nothing is computed here: analyze_frame is FrameAnalysis (analysis/frame_analysis.hpp), the
// function the in-situ observer and `granmd analyze` call, and its result is frame_tables(), the
// same tables (names, units, definitions) as a run's analysis/frame_<step>.h5. So the Python
// numbers are the CLI's numbers for the same arrays in the same order.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "granmd/analysis/frame_analysis.hpp"
#include "granmd/core/units.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/run/simulation_start.hpp"
#include "granmd/version.hpp"

namespace py = pybind11;

namespace granmd::python {
namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A 1D float64 array of n values, viewed in place (forcecast has made it contiguous doubles; the
// caller's reference keeps it alive for the call).
std::span<const double> column(const Doubles& a, const char* name, py::ssize_t n) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw InputError(std::string(name) + ": expected a 1D array of " + std::to_string(n) + " values");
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

analysis::FrameAnalysisParams frame_params(double cell_side, double cluster_cut, bool clusters,
                                           bool fields) {
  analysis::FrameAnalysisParams params;
  params.cell_side = cell_side;
  params.cluster_cut = cluster_cut;
  params.clusters = clusters;
  params.keep_grid = fields;
  return params;
}

// A frame's result as Python sees it: its tables (those of a frame file), M, the box side and,
// with `fields`, the lattice fields count, psi, u and v by component (ux, uy[, uz], vx, ...).
template <int D>
py::dict frame_dict(const analysis::FrameResultD<D>& r, double box_length, bool fields) {
  py::dict tables;
  for (const analysis::Table& t : analysis::frame_tables(r)) tables[py::str(t.name)] = dict_of(t);
  py::dict out;
  out["tables"] = tables;
  out["lattice"] = r.lattice;
  out["cell_side"] = box_length / r.lattice;
  out["dimension"] = D;
  if (fields) {
    const int m = r.grid.lattice.size();
    std::array<const std::vector<double>*, D> u, v;
    if constexpr (D == 2) {
      u = {&r.grid.ux, &r.grid.uy};
      v = {&r.grid.vx, &r.grid.vy};
    } else {
      for (int d = 0; d < D; ++d) {
        u[d] = &r.grid.u[d];
        v[d] = &r.grid.v[d];
      }
    }
    py::dict f;
    f["count"] = field_of(r.grid.count, m, D);
    f["psi"] = field_of(r.grid.psi, m, D);
    const char* axis[] = {"x", "y", "z"};
    for (int d = 0; d < D; ++d) {
      f[py::str(std::string("u") + axis[d])] = field_of(*u[d], m, D);
      f[py::str(std::string("v") + axis[d])] = field_of(*v[d], m, D);
    }
    out["fields"] = f;
  }
  return out;
}

// x, y in [0, L) (python/granmd/__init__.py wraps them), id order.
py::dict analyze_frame(const Doubles& x, const Doubles& y, const Doubles& vx, const Doubles& vy,
                       double box_length, double time, int lattice, double cell_side,
                       double cluster_cut, bool clusters, bool fields) {
  const py::ssize_t n = x.ndim() == 1 ? x.shape(0) : -1;
  if (n < 0) throw InputError("x: expected a 1D array");
  const std::span<const double> xs = column(x, "x", n), ys = column(y, "y", n);
  const std::span<const double> vxs = column(vx, "vx", n), vys = column(vy, "vy", n);
  const analysis::FrameAnalysis analyse(frame_params(cell_side, cluster_cut, clusters, fields));
  analysis::FrameResult r;
  {
    py::gil_scoped_release unlocked;  // the analysis touches no Python object
    r = analyse(xs, ys, vxs, vys, box_length, lattice, time);
  }
  return frame_dict(r, box_length, fields);
}

// The same for a 3D frame: x, y, z in [0, L) (a cube), id order; no vortices (FrameResult3).
py::dict analyze_frame3(const Doubles& x, const Doubles& y, const Doubles& z, const Doubles& vx,
                        const Doubles& vy, const Doubles& vz, double box_length, double time,
                        int lattice, double cell_side, double cluster_cut, bool clusters,
                        bool fields) {
  const py::ssize_t n = x.ndim() == 1 ? x.shape(0) : -1;
  if (n < 0) throw InputError("x: expected a 1D array");
  const std::span<const double> xs = column(x, "x", n), ys = column(y, "y", n), zs = column(z, "z", n);
  const std::span<const double> vxs = column(vx, "vx", n), vys = column(vy, "vy", n),
                                vzs = column(vz, "vz", n);
  const analysis::FrameAnalysis analyse(frame_params(cell_side, cluster_cut, clusters, fields));
  analysis::FrameResult3 r;
  {
    py::gil_scoped_release unlocked;
    r = analyse(xs, ys, zs, vxs, vys, vzs, box_length, lattice, time);
  }
  return frame_dict(r, box_length, fields);
}

// ---- the engine ---------------------------------------------------------------------------
// A Simulation as `granmd run` starts it (run/simulation_start.hpp): the resolved configuration,
// its initial state (random placement or initial.file) at t = -initial.relax_time, the elastic
// stage without friction, friction from t = 0 on. Arrays come out in id order.
class PySimulation {
 public:
  PySimulation(const std::string& config_file, const std::vector<std::string>& overrides)
      : start_(start_simulation(load_config(config_file, overrides))) {}
  static PySimulation from_toml(const std::string& text, const std::vector<std::string>& overrides) {
    Config c = parse_config(text, "<toml text>", overrides);
    return PySimulation(start_simulation(std::move(c)));
  }

  // Advances by `steps` velocity-Verlet steps, switching friction on at step 0 exactly.
  void advance(std::int64_t steps) {
    if (steps < 0) throw InputError("advance: steps must be >= 0, got " + std::to_string(steps));
    py::gil_scoped_release unlocked;
    advance_through_stages(*start_.simulation, steps);
  }

  py::array_t<double> positions() const {
    return rows(&ParticleState::x, &ParticleState::y, &ParticleState::z);
  }
  py::array_t<double> velocities() const {
    return rows(&ParticleState::vx, &ParticleState::vy, &ParticleState::vz);
  }
  // The box crossings since the initial state: positions + images * L are the unwrapped
  // positions (for displacements and the MSD).
  py::array_t<std::int32_t> images() const {
    return rows(&ParticleState::image_x, &ParticleState::image_y, &ParticleState::image_z);
  }
  py::array_t<double> unwrapped_positions() const {
    const ParticleState& s = state();
    py::array_t<double> out = positions();
    const py::array_t<std::int32_t> im = images();
    double* p = out.mutable_data();
    const std::int32_t* k = im.data();
    const std::size_t d = static_cast<std::size_t>(s.dimension);
    for (std::size_t i = 0; i < d * s.size(); ++i) p[i] += k[i] * s.box.length;
    return out;
  }
  double time() const { return state().time; }
  std::int64_t step() const { return state().step; }
  double box_length() const { return state().box.length; }
  int dimension() const { return state().dimension; }
  double dt() const { return start_.simulation->dt(); }
  double dissipated_energy() const { return state().dissipated; }
  std::string config_toml() const { return to_toml(start_.config); }

  py::dict thermo() const {
    const std::vector<double> row = thermo_row(start_.simulation->thermo());
    const std::vector<std::string>& names = thermo_columns();
    py::dict d;
    for (std::size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = row[i];
    return d;
  }

 private:
  explicit PySimulation(StartedSimulation s) : start_(std::move(s)) {}
  const ParticleState& state() const { return start_.simulation->state(); }

  // [N, d] in id order (the engine may keep particles in another order: spatial sorting); the
  // third array is read in 3D only.
  template <class T>
  py::array_t<T> rows(std::vector<T> ParticleState::*a, std::vector<T> ParticleState::*b,
                      std::vector<T> ParticleState::*c) const {
    const ParticleState& s = state();
    const std::size_t d = static_cast<std::size_t>(s.dimension);
    py::array_t<T> out({static_cast<py::ssize_t>(s.size()), static_cast<py::ssize_t>(d)});
    T* p = out.mutable_data();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto k = static_cast<std::size_t>(s.id[i]);
      p[d * k] = (s.*a)[i];
      p[d * k + 1] = (s.*b)[i];
      if (d == 3) p[d * k + 2] = (s.*c)[i];
    }
    return out;
  }

  StartedSimulation start_;
};

}  // namespace
}  // namespace granmd::python

PYBIND11_MODULE(_granmd, m) {
  using namespace granmd;
  using namespace granmd::python;
  m.doc() = "granmd's C++ core: per-frame analysis and the engine (see the granmd package)";
  m.attr("__version__") = std::string(kVersion);
  m.attr("units") = std::string(units::kStatement);

  // InputError -> ValueError, PhysicsError -> granmd.PhysicsError (a RuntimeError).
  static py::exception<PhysicsError> physics_error(m, "PhysicsError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const PhysicsError& e) {
      physics_error(e.what());
    }
  });

  const Config d = default_config();
  m.def("analyze_frame", &analyze_frame, py::arg("x"), py::arg("y"), py::arg("vx"), py::arg("vy"),
        py::arg("box_length"), py::arg("time") = 0.0, py::arg("lattice") = d.analysis.lattice,
        py::arg("cell_side") = d.analysis.cell_side, py::arg("cluster_cut") = d.analysis.cluster_cut,
        py::arg("clusters") = true, py::arg("fields") = false,
        "FrameAnalysis of one frame (positions in [0, L), id order): the tables of a frame file");
  m.def("analyze_frame3", &analyze_frame3, py::arg("x"), py::arg("y"), py::arg("z"), py::arg("vx"),
        py::arg("vy"), py::arg("vz"), py::arg("box_length"), py::arg("time") = 0.0,
        py::arg("lattice") = d.analysis.lattice, py::arg("cell_side") = d.analysis.cell_side,
        py::arg("cluster_cut") = d.analysis.cluster_cut, py::arg("clusters") = true,
        py::arg("fields") = false,
        "FrameAnalysis of one 3D frame (positions in the cube [0, L)^3, id order): the tables of a "
        "3D frame file");

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init<const std::string&, const std::vector<std::string>&>(), py::arg("config_file"),
           py::arg("overrides") = std::vector<std::string>{})
      .def_static("from_toml", &PySimulation::from_toml, py::arg("text"),
                  py::arg("overrides") = std::vector<std::string>{})
      .def("advance", &PySimulation::advance, py::arg("steps"))
      .def_property_readonly("positions", &PySimulation::positions)
      .def_property_readonly("velocities", &PySimulation::velocities)
      .def_property_readonly("images", &PySimulation::images)
      .def_property_readonly("unwrapped_positions", &PySimulation::unwrapped_positions)
      .def_property_readonly("time", &PySimulation::time)
      .def_property_readonly("step", &PySimulation::step)
      .def_property_readonly("box_length", &PySimulation::box_length)
      .def_property_readonly("dimension", &PySimulation::dimension)
      .def_property_readonly("dt", &PySimulation::dt)
      .def_property_readonly("dissipated_energy", &PySimulation::dissipated_energy)
      .def_property_readonly("config_toml", &PySimulation::config_toml)
      .def("thermo", &PySimulation::thermo);
}
