// Every column of thermo.csv is documented, with its units, in docs/file-formats.md
// ("thermo.csv, column by column"), and the page names no column the log does not have.
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "granmd/observe/thermo.hpp"

namespace granmd {
namespace {

std::string thermo_section() {
  std::ifstream in(std::string(GRANMD_SOURCE_DIR) + "/docs/file-formats.md");
  std::stringstream text;
  text << in.rdbuf();
  const std::string page = text.str();
  const auto start = page.find("### thermo.csv, column by column");
  if (start == std::string::npos) return {};
  const auto end = page.find("```", start);
  return page.substr(start, end - start);
}

TEST(ThermoDocs, EveryColumnHasARowWithUnits) {
  const std::string section = thermo_section();
  ASSERT_FALSE(section.empty()) << "docs/file-formats.md lacks the section";
  std::set<std::string> documented;
  std::istringstream lines(section);
  std::string line;
  const std::regex name("`([a-z_]+)`");
  while (std::getline(lines, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::string first_cell = line.substr(0, line.find(" |", 2));
    for (std::sregex_iterator it(first_cell.begin(), first_cell.end(), name), end; it != end; ++it)
      documented.insert((*it)[1]);
    // the units cell is not empty
    const auto a = line.find(" | ", 2), b = line.find(" | ", a + 3);
    EXPECT_TRUE(a != std::string::npos && b != std::string::npos && b > a + 3) << line;
  }
  const std::set<std::string> columns(thermo_columns().begin(), thermo_columns().end());
  EXPECT_EQ(documented, columns);
}

}  // namespace
}  // namespace granmd
