#pragma once
// The parts of the extension granmd._granmd (pybind11), each registered by its own file:
// frame_bindings.cpp (the per-frame analysis and the box wrap) and simulation_bindings.cpp (the
// engine as Simulation, the trajectory writers). python_module.cpp defines the module.
#include <string>

#include <pybind11/pybind11.h>

namespace granmd::python {

void register_frame_analysis(pybind11::module_& m);
void register_simulation(pybind11::module_& m);

// Raises Python's FileNotFoundError(ENOENT, what, path): what Python users expect of a missing
// file (an OSError with errno and filename), where InputError would be a ValueError.
[[noreturn]] void raise_file_not_found(const std::string& what, const std::string& path);

// A finite number, else ValueError naming it: NaN and inf are never a time or a length here.
double finite(double value, const char* name);

}  // namespace granmd::python
