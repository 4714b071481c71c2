// docs/config.md stays true: its TOML examples parse, and it documents every key.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "granmd/config/config_io.hpp"

namespace granmd {
namespace {

std::string read_docs() {
  std::ifstream in(std::string(GRANMD_SOURCE_DIR) + "/docs/config.md");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> toml_blocks(const std::string& markdown) {
  std::vector<std::string> blocks;
  const std::string open = "```toml\n", close = "```";
  for (auto at = markdown.find(open); at != std::string::npos; at = markdown.find(open, at)) {
    at += open.size();
    const auto end = markdown.find(close, at);
    blocks.push_back(markdown.substr(at, end - at));
    at = end;
  }
  return blocks;
}

TEST(ConfigDocs, PaperExampleParses) {
  const auto blocks = toml_blocks(read_docs());
  ASSERT_EQ(blocks.size(), 1u);
  const Config c = parse_config(blocks[0], "docs/config.md");
  EXPECT_EQ(c.system.n_particles, 250000);
  EXPECT_EQ(c.system.number_density, 0.30);
  EXPECT_EQ(c.friction.mu, 0.10);
  EXPECT_EQ(c.run.duration, 500.0);
  EXPECT_EQ(c.output.trajectory_times, (std::vector<double>{50, 150, 300, 500}));
  EXPECT_EQ(c.integrator.dt, 5e-4);
}

// Every key to_toml writes (plus box_length, unset by default) appears as `key` in the page.
TEST(ConfigDocs, EveryKeyIsDocumented) {
  const std::string docs = read_docs();
  std::istringstream toml(to_toml(default_config()) + "box_length = 1.0\n");
  std::string line;
  while (std::getline(toml, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::string name = line;  // a [section] header as it is, a key as `key`
    if (line[0] != '[') name = '`' + line.substr(0, line.find(" = ")).append(1, '`');
    EXPECT_NE(docs.find(name), std::string::npos) << name << " is not in docs/config.md";
  }
}

// The facts of the key table (config_keys.hpp) are listed in the page exactly: one line per fact
// naming its keys in table order.
TEST(ConfigDocs, KeyFactsAreDocumentedAsTheTableHasThem) {
  const std::string docs = read_docs();
  for (unsigned fact :
       {kMayChangeOnRestart, kMayDifferInEnsemble, kReductionOnly, kFrameAnalysis}) {
    const std::vector<std::string> keys = keys_with(fact);
    ASSERT_FALSE(keys.empty());
    std::string line = "- `" + fact_names(fact).at(0) + "`: ";
    for (std::size_t i = 0; i < keys.size(); ++i) line += (i ? ", `" : "`") + keys[i] + "`";
    line += " (";
    EXPECT_NE(docs.find(line), std::string::npos) << "docs/config.md lacks the line\n" << line;
  }
}

}  // namespace
}  // namespace granmd
