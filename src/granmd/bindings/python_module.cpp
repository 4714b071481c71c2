// granmd._granmd: the C++ engine and the per-frame analysis for Python (pybind11, Debian's
// pybind11-dev). python/granmd/ is the public face: its analysis classes (analyses.py) turn what
// a user holds (systems.py) into the arrays these functions take, and its Simulation wraps the
// compiled one.
//
// Nothing is computed twice: the analysis is FrameAnalysis (analysis/frame_analysis.hpp), the
// function the in-situ observer and `granmd analyze` call, its result is frame_tables(), the same
// tables as a run's analysis/frame_<step>.h5, and positions are put into the box by the readers'
// own rule (io/foreign_frame.hpp, into_box). So the Python numbers are the CLI's numbers for the
// same arrays in the same order, bit for bit.
#include <cerrno>
#include <cmath>
#include <string>

#include <pybind11/pybind11.h>

#include "granmd/bindings/bindings.hpp"
#include "granmd/core/error.hpp"
#include "granmd/core/units.hpp"
#include "granmd/version.hpp"

namespace py = pybind11;

namespace granmd::python {

void raise_file_not_found(const std::string& what, const std::string& path) {
  PyObject* e =
      PyObject_CallFunction(PyExc_FileNotFoundError, "iss", ENOENT, what.c_str(), path.c_str());
  if (e) {
    PyErr_SetObject(PyExc_FileNotFoundError, e);
    Py_DECREF(e);
  }
  throw py::error_already_set();
}

double finite(double value, const char* name) {
  if (!std::isfinite(value))
    throw InputError(std::string(name) + " = " + std::to_string(value) +
                     ": expected a finite number");
  return value;
}

}  // namespace granmd::python

PYBIND11_MODULE(_granmd, m) {
  using namespace granmd;
  using namespace granmd::python;
  m.doc() =
      "granmd's C++ core: the per-frame analysis and the engine (the granmd package wraps it)";
  m.attr("__version__") = std::string(kVersion);
  m.attr("units") = std::string(units::kStatement);

  // InputError -> ValueError, PhysicsError -> granmd.PhysicsError (a RuntimeError).
  static py::exception<PhysicsError> physics_error(m, "PhysicsError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const PhysicsError& e) { physics_error(e.what()); }
  });

  register_frame_analysis(m);
  register_simulation(m);
}
