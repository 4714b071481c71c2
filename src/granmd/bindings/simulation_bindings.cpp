// The engine for Python: a Simulation started as `granmd run` starts one
// (run/simulation_start.hpp), whose positions and velocities can be set, stepped in chunks that let
// Ctrl-C through, and the run's trajectory writers (H5MD, GSD, extended XYZ; io/) attached to it.
// The physics is the engine's; this file sequences it for an interpreter.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "granmd/bindings/bindings.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/io/foreign_frame.hpp"
#include "granmd/io/trajectory_formats.hpp"
#include "granmd/observe/thermo.hpp"
#include "granmd/observe/trigger.hpp"
#include "granmd/run/simulation_start.hpp"
#include "granmd/version.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace granmd::python {
namespace {

using Doubles = py::array_t<double, py::array::c_style | py::array::forcecast>;
constexpr std::int64_t kMaxStep = std::numeric_limits<std::int64_t>::max();

[[noreturn]] void raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

// ---- trajectory writers -------------------------------------------------------------------
// One trajectory file written by the run's own writer: H5MD (.h5, .h5md), GSD (.gsd) or extended
// XYZ (.xyz), frames in id order at the steps of a Trigger (every `every` steps, or at `times`),
// from t = 0 on (the friction stage, as output.trajectory_times; GSD's step is unsigned). The file
// is written as "<path>.partial" and renamed to `path` by close(), so `path` exists only when
// whole; a writer never closed leaves the .partial holding every frame written.
class TrajectoryWriter {
 public:
  TrajectoryWriter(const std::string& path, std::int64_t every, std::vector<double> times,
                   std::string format, bool overwrite)
      : path_(path), every_(every), times_(std::move(times)), format_(std::move(format)) {
    // The trajectory formats of the registry (io/trajectory_formats.hpp), by name or extension.
    const auto trajectory = [](const TrajectoryFormatFacts& f) { return f.writes.many_frames; };
    if (format_.empty()) {
      const std::string ext = path_.extension().string();
      for (const TrajectoryFormatEntry& e : trajectory_formats())
        if (trajectory(e.facts) && !ext.empty() &&
            (ext == e.facts.extension || ext == e.facts.other_extension))
          format_ = e.facts.name;
      if (format_.empty())
        throw InputError(fmt::format("path = '{}': give format={} (the extension '{}' names none)",
                                     path, format_names(trajectory, "'"), ext));
    }
    entry_ = find_trajectory_format(format_);
    if (!entry_ || !trajectory(entry_->facts))
      throw InputError(
          fmt::format("format = '{}': expected {}", format_, format_names(trajectory, "'")));
    if ((every_ > 0) == !times_.empty())
      throw InputError("TrajectoryWriter: give either every (steps, > 0) or times (tau), not both");
    if (every_ < 0) throw InputError(fmt::format("every = {}: expected steps > 0", every_));
    for (double t : times_)
      if (!(std::isfinite(t) && t >= 0))
        throw InputError(
            fmt::format("times: {} is not a time >= 0 (frames are written in the "
                        "friction stage, t >= 0, as output.trajectory_times)",
                        t));
    const fs::path dir = path_.parent_path().empty() ? fs::path(".") : path_.parent_path();
    if (!fs::is_directory(dir))
      raise_file_not_found("TrajectoryWriter: no such directory", dir.string());
    if (!overwrite && fs::exists(path_))
      raise(PyExc_FileExistsError, fmt::format("TrajectoryWriter: '{}' exists (pass overwrite=True "
                                               "to replace it when the writer is closed)",
                                               path));
  }

  // Opens the file for a simulation's configuration (N, box, provenance): the trigger's times
  // become steps with its dt, as the run driver does (Trigger::at_times).
  void open(const Config& c, double dt) {
    if (is_open())
      throw InputError(fmt::format("TrajectoryWriter '{}' is already attached", path_.string()));
    if (closed_) throw InputError(fmt::format("TrajectoryWriter '{}' is closed", path_.string()));
    trigger_ = every_ > 0 ? Trigger::every(every_) : Trigger::at_times(times_, dt);
    writer_ = entry_->writer();
    writer_->open(path_, static_cast<std::size_t>(c.system.n_particles), c.box_length(),
                  {to_toml(c), kVersion, kGitRevision, c.output.author, c.initial.seed,
                   c.potential.r1, c.system.dimension});
  }
  bool due(std::int64_t step) const { return is_open() && step >= 0 && trigger_(step); }
  // The first step after `step` at which a frame is due (kMaxStep: none).
  std::int64_t next_after(std::int64_t step) const {
    if (!is_open()) return kMaxStep;
    const std::int64_t next = trigger_.next_after(std::max<std::int64_t>(step, -1));
    return next > step ? next : kMaxStep;  // an overflowing stride multiple: none
  }
  void write(const ParticleState& s) {
    if (is_open()) writer_->append(s);
    ++frames_;
  }
  void close() {
    if (writer_) writer_->close();
    closed_ = true;
  }
  bool is_open() const { return writer_ && writer_->is_open(); }
  std::string path() const { return path_.string(); }
  const std::string& format() const { return format_; }
  std::size_t frames() const { return frames_; }

 private:
  fs::path path_;
  std::int64_t every_;
  std::vector<double> times_;
  std::string format_;
  Trigger trigger_;
  const TrajectoryFormatEntry* entry_ = nullptr;      // the format's row in the registry
  std::unique_ptr<granmd::TrajectoryWriter> writer_;  // from open() on
  std::size_t frames_ = 0;
  bool closed_ = false;
};

// ---- the engine ---------------------------------------------------------------------------
// A Simulation as `granmd run` starts it: the resolved configuration, its initial state (random
// placement or initial.file) at t = -initial.relax_time, the elastic stage without friction,
// friction from t = 0 on. Arrays come out, and go in, in id order.
class PySimulation {
 public:
  static PySimulation from_file(const std::string& config_file,
                                const std::vector<std::string>& overrides) {
    if (!fs::exists(config_file)) raise_file_not_found("no such configuration file", config_file);
    return PySimulation(load_config(config_file, overrides));
  }
  static PySimulation from_toml(const std::string& text,
                                const std::vector<std::string>& overrides) {
    return PySimulation(parse_config(text, "<toml text>", overrides));
  }

  // `steps` velocity-Verlet steps, friction switched on at step 0 exactly, frames written where
  // the writers' triggers fire. Stepping runs without the GIL in chunks of ~20-200 ms of work,
  // between which a pending signal (Ctrl-C: KeyboardInterrupt) stops it at a whole step. Chunks
  // change no bit: every advance() returns with full-step velocities (the closing half kick
  // done), exactly as the run driver's stops at its observers.
  void advance(std::int64_t steps) {
    if (steps < 0) throw InputError(fmt::format("steps = {}: expected >= 0", steps));
    const std::int64_t start = state().step;
    if (start > 0 && steps > kMaxStep - start)  // (for start <= 0 the sum cannot overflow)
      raise(PyExc_OverflowError, fmt::format("steps = {}: step {} + steps exceeds the largest step "
                                             "{} (int64)",
                                             steps, start, kMaxStep));
    const std::int64_t end = start + steps;
    std::int64_t chunk = 16;
    while (state().step < end) {
      const std::int64_t step = state().step;
      std::int64_t next = end;
      for (const auto& w : writers_) next = std::min(next, w->next_after(step));
      const std::int64_t n = std::min(next - step, chunk);
      const auto t0 = std::chrono::steady_clock::now();
      {
        py::gil_scoped_release unlocked;  // the engine touches no Python object
        advance_through_stages(*start_.simulation, n);
      }
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (seconds < 0.02 && chunk < (std::int64_t{1} << 30))
        chunk *= 2;
      else if (seconds > 0.2 && chunk > 1)
        chunk /= 2;
      write_due_frames();
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    }
  }

  // Advances to the step nearest t / dt (t in tau, finite, not before the current time).
  void run_until(double t) {
    finite(t, "t");
    const double dt = start_.simulation->dt();
    if (!(std::abs(t / dt) < 9e18))
      throw InputError(fmt::format("t = {}: {} steps of dt = {} is beyond int64", t, t / dt, dt));
    const std::int64_t target = std::llround(t / dt);
    if (target < state().step)
      throw InputError(
          fmt::format("t = {} is before the simulation's time {} (step {}); a "
                      "simulation only runs forward",
                      t, state().time, state().step));
    advance(target - state().step);
  }

  void attach(const std::shared_ptr<TrajectoryWriter>& w) {
    for (const auto& have : writers_)
      if (have.get() == w.get() || have->path() == w->path())
        throw InputError(fmt::format("a writer of '{}' is already attached", w->path()));
    w->open(start_.config, start_.simulation->dt());
    writers_.push_back(w);
    if (w->due(state().step)) w->write(state());  // the frame of the current step, as a run's first
  }
  void close() {
    for (const auto& w : writers_) w->close();
    writers_.clear();
  }
  std::vector<std::shared_ptr<TrajectoryWriter>> writers() const { return writers_; }

  py::array_t<double> positions() const {
    return rows(&ParticleState::x, &ParticleState::y, &ParticleState::z);
  }
  py::array_t<double> velocities() const {
    return rows(&ParticleState::vx, &ParticleState::vy, &ParticleState::vz);
  }
  // New positions (N, d) in id order, any unwrapped values within 1e6 box lengths: wrapped into
  // [0, L) by the readers' rule, their box lengths kept as the image counts (so
  // unwrapped_positions returns them). The engine is rebuilt on the new state (lists and forces
  // from scratch, as at a start), so stepping on continues from it; an overlapping pair of
  // cores is a ValueError and the simulation keeps its old state.
  void set_positions(const Doubles& p) {
    ParticleState s = state();
    check_rows(p, "positions", s);
    const std::size_t d = static_cast<std::size_t>(s.dimension);
    std::vector<double>* c[] = {&s.x, &s.y, &s.z};
    std::vector<std::int32_t>* im[] = {&s.image_x, &s.image_y, &s.image_z};
    s.image_x.resize(s.size());
    s.image_y.resize(s.size());
    if (d == 3) s.image_z.resize(s.size());
    const double* in = p.data();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto k = static_cast<std::size_t>(s.id[i]);
      for (std::size_t a = 0; a < d; ++a) {
        std::int64_t image = 0;
        const double x = in[d * k + a];
        if (!foreign::into_box(x, 0.0, s.box, (*c[a])[i], image) ||
            !foreign::set_image(image, (*im[a])[i]))
          throw InputError(
              fmt::format("positions: row {} column {} is {}; positions must be finite "
                          "and within {:g} box lengths (L = {}) of the box [0, L)",
                          k, a, x, foreign::kFarFactor, s.box.length));
      }
    }
    restart_from(std::move(s), "positions");
  }
  // New velocities (N, d) in id order (R1/tau), finite, none crossing the box in one step.
  void set_velocities(const Doubles& v) {
    ParticleState s = state();
    check_rows(v, "velocities", s);
    const std::size_t d = static_cast<std::size_t>(s.dimension);
    std::vector<double>* c[] = {&s.vx, &s.vy, &s.vz};
    const double dt = start_.simulation->dt();
    const double* in = v.data();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto k = static_cast<std::size_t>(s.id[i]);
      for (std::size_t a = 0; a < d; ++a) {
        const double x = in[d * k + a];
        if (!(std::isfinite(x) && std::abs(x) * dt < s.box.length))
          throw InputError(
              fmt::format("velocities: row {} column {} is {}; velocities must be "
                          "finite and |v| dt below the box side L = {} (dt = {})",
                          k, a, x, s.box.length, dt));
        (*c[a])[i] = x;
      }
    }
    restart_from(std::move(s), "velocities");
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
  std::size_t n_particles() const { return state().size(); }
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
  explicit PySimulation(Config c) {
    if (!c.initial.file.empty() && !fs::exists(c.initial.file))
      raise_file_not_found("initial.file: no such file", c.initial.file);
    start_ = start_simulation(std::move(c));
  }
  const ParticleState& state() const { return start_.simulation->state(); }

  void write_due_frames() {
    for (const auto& w : writers_)
      if (w->due(state().step)) w->write(state());
  }

  static void check_rows(const Doubles& a, const char* name, const ParticleState& s) {
    const auto d = static_cast<py::ssize_t>(s.dimension);
    if (a.ndim() != 2 || a.shape(0) != static_cast<py::ssize_t>(s.size()) || a.shape(1) != d)
      throw InputError(fmt::format("{}: expected an array of shape ({}, {}) (N, dimension), got {}",
                                   name, s.size(), d, shape_of(a)));
  }
  static std::string shape_of(const Doubles& a) {
    std::string out = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) out += (i ? ", " : "") + std::to_string(a.shape(i));
    return out + (a.ndim() == 1 ? ",)" : ")");
  }

  // A new engine on `s`, set up as start_simulation sets one up (friction for the state's
  // step, the elastic stage's forces without it); the old one is kept if the state cannot start.
  void restart_from(ParticleState s, const char* what) {
    std::unique_ptr<Engine> engine;
    try {
      engine = make_engine(std::move(s), simulation_setup(start_.config));
      engine->set_dissipation(engine->state().step >= 0);
      if (engine->state().step < 0) engine->recompute_forces();
    } catch (const PhysicsError& e) {
      std::string why = e.what();
      why = why.substr(0, why.find(" Hint:"));
      throw InputError(fmt::format("{}: the new state cannot be stepped: {}", what, why));
    }
    start_.simulation = std::move(engine);
  }

  // [N, d] in id order (the engine may keep particles in another order: spatial sorting); the
  // third array is read in 3D only. Empty image arrays (a state built by hand) read as zeros.
  template <class T>
  py::array_t<T> rows(std::vector<T> ParticleState::*a, std::vector<T> ParticleState::*b,
                      std::vector<T> ParticleState::*c) const {
    const ParticleState& s = state();
    const std::size_t d = static_cast<std::size_t>(s.dimension);
    py::array_t<T> out({static_cast<py::ssize_t>(s.size()), static_cast<py::ssize_t>(d)});
    T* p = out.mutable_data();
    std::fill(p, p + d * s.size(), T{});
    std::vector<T> ParticleState::*cols[] = {a, b, c};
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto k = static_cast<std::size_t>(s.id[i]);
      for (std::size_t j = 0; j < d; ++j)
        if ((s.*cols[j]).size() == s.size()) p[d * k + j] = (s.*cols[j])[i];
    }
    return out;
  }

  StartedSimulation start_;
  std::vector<std::shared_ptr<TrajectoryWriter>> writers_;
};

}  // namespace

void register_simulation(py::module_& m) {
  py::class_<TrajectoryWriter, std::shared_ptr<TrajectoryWriter>>(
      m, "TrajectoryWriter",
      "A trajectory file written by granmd run's own writers while a Simulation steps.\n\n"
      "path: the file (.h5/.h5md: H5MD 1.1, .gsd: GSD in HOOMD's schema, .xyz: extended XYZ;\n"
      "or format=...). every: a frame every that many steps (at multiples of it), or times: a\n"
      "frame at each time (tau; the nearest step), both from t = 0 on (the friction stage).\n"
      "Frames are written as <path>.partial and renamed to path when the simulation (or the\n"
      "writer) is closed. overwrite: replace an existing path (else FileExistsError).")
      .def(py::init<const std::string&, std::int64_t, std::vector<double>, std::string, bool>(),
           py::arg("path"), py::arg("every") = 0, py::arg("times") = std::vector<double>{},
           py::arg("format") = "", py::arg("overwrite") = false)
      .def_property_readonly("path", &TrajectoryWriter::path, "The file written (str).")
      .def_property_readonly("format", &TrajectoryWriter::format, "'h5md', 'gsd' or 'xyz'.")
      .def_property_readonly("frames", &TrajectoryWriter::frames, "Frames written so far (int).")
      .def_property_readonly("is_open", &TrajectoryWriter::is_open,
                             "Whether it is attached and not closed (bool).")
      .def("close", &TrajectoryWriter::close,
           "Publishes the file: <path>.partial renamed to path (after fsync). Idempotent.");

  py::class_<PySimulation>(
      m, "Simulation",
      "The engine, started as `granmd run` starts it (the granmd.Simulation class wraps it).")
      .def(py::init(&PySimulation::from_file), py::arg("config_file"),
           py::arg("overrides") = std::vector<std::string>{},
           "Starts from a TOML file with --set style overrides; FileNotFoundError when the file\n"
           "(or its initial.file) does not exist, ValueError naming a bad key.")
      .def_static("from_toml", &PySimulation::from_toml, py::arg("text"),
                  py::arg("overrides") = std::vector<std::string>{},
                  "Starts from TOML text with --set style overrides.")
      .def("advance", &PySimulation::advance, py::arg("steps"),
           "Advances by steps (int >= 0) velocity-Verlet steps of dt; friction on from step 0;\n"
           "frames written as the writers' triggers fire. Ctrl-C stops it at a whole step\n"
           "(KeyboardInterrupt); OverflowError if step + steps exceeds int64.")
      .def("run_until", &PySimulation::run_until, py::arg("t"),
           "Advances to the step nearest t / dt (t in tau, finite, not before the current time).")
      .def("attach", &PySimulation::attach, py::arg("writer"),
           "Opens a TrajectoryWriter for this simulation; writes the current frame if it is due.")
      .def("close", &PySimulation::close, "Closes (publishes) every attached writer.")
      .def_property_readonly("writers", &PySimulation::writers, "The attached writers (list).")
      .def_property("positions", &PySimulation::positions, &PySimulation::set_positions,
                    "(N, d) float64 positions in [0, L) (R1), id order; a copy. Setting one\n"
                    "(any unwrapped values within 1e6 box lengths) wraps it, keeps the box\n"
                    "lengths as images and rebuilds lists and forces; ValueError on bad input.")
      .def_property("velocities", &PySimulation::velocities, &PySimulation::set_velocities,
                    "(N, d) float64 velocities (R1/tau), id order; a copy. Settable (finite).")
      .def_property_readonly("images", &PySimulation::images,
                             "(N, d) int32 box crossings since the initial state.")
      .def_property_readonly("unwrapped_positions", &PySimulation::unwrapped_positions,
                             "(N, d) positions + images * L (R1): for displacements, the MSD.")
      .def_property_readonly("time", &PySimulation::time,
                             "t = step * dt (tau); < 0 in the elastic stage.")
      .def_property_readonly("step", &PySimulation::step, "Steps since t = 0 (int; < 0 before).")
      .def_property_readonly("box_length", &PySimulation::box_length, "The box side L (R1).")
      .def_property_readonly("dimension", &PySimulation::dimension, "2 (disks) or 3 (spheres).")
      .def_property_readonly("n_particles", &PySimulation::n_particles, "N (int).")
      .def_property_readonly("dt", &PySimulation::dt, "The time step (tau).")
      .def_property_readonly("dissipated_energy", &PySimulation::dissipated_energy,
                             "W: the energy removed by friction since the start, total (eps).")
      .def_property_readonly(
          "config_toml", &PySimulation::config_toml,
          "The resolved configuration as TOML (N and box as the state has them).")
      .def("thermo", &PySimulation::thermo,
           "thermo.csv's columns for the current state as {name: float} (docs/file-formats.md).");
}

}  // namespace granmd::python
