// The memory this process may use (available_memory.hpp): /proc/meminfo and the cgroup limit.
#include "granmd/core/available_memory.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "granmd/core/error.hpp"

namespace granmd {
namespace {

std::uint64_t to_bytes(double b) {
  if (!(b < 1.8e19)) return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(std::ceil(b));
}

// The first whitespace-separated word of a file, "" if it cannot be read.
std::string first_word(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  if (in) in >> word;
  return word;
}

// A non-negative integer as the kernel writes it; false for "max", "" and anything else.
bool parse_count(const std::string& text, double& out) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return false;
  out = std::strtod(text.c_str(), nullptr);
  return true;
}

// MemAvailable of /proc/meminfo, bytes (infinity when absent).
double meminfo_available() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream words(line.substr(13));
    double kb = 0;
    if (words >> kb) return kb * 1024.0;
  }
  return std::numeric_limits<double>::infinity();
}

// The cgroup's limit less its current use, bytes (infinity when there is no limit). cgroup v2:
// the process's own group (from /proc/self/cgroup, "0::/path") or the root of the mount;
// cgroup v1: the memory controller's mount.
double cgroup_available() {
  std::string own;
  {
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("0::", 0) == 0) own = line.substr(3);
  }
  std::vector<std::string> dirs;
  if (!own.empty() && own != "/") dirs.push_back("/sys/fs/cgroup" + own);
  dirs.emplace_back("/sys/fs/cgroup");
  for (const std::string& dir : dirs) {
    double limit = 0;
    if (!parse_count(first_word(dir + "/memory.max"), limit)) continue;
    double used = 0;
    if (!parse_count(first_word(dir + "/memory.current"), used)) used = 0;
    return std::max(0.0, limit - used);
  }
  double limit = 0;
  // v1 writes a huge number (~2^63) for "no limit".
  if (parse_count(first_word("/sys/fs/cgroup/memory/memory.limit_in_bytes"), limit) &&
      limit < 1e18) {
    double used = 0;
    if (!parse_count(first_word("/sys/fs/cgroup/memory/memory.usage_in_bytes"), used)) used = 0;
    return std::max(0.0, limit - used);
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

std::uint64_t available_memory_bytes() {
  if (const char* env = std::getenv("GRANMD_MEMORY_LIMIT_BYTES"); env != nullptr && *env) {
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(env, &end);
    if (errno != 0 || end == env || *end != '\0' || !std::isfinite(v) || v <= 0)
      throw InputError("environment variable GRANMD_MEMORY_LIMIT_BYTES = '" + std::string(env) +
                       "' must be a positive number of bytes (such as 8e9)");
    return to_bytes(v);
  }
  const double available = std::min(meminfo_available(), cgroup_available());
  return std::isfinite(available) ? to_bytes(available) : std::numeric_limits<std::uint64_t>::max();
}

}  // namespace granmd
