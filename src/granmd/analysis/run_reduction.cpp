// The run and ensemble reduction (run_reduction.hpp, docs/analysis.md "Run and ensemble
// reduction"): the inputs read and checked (reduction_inputs.cpp), the stages run in order on
// one Reduction (reduction_state.hpp), and the outputs replaced together. One code path: a
// single run is an ensemble of K = 1.
#include "granmd/analysis/run_reduction.hpp"

#include <algorithm>
#include <chrono>
#include <type_traits>

#include <fmt/format.h>

#include "granmd/analysis/reduction_state.hpp"
#include "granmd/config/config_io.hpp"
#include "granmd/core/error.hpp"
#include "granmd/core/interrupt.hpp"
#include "granmd/core/units.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/version.hpp"

namespace granmd::analysis {

namespace fs = std::filesystem;

namespace reduction {

template <int D>
Reduction<D>::Reduction(const std::vector<Run>& inputs, fs::path out_dir, std::string kind_name)
    : runs(inputs), out(std::move(out_dir)), kind(std::move(kind_name)), K(inputs.size()) {
  const AnalysisConfig& a = inputs[0].config.analysis;
  settings = {a.haff_start, a.haff_end,     a.growth_start,
              a.growth_end, a.porod_kl_min, a.porod_kmax_fraction};
}

template <int D>
std::string Reduction<D>::stderr_method() const {
  return K > 1 ? fmt::format("jackknife over the {} runs", K) : "least-squares fit (one run)";
}
template <int D>
std::string Reduction<D>::run_to_run() const {
  return K > 1 ? fmt::format("run-to-run standard error over K = {} runs", K)
               : "run-to-run standard error (NaN: one run)";
}
template <int D>
std::string Reduction<D>::jackknifed() const {
  return K > 1 ? fmt::format("jackknife standard error over K = {} runs", K)
               : "jackknife standard error (NaN: one run)";
}
template <int D>
std::string Reduction<D>::fit_or_jackknife() const {
  return K > 1 ? jackknifed() : "fit standard error";
}

template struct Reduction<2>;
template struct Reduction<3>;

}  // namespace reduction

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// curves/ files of an earlier reduction that this one did not write (other analysis times) go in
// the same switch as the new files (a kill between the two would leave old curves beside the new
// summary).
void remove_stale_curves(CommitGroup& group, const fs::path& curves,
                         const std::vector<fs::path>& written) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(curves, ec))
    if (std::find(written.begin(), written.end(), entry.path()) == written.end())
      group.remove_on_commit(entry.path());
}

// A post-hoc analysis writes its frames into this directory beside frames/ (same file system),
// and they replace frames/'s files in the reduction's own commit (CommitGroup, commit journal):
// a kill at any moment leaves the old frames with the old reduction, or the new with the new.
// A staging directory left by a kill is emptied by the next post-hoc analysis.
constexpr const char* kFramesStaging = ".frames.staging";

// The staged frames renamed into frames_dir, and frames_dir's frames of other steps removed, when
// `group` commits.
void stage_frames(CommitGroup& group, const std::vector<fs::path>& staged,
                  const fs::path& frames_dir) {
  fs::create_directories(frames_dir);
  std::vector<fs::path> finals;
  for (const fs::path& p : staged) {
    finals.push_back(frames_dir / p.filename());
    group.rename_on_commit(p, finals.back());
  }
  for (const fs::path& old : list_frame_files(frames_dir))
    if (std::find(finals.begin(), finals.end(), old) == finals.end()) group.remove_on_commit(old);
}

// After the switch the staging directory goes with whatever is still in it: its frames were
// renamed out by the commit, so what is left is a killed earlier attempt's (a temporary, a frame
// of another step). A failure to remove it loses nothing.
void remove_staging(const fs::path& staging) {
  std::error_code ignored;
  fs::remove_all(staging, ignored);
}

// Every output is written before any is replaced (CommitGroup): a failure (a full disk) leaves
// the previous reduction whole.
template <int D>
void write_outputs(const reduction::Reduction<D>& r, const reduction::Outputs& outputs) {
  fs::create_directories(r.out / run_layout::kCurves);
  CommitGroup group;
  for (const auto& [table, name] : outputs.csv_files) write_csv(r.out / name, table);
  Attributes attrs = {{"granmd_version", kVersion},
                      {"git_revision", kGitRevision},
                      {"kind", r.kind},
                      {"runs", std::to_string(r.K)},
                      {"config_toml", to_toml(r.runs[0].config)},
                      {"units", units::kStatement},
                      {"definition",
                       "granmd run/ensemble reduction (docs/analysis.md): curves averaged over "
                       "the runs, fitted numbers in fits/, per-time curves in frames/<step>/; "
                       "summary.json holds the fitted numbers"}};
  std::vector<std::string> dirs, seeds;
  for (const auto& run : r.runs) {
    dirs.push_back(run.dir.string());
    seeds.push_back(std::to_string(run.config.initial.seed));
  }
  attrs.emplace_back("run_dirs", joined(dirs, "\n"));
  if (r.runs[0].bare)
    attrs.emplace_back("source",
                       r.runs[0].source.dump(-1, ' ', false, Json::error_handler_t::replace));
  attrs.emplace_back("seeds", joined(seeds, ","));
  write_hdf5(r.out / run_layout::kAnalysisFile, outputs.tables, attrs);
  write_json(r.out / run_layout::kSummary, r.result.summary);
  remove_stale_curves(group, r.out / run_layout::kCurves, group.targets());
  // A polite stop (SIGTERM, Ctrl-C) up to here drops the new files: the old reduction stays.
  if (const int sig = interrupt_signal())
    throw Interrupted(fmt::format("{} received: the reduction into {} stopped before it replaced "
                                  "anything; the previous reduction there is unchanged",
                                  signal_name(sig), r.out.string()),
                      sig);
  group.commit();
}

template <int D>
RunReduction reduce_runs(const std::vector<reduction::RunInput<D>>& runs, const fs::path& out_dir,
                         const std::string& kind, Clock::time_point started) {
  const double read_seconds = since(started);
  const auto start = Clock::now();
  reduction::Reduction<D> r(runs, out_dir, kind);
  reduction::reduce_temperature(r);
  reduction::reduce_frames(r);
  reduction::fit_growth(r);
  reduction::summarise_porod(r);
  r.result.summary = reduction::reduction_summary(r);
  const reduction::Outputs outputs = reduction::reduction_tables(r);
  const double reduce_seconds = since(start);
  const auto mid = Clock::now();
  write_outputs(r, outputs);
  r.result.runs = r.K;
  r.result.out_dir = r.out;
  r.result.read_seconds = read_seconds;
  r.result.reduce_seconds = reduce_seconds;
  r.result.write_seconds = since(mid);
  return std::move(r.result);
}

}  // namespace

std::vector<std::string> reduction_outputs() {
  return {run_layout::kReductionOutputs.begin(), run_layout::kReductionOutputs.end()};
}

namespace {

// f(std::integral_constant<int, D>{}) for D = `dimension`: the instantiation of the reduction
// whose frame type the runs have (2 or 3; validation admits no other).
template <class F>
RunReduction with_dimension(int dimension, F&& f) {
  if (dimension == 3) return f(std::integral_constant<int, 3>{});
  return f(std::integral_constant<int, 2>{});
}

// `frames_dir`: where the frames are read; `final_frames_dir`, where they are once the
// reduction is committed (a post-hoc analysis's staging directory differs from it).
template <int D>
RunReduction reduce_one_run(reduction::RunBase opened, const fs::path& frames_dir,
                            bool allow_posthoc, bool posthoc, const fs::path& out_dir,
                            Clock::time_point started, const fs::path& final_frames_dir) {
  std::vector<reduction::RunInput<D>> runs;
  runs.push_back(reduction::load_run<D>(std::move(opened), frames_dir, allow_posthoc));
  if (posthoc) runs.back().frames_from_trajectory = true;
  runs.back().frames_dir = final_frames_dir;
  return reduce_runs(runs, out_dir, "run", started);
}

}  // namespace

RunReduction reduce_run_directory(const fs::path& run_dir, const ReductionOptions& options) {
  const auto started = Clock::now();
  reduction::check_overrides(options);
  reduction::RunBase run = reduction::open_run(run_dir, options);
  return with_dimension(run.config.system.dimension, [&](auto d) {
    return reduce_one_run<decltype(d)::value>(std::move(run), run_dir / run_layout::kFrames, true,
                                              false, run_dir, started,
                                              run_dir / run_layout::kFrames);
  });
}

RunReduction reduce_run_from_trajectory(const fs::path& run_dir, const fs::path& out_dir,
                                        const ReductionOptions& options) {
  const auto started = Clock::now();
  reduction::check_overrides(options, /*posthoc=*/true);
  reduction::RunBase run = reduction::open_run(run_dir, options);
  const fs::path frames_dir = out_dir / run_layout::kFrames, staging = out_dir / kFramesStaging;
  // The frames are written (each whole) before the group exists: a group defers every write.
  const std::vector<fs::path> staged = analyse_trajectory(run_dir, staging, options.overrides);
  CommitGroup frames_and_reduction;
  stage_frames(frames_and_reduction, staged, frames_dir);
  RunReduction r = with_dimension(run.config.system.dimension, [&](auto d) {
    return reduce_one_run<decltype(d)::value>(std::move(run), staging, false, true, out_dir,
                                              started, frames_dir);
  });
  frames_and_reduction.commit();
  remove_staging(staging);
  return r;
}

RunReduction reduce_bare_trajectory(const fs::path& file, const fs::path& out_dir,
                                    const ReductionOptions& options) {
  const auto started = Clock::now();
  const fs::path frames_dir = out_dir / run_layout::kFrames, staging = out_dir / kFramesStaging;
  reduction::BareTrajectory analysed = reduction::analyse_bare_trajectory(file, staging, options);
  const Json source = analysed.run.source;
  CommitGroup frames_and_reduction;  // after the frames are written (a group defers every write)
  stage_frames(frames_and_reduction, list_frame_files(staging), frames_dir);
  RunReduction r = with_dimension(analysed.dimension, [&](auto d) {
    std::vector<reduction::RunInput<decltype(d)::value>> runs;
    runs.push_back(reduction::load_bare_trajectory<decltype(d)::value>(std::move(analysed)));
    runs.back().frames_dir = frames_dir;
    return reduce_runs(runs, out_dir, "trajectory", started);
  });
  frames_and_reduction.commit();
  remove_staging(staging);
  r.notes = {
      fmt::format("{} read as {} ({} frames)", file.string(), source["format"].get<std::string>(),
                  source["frames"].get<std::size_t>()),
      "lengths: " + source["length_unit"].get<std::string>(),
      "times: " + source["time_unit"].get<std::string>(),
      "skipped (no thermo.csv: bare trajectory): alpha(t), t0 and the Haff fit; T(t) is that of "
      "the frames (summary.json \"skipped\")"};
  return r;
}

RunReduction reduce_ensemble(const std::vector<fs::path>& run_dirs, const fs::path& out_dir,
                             const ReductionOptions& options) {
  const auto started = Clock::now();
  if (run_dirs.empty())
    throw InputError("reduce_ensemble: empty run list; give at least one run directory");
  reduction::check_overrides(options);
  for (const fs::path& d : run_dirs) {
    std::error_code ec;
    if (fs::exists(out_dir, ec) && fs::exists(d, ec) && fs::equivalent(out_dir, d, ec))
      throw InputError(
          fmt::format("--out {} is one of the runs; the ensemble's outputs would "
                      "overwrite that run's own reduction (choose another directory)",
                      out_dir.string()));
  }
  // One configuration (so one dimension) and distinct seeds, before any frame is read.
  std::vector<reduction::RunBase> opened;
  opened.reserve(run_dirs.size());
  for (const fs::path& d : run_dirs) opened.push_back(reduction::open_run(d, options));
  reduction::check_same_configuration(opened);
  return with_dimension(opened.front().config.system.dimension, [&](auto dim) {
    constexpr int D = decltype(dim)::value;
    std::vector<reduction::RunInput<D>> runs;
    for (reduction::RunBase& run : opened) {
      const fs::path frames = run.dir / run_layout::kFrames;
      runs.push_back(reduction::load_run<D>(std::move(run), frames, true));
    }
    reduction::check_same_times(runs);
    return reduce_runs(runs, out_dir, "ensemble", started);
  });
}

}  // namespace granmd::analysis
