// README.md's "Running" commands run as written, in order, from a directory laid out like the
// repository root after a build (build/granmd, configs/, the granmd Python package), so a
// reader who copies them gets what README says. The block is the first ```sh block after
// "## Running"; the test fails if that block is missing, if any line exits non-zero, or if the
// files the lines promise are not there.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"

namespace granmd::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> readme_running_block() {
  const std::string readme = read_file(fs::path(GRANMD_SOURCE_DIR) / "README.md");
  const auto section = readme.find("\n## Running\n");
  if (section == std::string::npos) return {};
  const auto open = readme.find("```sh\n", section);
  const auto close = readme.find("\n```", open + 6);
  if (open == std::string::npos || close == std::string::npos) return {};
  std::istringstream in(readme.substr(open + 6, close - open - 6));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') lines.push_back(line);
  return lines;
}

TEST(Readme, RunningCommandsRunAsWrittenInOrder) {
  const std::vector<std::string> lines = readme_running_block();
  ASSERT_GE(lines.size(), 6u) << "README.md has no ```sh block under \"## Running\"";
  // The repository root as a reader has it after `make test`: build/ holds the binary.
  const fs::path root = fresh_dir("readme");
  fs::create_directory_symlink(fs::path(GRANMD_BINARY).parent_path(), root / "build");
  fs::create_directory_symlink(fs::path(GRANMD_SOURCE_DIR) / "configs", root / "configs");
  fs::create_directory_symlink(fs::path(GRANMD_SOURCE_DIR) / "python" / "granmd", root / "granmd");
  for (const std::string& line : lines) {
    write_file(root / "line.sh", line + "\n");
    const CommandResult r =
        run_command("cd '" + root.string() + "' && OMP_NUM_THREADS=1 bash -e line.sh < /dev/null");
    ASSERT_EQ(r.exit_code, 0) << "README line failed: " << line << "\n" << r.output;
  }
  // what the lines say they make
  for (const char* f :
       {"runs/mu03/timing.json", "runs/mu03/summary.json", "runs/seed3/trajectory.h5",
        "runs/ensemble/summary.json", "runs/ensemble/figures/report.md",
        "runs/ensemble/figures/fig3_temperature.png"})
    EXPECT_TRUE(fs::exists(root / f)) << f;
  // the restart extended the run to the new duration
  const std::string thermo = read_file(root / "runs/mu03/thermo.csv");
  EXPECT_NE(thermo.find("\n600000,300,"), std::string::npos) << "no thermo row at t = 300";
  fs::remove_all(root);
}

}  // namespace
}  // namespace granmd::testing
