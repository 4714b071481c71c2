#include "granmd/cli/cli.hpp"

#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "granmd/analysis/run_reduction.hpp"
#include "granmd/core/error.hpp"
#include "granmd/run/run_driver.hpp"
#include "granmd/version.hpp"

namespace granmd {
namespace {

std::string joined(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

}  // namespace

int cli_main(int argc, char** argv) {
  CLI::App app{"granmd: molecular dynamics and analysis of granular gases cooling by solid friction"};
  app.require_subcommand(1);
  app.set_version_flag("--version", fmt::format("granmd {} ({})", kVersion, kGitRevision));

  RunRequest run;
  std::string restart_dir;
  std::string config_file;
  int threads = 0;
  CLI::App* run_cmd = app.add_subcommand("run", "run a simulation (or continue one with --restart)");
  run_cmd->add_option("config", config_file, "TOML configuration file (docs/config.md)");
  run_cmd->add_option("--set", run.overrides, "override a key: section.key=value (repeatable)");
  run_cmd->add_option("--out", run.out_dir, "run directory to create")->default_val("runs/run");
  run_cmd->add_option("--restart", restart_dir, "continue the run in this directory from its checkpoint");
  run_cmd->add_option("--threads", threads, "OpenMP threads (same as --set run.threads=N)");
  run_cmd->add_flag("--force", run.force, "replace an existing run directory");

  std::vector<std::string> analyze_dirs;
  std::string analyze_out;
  CLI::App* analyze_cmd =
      app.add_subcommand("analyze", "analyse run directories: one run, or several as an ensemble");
  analyze_cmd->add_option("runs", analyze_dirs, "run directories")->required();
  analyze_cmd->add_option("--out", analyze_out, "output directory for an ensemble (default: the run itself)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    if (*run_cmd) {
      run.command_line = joined(argc, argv);
      if (threads > 0) run.overrides.push_back(fmt::format("run.threads={}", threads));
      if (!restart_dir.empty()) {
        run.restart = true;
        run.out_dir = restart_dir;
      } else if (config_file.empty()) {
        throw InputError("granmd run: give a configuration file (e.g. configs/demo.toml) or "
                         "--restart RUN_DIR");
      }
      run.config_file = config_file;
      const RunSummary s = run_simulation(run);
      fmt::print("granmd: run finished: {}\n", s.out_dir.string());
    } else if (*analyze_cmd) {
      if (analyze_dirs.size() == 1 && analyze_out.empty()) {
        analysis::reduce_run_directory(analyze_dirs[0]);
        fmt::print("granmd: analysis written to {}\n", analyze_dirs[0]);
      } else {
        if (analyze_out.empty()) {
          throw InputError("granmd analyze: several runs form an ensemble; give --out DIR");
        }
        std::vector<std::filesystem::path> dirs(analyze_dirs.begin(), analyze_dirs.end());
        analysis::reduce_ensemble(dirs, analyze_out);
        fmt::print("granmd: ensemble analysis written to {}\n", analyze_out);
      }
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "granmd: error: %s\n", e.what());
    return 2;
  } catch (const PhysicsError& e) {
    std::fprintf(stderr, "\ngranmd: the run stopped: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granmd: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace granmd
