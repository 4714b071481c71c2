#include "granmd/run/run_driver_trajectories.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>

#include "granmd/config/config_io.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/h5md_reader.hpp"
#include "granmd/io/run_layout.hpp"
#include "granmd/io/trajectory_formats.hpp"
#include "granmd/version.hpp"

namespace granmd {
namespace fs = std::filesystem;

void RunTrajectories::open(const fs::path& dir, const Config& config,
                           std::span<const ParticleState> kept_frames) {
  const TrajectoryMetadata metadata{to_toml(config),        kVersion,
                                    kGitRevision,           config.output.author,
                                    config.initial.seed,    config.potential.r1,
                                    config.system.dimension};
  const auto& formats = config.output.formats;
  const auto n = static_cast<std::size_t>(config.system.n_particles);
  // output.formats is validated against the registry and always lists h5md, the first row.
  for (const TrajectoryFormatEntry& e : trajectory_formats()) {
    if (std::find(formats.begin(), formats.end(), e.facts.name) == formats.end()) continue;
    writers_.push_back(e.writer());
    writers_.back()->open(dir / e.facts.run_file, n, config.box_length(), metadata, kept_frames);
  }
}

void RunTrajectories::append(const ParticleState& state) {
  for (const auto& w : writers_) w->append(state);
}

void RunTrajectories::close() {
  for (const auto& w : writers_) w->close();
}

std::vector<ParticleState> frames_of_earlier_legs(const fs::path& dir, std::int64_t step,
                                                  std::span<const std::int64_t> frame_steps) {
  const fs::path legs[] = {partial_path(dir / run_layout::kTrajectory),
                           dir / run_layout::kTrajectory};
  std::vector<std::string> unreadable;
  std::vector<ParticleState> frames = read_frames_of_legs(legs, step, &unreadable);
  for (const std::string& why : unreadable)
    std::fprintf(stderr,
                 "granmd: warning: --restart: %s; its frames are taken from the other "
                 "trajectory file where it has them\n",
                 why.c_str());
  std::set<std::int64_t> have;
  for (const ParticleState& f : frames) have.insert(f.step);
  std::string missing;
  for (std::int64_t s : frame_steps)
    if (s <= step && !have.count(s)) missing += (missing.empty() ? "" : ", ") + std::to_string(s);
  if (!missing.empty()) {
    std::fprintf(stderr,
                 "granmd: warning: --restart: the trajectory frames at step(s) %s are "
                 "in no readable trajectory file and are before the checkpoint, so they "
                 "cannot be recomputed; trajectory.h5 will lack them\n",
                 missing.c_str());
  }
  return frames;
}

}  // namespace granmd
