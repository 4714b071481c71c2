#include "granmd/cli/cli.hpp"

#include <unistd.h>
#include <algorithm>
#include <cmath>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "granmd/analysis/run_reduction.hpp"
#include "granmd/config/config.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/core/interrupt.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/directory_lock.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/io/trajectory_export.hpp"
#include "granmd/io/trajectory_formats.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "granmd/run/run_driver.hpp"
#include "granmd/version.hpp"

namespace granmd {
namespace {

std::string joined(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

std::string estimate(double value, double error) {
  if (!std::isfinite(value)) return "n/a";
  if (!std::isfinite(error)) return fmt::format("{:.4g}", value);
  return fmt::format("{:.4g} +- {:.2g}", value, error);
}

void print_reduction(const analysis::RunReduction& r) {
  fmt::print("granmd: {} analysed ({} run{}, {} analysis times) -> {}\n",
             r.runs > 1 ? "ensemble" : "run", r.runs, r.runs > 1 ? "s" : "", r.times.size(),
             r.out_dir.string());
  fmt::print("  tau (Haff)   {}\n",
             r.haff.ok ? estimate(r.haff.fit.tau, r.haff.tau_error) : "n/a: " + r.haff.reason);
  fmt::print("  t0           {}\n", r.crossover.found
                                        ? estimate(r.crossover.crossover.t0, r.crossover.t0_error)
                                        : "n/a: " + r.crossover.reason);
  fmt::print("  theta_psi    {}\n",
             r.theta_psi.ok ? estimate(r.theta_psi.fit.exponent, r.theta_psi.theta_error)
                            : "n/a: " + r.theta_psi.reason);
  fmt::print("  theta_u      {}\n", r.theta_u.ok
                                        ? estimate(r.theta_u.fit.exponent, r.theta_u.theta_error)
                                        : "n/a: " + r.theta_u.reason);
  for (const std::string& note : r.notes) fmt::print("  note: {}\n", note);  // a bare trajectory
  fmt::print("  summary: {}\n", (r.out_dir / "summary.json").string());
}

// This program's own path (for `granmd reproduce`, which runs it), argv[0] if /proc is missing.
std::filesystem::path self_path(const char* argv0) {
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path(argv0) : p;
}

// The folder holding the granmd Python package: GRANMD_PYTHON_DIR; else a package installed next
// to this binary (<prefix>/bin/granmd and <prefix>/lib/pythonX.Y/{dist,site}-packages/granmd,
// cmake/install.cmake); else the source tree this binary was built from.
std::string python_package_root(const std::filesystem::path& self) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("GRANMD_PYTHON_DIR")) return env;
  std::error_code ec;
  const fs::path lib = self.parent_path().parent_path() / "lib";
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(lib, ec)) {
    if (e.path().filename().string().rfind("python3", 0) != 0) continue;
    for (const char* sub : {"dist-packages", "site-packages"})
      if (fs::is_regular_file(e.path() / sub / "granmd" / "__init__.py", ec))
        found.push_back(e.path() / sub);
  }
  std::sort(found.begin(), found.end());
  return found.empty() ? GRANMD_PYTHON_DIR_DEFAULT : found.back().string();
}

// Replaces this process by `python3 -m granmd.<module> args...` with the package's folder first
// on PYTHONPATH. The interpreter is GRANMD_PYTHON if set (a python3 of one's own, with numpy,
// matplotlib and h5py), else the one configured at build time (Debian's /usr/bin/python3).
int run_python(const std::string& module, const std::vector<std::string>& args, const char* argv0) {
  const std::filesystem::path self = self_path(argv0);
  const std::string root = python_package_root(self);
  const char* old_path = std::getenv("PYTHONPATH");
  const std::string path = old_path && *old_path ? root + ":" + old_path : root;
  setenv("PYTHONPATH", path.c_str(), 1);
  const char* python_env = std::getenv("GRANMD_PYTHON");
  const std::string python = python_env && *python_env ? python_env : GRANMD_PYTHON_DEFAULT;
  std::vector<std::string> words = {python, "-m", "granmd." + module};
  if (module == "reproduce") words.insert(words.end(), {"--granmd", self.string()});
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> c_args;
  c_args.reserve(words.size() + 1);
  for (std::string& w : words) c_args.push_back(w.data());
  c_args.push_back(nullptr);
  execvp(python.c_str(), c_args.data());
  throw InputError(
      fmt::format("could not start {} -m granmd.{} (package folder {}): {} (install python3 "
                  "with scripts/install_deps.sh, or set GRANMD_PYTHON to a python3 that has "
                  "numpy, matplotlib and h5py)",
                  python, module, root, std::strerror(errno)));
}

// A directory written by `granmd run` (its reduction belongs to that run).
bool is_run_directory(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::exists(dir / run_layout::kConfig, ec)) return false;
  for (const char* f : run_layout::kRunMarkers)
    if (std::filesystem::exists(dir / f, ec)) return true;
  return false;
}

bool same_directory(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  return std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec) &&
         std::filesystem::equivalent(a, b, ec);
}

// f() with the output directory `out` locked (created if missing) and its stale temporaries
// removed; when f throws (a refusal: the run is still running, a bad key) and `out` did not exist
// before, the directory goes again, so that a refused command leaves nothing behind.
template <class F>
auto removing_new_output_on_failure(const std::filesystem::path& out, F&& f) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool made = !fs::exists(out, ec);
  DirectoryLock lock(out, "granmd analyze: output");
  try {
    for (const char* sub : {"", "curves"}) remove_stale_temporaries(out / sub);
    return f();
  } catch (...) {
    lock = DirectoryLock();
    if (made) remove_if_only_lock(out);
    throw;
  }
}

// `granmd analyze`: one run reduced into itself, one run post hoc (--from-trajectory), or an
// ensemble into --out. The output directory is locked (one writer: a run still running there,
// or a second analyze, is refused instead of mixing files), and a run's own reduction belongs to
// that run: --out may name a run directory only when it is the run being reduced into itself.
analysis::RunReduction analyze(const std::vector<std::string>& runs, const std::string& out,
                               bool from_trajectory, const analysis::ReductionOptions& options) {
  namespace fs = std::filesystem;
  const bool into_itself = runs.size() == 1 && out.empty() && !from_trajectory;
  if (!out.empty() && is_run_directory(out) &&
      !(runs.size() == 1 && !from_trajectory && same_directory(out, runs[0])))
    throw InputError(
        fmt::format("granmd analyze --out {}: that is the directory of another run, "
                    "whose own reduction would be overwritten; choose a new directory",
                    out));
  // A trajectory file (H5MD of any writer, a LAMMPS dump or data file) rather than a run
  // directory: its frames are analysed and reduced into --out (analysis::reduce_bare_trajectory).
  std::error_code ec;
  for (const std::string& r : runs)
    if (fs::is_regular_file(r, ec) && runs.size() > 1)
      throw InputError(
          fmt::format("granmd analyze: {} is a file; an ensemble is made of run "
                      "directories (a trajectory file is analysed alone, with --out)",
                      r));
  if (runs.size() == 1 && fs::is_regular_file(runs[0], ec)) {
    if (out.empty())
      throw InputError(
          fmt::format("granmd analyze {}: a trajectory file is analysed into a "
                      "directory of its own; give --out DIR",
                      runs[0]));
    (void)detect_trajectory_format(runs[0]);  // unreadable input is refused before --out is made
    return removing_new_output_on_failure(
        out, [&] { return analysis::reduce_bare_trajectory(runs[0], out, options); });
  }
  fs::path out_dir;
  if (from_trajectory) {
    if (runs.size() != 1)
      throw InputError("granmd analyze --from-trajectory: give one run directory");
    out_dir = out.empty() ? fs::path(runs[0]) / run_layout::kPosthoc : fs::path(out);
  } else if (into_itself) {
    out_dir = runs[0];
  } else {
    if (out.empty())
      throw InputError("granmd analyze: several runs form an ensemble; give --out DIR");
    out_dir = out;
  }
  // Without every run directory, no lock: the reduction names the missing run.
  if (!std::all_of(runs.begin(), runs.end(),
                   [](const std::string& d) { return fs::is_directory(d); }))
    return analysis::reduce_ensemble(std::vector<fs::path>(runs.begin(), runs.end()), out_dir,
                                     options);
  return removing_new_output_on_failure(out_dir, [&] {
    if (from_trajectory) return analysis::reduce_run_from_trajectory(runs[0], out_dir, options);
    if (into_itself) return analysis::reduce_run_directory(runs[0], options);
    return analysis::reduce_ensemble(std::vector<fs::path>(runs.begin(), runs.end()), out_dir,
                                     options);
  });
}

// `granmd keys`: the key table (config_keys.hpp) for people and for scripts.
void print_keys(bool json) {
  const std::vector<KeyInfo> keys = configuration_keys();
  if (json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const KeyInfo& k : keys)
      out.push_back(
          {{"key", k.name}, {"default", k.default_value}, {"facts", fact_names(k.facts)}});
    fmt::print("{}\n", out.dump(1, ' ', false, nlohmann::json::error_handler_t::replace));
    return;
  }
  std::size_t width = 0;
  for (const KeyInfo& k : keys) width = std::max(width, k.name.size());
  for (const KeyInfo& k : keys) {
    std::string facts;
    for (const std::string& f : fact_names(k.facts)) facts += (facts.empty() ? "  [" : ", ") + f;
    fmt::print("{:<{}}  = {}{}\n", k.name, width, k.default_value,
               facts.empty() ? "" : facts + "]");
  }
}

// Exit codes (README.md, "Exit codes"): one table, used by every subcommand.
constexpr int kExitIoFailure = 1;  // a file could not be written or read by the system
constexpr int kExitBadInput = 2;   // the command line, a config key, an input file
constexpr int kExitBreakdown = 3;  // a physically broken state during the run

}  // namespace

int cli_main(int argc, char** argv) {
  CLI::App app{
      "granmd: molecular dynamics and analysis of granular gases cooling by solid friction"};
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("granmd {} ({})", kVersion, kGitRevision));

  RunRequest run;
  std::string restart_dir;
  std::string config_file;
  int threads = 0;
  CLI::App* run_cmd =
      app.add_subcommand("run", "run a simulation (or continue one with --restart)");
  run_cmd->add_option("config", config_file, "TOML configuration file (docs/config.md)");
  run_cmd->add_option("--set", run.overrides, "override a key: section.key=value (repeatable)");
  run_cmd->add_option("--out", run.out_dir, "run directory to create")->default_val("runs/run");
  run_cmd->add_option("--restart", restart_dir,
                      "continue the run in this directory from its checkpoint");
  CLI::Option* threads_option =
      run_cmd->add_option("--threads", threads, "OpenMP threads (same as --set run.threads=N)");
  run_cmd->add_flag("--force", run.force, "replace an existing run directory");

  std::vector<std::string> analyze_dirs;
  std::string analyze_out;
  bool from_trajectory = false;
  analysis::ReductionOptions reduction;
  CLI::App* analyze_cmd =
      app.add_subcommand("analyze",
                         "analyse run directories: one run, or several as an ensemble "
                         "(docs/analysis.md, \"Run and ensemble reduction\")");
  analyze_cmd
      ->add_option("runs", analyze_dirs,
                   fmt::format("run directories, or one trajectory file ({}; with --out)",
                               format_titles(granmd_reads, " or ")))
      ->required();
  analyze_cmd->add_option(
      "--out", analyze_out,
      "output directory: required for an ensemble; with --from-trajectory "
      "default RUN/analysis_posthoc; one run without it is reduced into itself");
  analyze_cmd->add_flag("--from-trajectory", from_trajectory,
                        "analyse the frames of RUN/trajectory.h5 post hoc (ignoring in-situ frame "
                        "files) into RUN/analysis_posthoc (or --out)");
  analyze_cmd->add_option(
      "--set", reduction.overrides,
      "change a fit window, e.g. analysis.growth_start=100 (only analysis.haff_*, "
      "analysis.growth_*, analysis.porod_*; with --from-trajectory or a "
      "trajectory file also analysis.cell_side, analysis.lattice, "
      "analysis.cluster_cut; with a file potential.r1, its length of R1, and integrator.dt, the "
      "time of a step when the file records only steps)");

  bool keys_json = false;
  CLI::App* keys_cmd = app.add_subcommand(
      "keys",
      "list every configuration key with its default and what else may be done with it "
      "(change on --restart, differ within an ensemble, change in analyze; docs/config.md)");
  keys_cmd->add_flag("--json", keys_json, "as JSON: [{key, default, facts}]");

  ExportRequest export_request;
  CLI::App* export_cmd = app.add_subcommand(
      "export",
      fmt::format("convert a run's trajectory.h5 (or an H5MD file) to {} (H5MD with a 3D box "
                  "for MDAnalysis: --h5md-box 3d; docs/file-formats.md)",
                  format_titles(export_writes, " or ")));
  export_cmd->add_option("input", export_request.input, "run directory or H5MD file")->required();
  export_cmd->add_option("--format", export_request.format, format_names(export_writes))
      ->required();
  export_cmd->add_option("--out", export_request.out,
                         "output file (default: RUN/trajectory.gsd or .xyz, RUN/trajectory_3d.h5, "
                         "RUN/state_<step>.data; FILE with the format's extension)");
  export_cmd->add_option(
      "--frames,--frame", export_request.frames,
      "all (default), or indices like 0,5,-1 (lammps-data: one frame, default -1)");
  export_cmd->add_option(
      "--h5md-box", export_request.h5md_box,
      "h5md: 2d (granmd's layout, default) or 3d (box [L, L, 1], z = 0: MDAnalysis)");

  // plot and reproduce are Python (matplotlib) programs in python/: forwarded with their arguments.
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "figures and report of a run or ensemble directory (python3 -m granmd.plot; --help there)");
  CLI::App* reproduce_cmd = app.add_subcommand(
      "reproduce", "run, analyse and plot a preset: paper, paper-small, demo (docs/reproduce.md)");
  for (CLI::App* cmd : {plot_cmd, reproduce_cmd}) {
    cmd->allow_extras();
    cmd->set_help_flag();  // --help goes to the script
    cmd->prefix_command();
  }

  try {
    // A first word that is not a command: say so and list them (CLI11 would say only that a
    // subcommand is required).
    if (argc > 1 && argv[1][0] != '-') {
      bool known = false;
      std::string names;
      for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
        known = known || sub->get_name() == argv[1];
        names += (names.empty() ? "" : ", ") + sub->get_name();
      }
      if (!known) {
        std::fprintf(stderr,
                     "granmd: error: unknown command '%s'; the commands are %s (granmd --help)\n",
                     argv[1], names.c_str());
        return kExitBadInput;
      }
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 prints the message (or the help); its own codes (104-109) are replaced by ours.
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }

  try {
    if (*run_cmd) {
      run.command_line = joined(argc, argv);
      // every given value goes through run.threads' validation (--threads -1 ran on all cores
      // while --set run.threads=-1 was refused); 0 is "all cores" for both
      if (threads_option->count() > 0)
        run.overrides.push_back(fmt::format("run.threads={}", threads));
      if (!restart_dir.empty()) {
        // A restart continues the run in its directory from its own config.toml; a CONFIG or an
        // --out would be silently ignored, so they are refused.
        if (!config_file.empty())
          throw InputError(fmt::format(
              "granmd run --restart {}: CONFIG ({}) is not used by a restart (the run's own "
              "config.toml is); drop it, and change keys that may change with --set",
              restart_dir, config_file));
        if (run_cmd->count("--out") > 0)
          throw InputError(fmt::format(
              "granmd run --restart {}: --out is not used by a restart (the run continues in its "
              "own directory); drop --out, or copy the run directory first",
              restart_dir));
        run.restart = true;
        run.out_dir = restart_dir;
      } else if (config_file.empty()) {
        throw InputError(
            "granmd run: give a configuration file (e.g. configs/demo.toml) or "
            "--restart RUN_DIR");
      }
      run.config_file = config_file;
      const RunSummary s = run_simulation(run);
      fmt::print("granmd: run finished: {}\n", s.out_dir.string());
    } else if (*plot_cmd || *reproduce_cmd) {
      return run_python(*plot_cmd ? "plot" : "reproduce",
                        (*plot_cmd ? plot_cmd : reproduce_cmd)->remaining(), argv[0]);
    } else if (*keys_cmd) {
      print_keys(keys_json);
    } else if (*export_cmd) {
      export_trajectory(export_request);
    } else if (*analyze_cmd) {
      const InterruptGuard
          polite_stop;  // SIGTERM/SIGINT/SIGHUP: stop between frames or before the commit
      print_reduction(analyze(analyze_dirs, analyze_out, from_trajectory, reduction));
    }
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "granmd: %s\n", e.what());
    return 128 + e.signal;
  } catch (const InputError& e) {
    std::fprintf(stderr, "granmd: error: %s\n", e.what());
    return kExitBadInput;
  } catch (const PhysicsError& e) {
    std::fprintf(stderr, "\ngranmd: the run stopped: %s\n", e.what());
    return kExitBreakdown;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "granmd: error: out of memory (a larger system than this machine's "
                 "memory holds?)\n");
    return kExitIoFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granmd: error: %s\n", e.what());
    return kExitIoFailure;
  }
  return 0;
}

}  // namespace granmd
