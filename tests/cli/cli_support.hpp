#pragma once
// Running the real `granmd` binary from tests: exit code and combined output.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace granmd::testing {

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

inline CommandResult run_command(const std::string& command) {
  CommandResult r;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) r.output += buffer;
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline CommandResult granmd(const std::string& args) {
  return run_command(std::string(GRANMD_BINARY) + " " + args);
}

// `granmd run CONFIG --out OUT EXTRA`, with `env` ("NAME=value ...") in its environment.
inline CommandResult granmd_run(const std::filesystem::path& config,
                                const std::filesystem::path& out, const std::string& extra = "",
                                const std::string& env = "") {
  return run_command((env.empty() ? std::string() : "env " + env + " ") + GRANMD_BINARY + " run '" +
                     config.string() + "' --out '" + out.string() + "' " + extra);
}

// A fresh directory under the build tree's temp area, removed first if it exists.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "granmd-tests" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A scratch directory per test and process (ctest runs tests side by side), with the test's
// config file in it; removed after a test that passed (kept for a look after a failure).
class ScratchDirTest : public ::testing::Test {
 protected:
  ScratchDirTest(std::string prefix, std::string config_name, std::string config_text)
      : prefix_(std::move(prefix)),
        config_name_(std::move(config_name)),
        config_text_(std::move(config_text)) {}
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() / "granmd-tests" /
           (prefix_ + "-" + info->name() + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    std::ofstream(config()) << config_text_;
  }
  void TearDown() override {
    if (!HasFailure()) {
      std::error_code ignored;
      std::filesystem::remove_all(dir_, ignored);
    }
  }
  std::filesystem::path config() const { return dir_ / config_name_; }
  std::filesystem::path dir_;

 private:
  std::string prefix_, config_name_, config_text_;
};

inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A path in single quotes, for a shell command line.
inline std::string quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

// Column `name` of a CSV file with a header row, as numbers ("nan" read as NaN); a name not in
// the header is a test failure.
inline std::vector<double> csv_column(const std::filesystem::path& csv, const std::string& name) {
  std::istringstream in(read_file(csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) header.push_back(c);
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name << " not in " << csv;
  const auto at = static_cast<std::size_t>(it - header.begin());
  std::vector<double> values;
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (std::size_t k = 0; std::getline(row, cell, ','); ++k)
      if (k == at) values.push_back(std::strtod(cell.c_str(), nullptr));
  }
  return values;
}

}  // namespace granmd::testing
