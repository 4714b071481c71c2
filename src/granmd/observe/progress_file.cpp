#include "granmd/observe/progress_file.hpp"

#include <unistd.h>

#include <cmath>
#include <ctime>

#include <nlohmann/json.hpp>

#include "granmd/io/atomic_file.hpp"

namespace granmd {

namespace {
constexpr double kRateWindowSeconds = 300.0;  // the gas cools and clusters: a recent rate

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof(buf) - 1) != 0) return "unknown";
  return buf;
}
}  // namespace

ProgressFile::ProgressFile(std::filesystem::path path, std::int64_t last_step,
                           std::size_t particles, double dt, double interval_seconds)
    : path_(std::move(path)),
      last_(last_step),
      particles_(particles),
      dt_(dt),
      interval_(interval_seconds) {
  start_ = last_write_ = std::chrono::steady_clock::now();
}

void ProgressFile::update(std::int64_t step) {
  const auto now = std::chrono::steady_clock::now();
  const double wall = std::chrono::duration<double>(now - start_).count();
  if (window_.empty() || wall - window_.back().first >= 1.0) window_.emplace_back(wall, step);
  while (window_.size() > 2 && wall - window_.front().first > kRateWindowSeconds)
    window_.pop_front();
  if (written_ && std::chrono::duration<double>(now - last_write_).count() < interval_) return;
  write(step, "running", wall);
}

void ProgressFile::finish(std::int64_t step, const char* state) {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  window_.emplace_back(wall, step);
  write(step, state, wall);
}

void ProgressFile::write(std::int64_t step, const char* state, double wall) {
  double steps_per_s = 0.0;
  if (window_.size() >= 2) {
    const auto& [w0, s0] = window_.front();
    const auto& [w1, s1] = window_.back();
    if (w1 > w0) steps_per_s = static_cast<double>(s1 - s0) / (w1 - w0);
  }
  nlohmann::ordered_json j;
  j["state"] = state;
  j["step"] = step;
  j["last_step"] = last_;
  j["time"] = static_cast<double>(step) * dt_;
  j["t_end"] = static_cast<double>(last_) * dt_;
  j["particles"] = particles_;
  j["particle_steps_per_second"] = steps_per_s * static_cast<double>(particles_);
  if (steps_per_s > 0 && step < last_) {
    j["eta_seconds"] = static_cast<double>(last_ - step) / steps_per_s;
  } else if (step >= last_) {
    j["eta_seconds"] = 0.0;
  } else {
    j["eta_seconds"] = nullptr;
  }
  j["wall_seconds"] = wall;
  j["host"] = host_name();
  j["pid"] = static_cast<long>(::getpid());
  j["updated_unix"] = static_cast<double>(std::time(nullptr));
  j["interval_seconds"] = interval_;
  // A progress report must never stop a run: a full disk or a read-only directory shows up in
  // the run's real outputs, which fail loudly.
  try {
    write_text_atomically(path_, j.dump(1) + "\n");
  } catch (const std::exception&) {}
  written_ = true;
  last_write_ = std::chrono::steady_clock::now();
}

}  // namespace granmd
