#include "granmd/run/run_driver.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "granmd/analysis/analysis_file.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/core/interrupt.hpp"
#include "granmd/core/reduce.hpp"
#include "granmd/core/units.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/checkpoint.hpp"
#include "granmd/io/csv_writer.hpp"
#include "granmd/io/directory_lock.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/io/trajectory_formats.hpp"
#include "granmd/observe/in_situ_analysis.hpp"
#include "granmd/observe/progress.hpp"
#include "granmd/observe/progress_file.hpp"
#include "granmd/observe/trigger.hpp"
#include "granmd/run/memory_estimate.hpp"
#include "granmd/run/run_driver_timing.hpp"
#include "granmd/run/run_driver_trajectories.hpp"
#include "granmd/run/simulation.hpp"
#include "granmd/run/simulation_start.hpp"
#include "granmd/run/thread_governor.hpp"
#include "granmd/version.hpp"

namespace granmd {
namespace fs = std::filesystem;
namespace {

std::int64_t steps_of(double time, double dt) { return std::llround(time / dt); }

// The pair totals a checkpoint carries for a bit-for-bit continuation (scalars/<key>).
const std::vector<std::string> kPairTotalKeys = {"pair_potential_energy", "pair_dissipated_power",
                                                 "pair_opening_work", "pair_virial",
                                                 "pair_contacts"};

std::string now_iso8601() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

class RunDriver {
 public:
  explicit RunDriver(const RunRequest& request) : request_(request), dir_(request.out_dir) {}

  RunSummary execute() {
    const InterruptGuard polite_stop;  // SIGINT/SIGTERM/SIGHUP -> checkpoint, then Interrupted
    if (request_.restart) {
      prepare_restart();
    } else {
      prepare_fresh();
    }
    return loop();
  }

 private:
  // ---- setting up -------------------------------------------------------------------------
  // Everything that bad input can make fail (the config, the initial file, the state's own
  // consistency) is done before the directory is touched: --force never removes a run for a new
  // one that cannot start.
  void prepare_fresh() {
    config_ = load_config(request_.config_file, request_.overrides);
    apply_threads();
    // the initial state (a start file is checked once its N is known) and the simulation:
    // run/simulation_start.hpp, the same start as the Python Simulation's
    StartedSimulation started = start_simulation(std::move(config_));
    config_ = std::move(started.config);
    sim_ = std::move(started.simulation);
    const std::int64_t first_step = sim_->state().step;
    lock_ = DirectoryLock(dir_, "--out");
    prepare_directory();
    write_text_atomically(dir_ / run_layout::kConfig, to_toml(config_));
    write_run_json();
    make_observers(/*restarting=*/false, first_step);
    observe();  // the initial state
  }

  void prepare_restart() {
    const fs::path ckpt_path = dir_ / run_layout::kCheckpoint;
    if (!fs::is_directory(dir_)) {
      throw InputError(fmt::format("--restart {}: no such directory", dir_.string()));
    }
    lock_ = DirectoryLock(dir_, "--restart");
    for (const char* sub : {"", run_layout::kFrames, run_layout::kCurves})
      remove_stale_temporaries(dir_ / sub);
    if (!fs::exists(dir_ / run_layout::kConfig)) {
      throw InputError(
          fmt::format("--restart {}: no config.toml in this directory (not a granmd "
                      "run directory?)",
                      dir_.string()));
    }
    if (!fs::exists(ckpt_path)) {
      throw InputError(
          fmt::format("--restart {}: no checkpoint.h5 to continue from", dir_.string()));
    }
    config_ = load_config(dir_ / run_layout::kConfig, request_.overrides);
    check_memory(config_, config_.system.n_particles);
    Checkpoint ckpt = read_checkpoint(ckpt_path);
    upgrade_thermo_arrays(ckpt.extra.arrays, "thermo_");  // a checkpoint of granmd <= 0.1
    check_checkpoint_for_run(ckpt, config_, thermo_columns(), kPairTotalKeys, ckpt_path);
    const Config saved = parse_config(ckpt.extra.config_toml, ckpt_path.string());
    // Keys a restart may change (key table: how long, how many threads, how chatty); any other
    // would make the continuation a different run.
    const auto changed = differing_keys(saved, config_, kMayChangeOnRestart);
    if (!changed.empty()) {
      throw InputError(fmt::format(
          "--restart {}: the configuration differs from the checkpoint's in {} ({} there, {} now), "
          "a key other than {}; start a new run instead",
          dir_.string(), changed.front().key, changed.front().value_a, changed.front().value_b,
          listed_keys(kMayChangeOnRestart)));
    }
    if (steps_of(config_.run.duration, config_.integrator.dt) < ckpt.state.step) {
      throw InputError(fmt::format("run.duration = {} is before the checkpoint's time {}",
                                   config_.run.duration, ckpt.state.time));
    }
    apply_threads();
    restore_thermo(ckpt.extra);
    write_text_atomically(dir_ / run_layout::kConfig, to_toml(config_));
    make_observers(/*restarting=*/true, ckpt.state.step);
    // check_checkpoint_for_run has made sure these are present and finite.
    const auto scalar = [&](const char* key) { return ckpt.extra.scalars.at(key); };
    PairTotals totals;
    totals.potential_energy = scalar("pair_potential_energy");
    totals.dissipated_power = scalar("pair_dissipated_power");
    totals.opening_work = scalar("pair_opening_work");
    totals.virial = scalar("pair_virial");
    totals.contacts = static_cast<std::int64_t>(scalar("pair_contacts"));
    sim_ = make_engine(std::move(ckpt.state), simulation_setup(config_), /*forces_valid=*/true,
                       totals);
    sim_->set_dissipation(sim_->state().step >= 0);
  }

  // Called with the directory locked (the lock file is the one entry that may be there).
  void prepare_directory() {
    if (!empty_but_lock(dir_)) {
      if (!request_.force) {
        throw InputError(fmt::format(
            "--out {}: the directory exists and is not empty; use --restart {} to continue that "
            "run, or --force to replace it",
            dir_.string(), dir_.string()));
      }
      for (const char* name : run_layout::kRunFiles) fs::remove_all(dir_ / name);
      for (const TrajectoryFormatFacts& f : kTrajectoryFormatFacts)
        if (run_writes(f))
          for (const fs::path& p : {dir_ / f.run_file, partial_path(dir_ / f.run_file)})
            fs::remove_all(p);
      for (const char* name : run_layout::kReductionOutputs) fs::remove_all(dir_ / name);
    }
    for (const char* sub : {"", run_layout::kFrames, run_layout::kCurves})
      remove_stale_temporaries(dir_ / sub);
  }

  static bool empty_but_lock(const fs::path& dir) {
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().filename() != DirectoryLock::kFileName) return false;
    return true;
  }

  void apply_threads() {
    if (config_.run.threads > 0) omp_set_num_threads(config_.run.threads);
  }

  void write_run_json() const {
    analysis::Json j = analysis::Json::object();
    j["program"] = "granmd";
    j["version"] = kVersion;
    j["git_revision"] = kGitRevision;
    j["seed"] = static_cast<unsigned long long>(config_.initial.seed);
    j["threads"] = omp_get_max_threads();
    j["command_line"] = request_.command_line;
    j["started"] = now_iso8601();
    analysis::write_json(dir_ / run_layout::kRunInfo, j);
  }

  void make_observers(bool restarting, std::int64_t current_step) {
    const double dt = config_.integrator.dt;
    last_step_ = steps_of(config_.run.duration, dt);
    thermo_every_ =
        Trigger::every(std::max<std::int64_t>(1, steps_of(config_.output.thermo_every, dt)));
    frames_at_ = Trigger::at_times(config_.output.trajectory_times, dt);
    checkpoint_every_ = Trigger::every(
        config_.output.checkpoint_every > 0
            ? std::max<std::int64_t>(1, steps_of(config_.output.checkpoint_every, dt))
            : last_step_ + 1);
    std::vector<ParticleState> kept_frames;
    if (restarting) kept_frames = frames_of_earlier_legs(dir_, current_step, frames_at_.steps());
    thermo_csv_.open(dir_ / run_layout::kThermo, thermo_columns());
    for (const auto& row : thermo_rows_) write_thermo_row(row);
    if (!frames_at_.steps().empty()) trajectories_.open(dir_, config_, kept_frames);
    if (config_.analysis.enabled) {
      analysis_ = std::make_unique<InSituAnalysis>(config_, dir_ / run_layout::kFrames);
      if (restarting) analysis_->forget_after(current_step);
    }
  }

  // ---- the loop ---------------------------------------------------------------------------
  RunSummary loop() {
    const auto start = std::chrono::steady_clock::now();
    const std::int64_t first = sim_->state().step;
    ProgressLine progress(config_.output.progress, first, last_step_, sim_->state().size(),
                          config_.integrator.dt);
    progress_file_.emplace(dir_ / run_layout::kProgress, last_step_, sim_->state().size(),
                           config_.integrator.dt);
    progress_file_->update(first);
    threads_.max_threads = omp_get_max_threads();
    // Below kParallelMin particles the engine runs on one thread whatever the setting: nothing
    // to govern.
    const bool govern = config_.run.adapt_threads && threads_.max_threads > 1 &&
                        sim_->state().size() > kParallelMin;
    ThreadGovernor governor(govern ? threads_.max_threads : 1);
    const double particles = static_cast<double>(sim_->state().size());
    while (sim_->state().step < last_step_) {
      const std::int64_t step = sim_->state().step;
      sim_->set_dissipation(step >= 0);  // dissipation acts from t > 0 on
      std::int64_t until = next_event(step);
      if (governor.short_chunk()) until = std::min(until, step + ThreadGovernor::kProbeSteps);
      if (govern) omp_set_num_threads(governor.threads());  // any count gives the same bits
      const auto chunk_start = std::chrono::steady_clock::now();
      sim_->advance(until - step);
      governor.record(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - chunk_start).count(),
          static_cast<double>(until - step) * particles);
      report_thread_switch(governor);
      observe();
      progress.update(sim_->state().step);
      progress_file_->update(sim_->state().step);
      fault_.maybe_raise(sim_->state().step);
      if (const int sig = interrupt_signal()) stop_on_request(sig);
    }
    progress.finish();
    omp_set_num_threads(threads_.max_threads);
    // What really ran: the governor's record when it governed; otherwise every step ran on
    // max_threads threads, or on one below kParallelMin particles (the engine's own rule).
    threads_.governed = govern;
    threads_.switches = governor.switches();
    threads_.threads_used = sim_->state().size() > kParallelMin ? threads_.max_threads : 1;
    threads_.steps_on_one_fraction =
        govern ? governor.steps_on_one_fraction() : (threads_.threads_used == 1 ? 1.0 : 0.0);
    threads_.note = governor.switches() > 0
                        ? fmt::format(" ({:.0f} % of the steps on 1 thread: the cores were shared)",
                                      100.0 * governor.steps_on_one_fraction())
                        : std::string();
    {
      ScopedTimer timer(sim_->timers(), Activity::output);
      if (!checkpoint_every_(sim_->state().step)) write_checkpoint_now();
      thermo_csv_.close();
      trajectories_.close();
    }
    if (analysis_) {
      ScopedTimer timer(sim_->timers(), Activity::analysis);
      analysis_->finish();
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    RunSummary summary;
    summary.out_dir = dir_;
    summary.steps = sim_->state().step - first;
    summary.wall_seconds = wall;
    summary.particle_steps_per_second =
        wall > 0
            ? static_cast<double>(summary.steps) * static_cast<double>(sim_->state().size()) / wall
            : 0.0;
    report_timing(summary, sim_->timers(), sim_->state().size(), threads_, dir_);
    progress_file_->finish(sim_->state().step, "finished");
    return summary;
  }

  // Said once, when the first switch happens: the user sees why the run went on fewer threads.
  void report_thread_switch(const ThreadGovernor& governor) {
    if (governor.switches() == 0 || thread_switch_reported_) return;
    thread_switch_reported_ = true;
    std::fprintf(stderr,
                 "\ngranmd: %d threads ran slower than 1 (other processes share the "
                 "cores): continuing on %d, trying %d again from time to time (same results "
                 "either way)\n",
                 threads_.max_threads, governor.threads(),
                 governor.threads() == 1 ? threads_.max_threads : 1);
  }

  // A requested stop: the steps of this chunk are done and observed; write a checkpoint here
  // (unless observe() just did) and leave the growing files as .partial, as a kill would, but
  // with everything flushed. --restart continues bit for bit from this step.
  [[noreturn]] void stop_on_request(int sig) {
    const ParticleState& s = sim_->state();
    {
      ScopedTimer timer(sim_->timers(), Activity::output);
      if (!checkpoint_every_(s.step)) write_checkpoint_now();
    }
    if (progress_file_) progress_file_->finish(s.step, "stopped");
    throw Interrupted(
        fmt::format("{} received: stopped at step {} (t = {:.6g}) with a checkpoint in "
                    "{}; continue with: granmd run --restart {}",
                    signal_name(sig), s.step, s.time, (dir_ / run_layout::kCheckpoint).string(),
                    dir_.string()),
        sig);
  }

  // Steps run in one advance() until an observer, the end, t = 0 or a progress update is due.
  std::int64_t next_event(std::int64_t step) const {
    constexpr std::int64_t kChunk = 250;  // keeps the progress line and ETA fresh
    std::int64_t next = std::min(last_step_, step + kChunk);
    if (step < 0) next = std::min<std::int64_t>(next, 0);
    next = std::min(next, thermo_every_.next_after(step));
    next = std::min(next, frames_at_.next_after(step));
    next = std::min(next, checkpoint_every_.next_after(step));
    if (analysis_) next = std::min(next, analysis_->next_after(step));
    return next;
  }

  void observe() {
    const ParticleState& s = sim_->state();
    const std::int64_t step = s.step;
    ScopedTimer timer(sim_->timers(), Activity::output);
    if (thermo_every_(step) || step == last_step_) {
      const Thermo t = sim_->thermo();
      if (!std::isfinite(t.total_energy)) {
        throw PhysicsError(
            fmt::format("the energy is not finite at step {} (t = {}). Hint: "
                        "reduce integrator.dt (now {})",
                        step, s.time, config_.integrator.dt));
      }
      thermo_rows_.push_back(thermo_row(t));
      write_thermo_row(thermo_rows_.back());
    }
    if (trajectories_.is_open() && frames_at_(step)) trajectories_.append(s);
    if (analysis_ && analysis_->due(step)) {
      ScopedTimer analysis_timer(sim_->timers(), Activity::analysis);
      analysis_->analyze(s);
    }
    if (checkpoint_every_(step)) write_checkpoint_now();
  }

  void write_thermo_row(const std::vector<double>& row) {
    thermo_csv_.row(std::span<const double>(row));  // integral values print as integers
  }

  void write_checkpoint_now() {
    CheckpointExtra extra;
    extra.config_toml = to_toml(config_);
    // No neighbour lists: a restart rebuilds them, and forces do not depend on when they were
    // built (neighbor_list.hpp), so the continuation is still bit for bit.
    const PairTotals& p = sim_->pair_totals();
    extra.scalars["pair_potential_energy"] = p.potential_energy;
    extra.scalars["pair_dissipated_power"] = p.dissipated_power;
    extra.scalars["pair_opening_work"] = p.opening_work;
    extra.scalars["pair_virial"] = p.virial;
    extra.scalars["pair_contacts"] = static_cast<double>(p.contacts);
    const auto& names = thermo_columns();
    for (std::size_t k = 0; k < names.size(); ++k) {
      std::vector<double> column;
      column.reserve(thermo_rows_.size());
      for (const auto& row : thermo_rows_) column.push_back(row[k]);
      extra.arrays["thermo_" + names[k]] = std::move(column);
    }
    write_checkpoint(dir_ / run_layout::kCheckpoint, sim_->state(), extra);
  }

  // The thermo rows so far (check_checkpoint_for_run has checked the columns: present, one length).
  void restore_thermo(const CheckpointExtra& extra) {
    const auto& names = thermo_columns();
    const std::size_t rows = extra.arrays.at("thermo_" + names[0]).size();
    thermo_rows_.assign(rows, std::vector<double>(names.size()));
    for (std::size_t k = 0; k < names.size(); ++k) {
      const auto& column = extra.arrays.at("thermo_" + names[k]);
      for (std::size_t r = 0; r < rows; ++r) thermo_rows_[r][k] = column[r];
    }
  }

  RunRequest request_;
  fs::path dir_;
  DirectoryLock lock_;  // held from before the first write until the last one
  FaultInjection fault_;
  ThreadUse threads_;
  bool thread_switch_reported_ = false;
  Config config_;
  std::unique_ptr<Engine> sim_;
  std::int64_t last_step_ = 0;
  Trigger thermo_every_, frames_at_, checkpoint_every_;
  std::vector<std::vector<double>> thermo_rows_;
  CsvWriter thermo_csv_;
  RunTrajectories trajectories_;  // trajectory.h5 and the other output.formats
  std::unique_ptr<InSituAnalysis> analysis_;
  std::optional<ProgressFile> progress_file_;  // progress.json, from the first step on
};

}  // namespace

RunSummary run_simulation(const RunRequest& request) { return RunDriver(request).execute(); }

}  // namespace granmd
