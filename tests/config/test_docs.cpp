// docs/config.md stays true: its TOML examples parse, and it documents every key; docs/laws.md
// holds the laws' tables as the laws declare them.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "granmd/config/config_io.hpp"
#include "granmd/config/law_table.hpp"

namespace granmd {
namespace {

std::string read_docs(const char* page = "config.md") {
  std::ifstream in(std::string(GRANMD_SOURCE_DIR) + "/docs/" + page);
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

// docs/laws.md, between its markers, is law_tables_markdown() exactly: the laws, their keys,
// defaults, units, bounds and pairing rules as model/ declares them. On a change of a law's
// declaration, paste the table this test prints.
TEST(LawDocs, TheTablesOfDocsLawsAreTheRegistrys) {
  const std::string docs = read_docs("laws.md");
  const std::string open = "<!-- law tables: generated from model/law_registry.hpp -->\n";
  const std::string close = "<!-- end of law tables -->";
  const auto begin = docs.find(open);
  ASSERT_NE(begin, std::string::npos) << "docs/laws.md lacks " << open;
  const auto end = docs.find(close, begin);
  ASSERT_NE(end, std::string::npos);
  const std::string tables = docs.substr(begin + open.size(), end - begin - open.size());
  EXPECT_EQ(tables, law_tables_markdown()) << "docs/laws.md should hold:\n"
                                           << law_tables_markdown();
}

TEST(ConfigDocs, PaperExampleParses) {
  const auto blocks = toml_blocks(read_docs());
  ASSERT_EQ(blocks.size(), 1u);
  const Config c = parse_config(blocks[0], "docs/config.md");
  EXPECT_EQ(c.system.n_particles, 250000);
  EXPECT_EQ(c.system.number_density, 0.30);
  EXPECT_EQ(c.law_number("friction.mu"), 0.10);
  EXPECT_EQ(c.run.duration, 500.0);
  EXPECT_EQ(c.output.trajectory_times, (std::vector<double>{50, 150, 300, 500}));
  EXPECT_EQ(c.integrator.dt, 5e-4);
}

// Every key to_toml writes (plus box_length, unset by default) appears as `key` in the page, or,
// for a law's own key, in docs/laws.md's generated table (a new law's keys need no other page).
TEST(ConfigDocs, EveryKeyIsDocumented) {
  const std::string docs = read_docs(), laws = read_docs("laws.md");
  std::istringstream toml(to_toml(default_config()) + "box_length = 1.0\n");
  std::string line, section;
  while (std::getline(toml, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {  // a [section] header as it is
      section = line.substr(1, line.size() - 2);
      EXPECT_NE(docs.find(line), std::string::npos) << line << " is not in docs/config.md";
      continue;
    }
    const std::string key = line.substr(0, line.find(" = "));
    const bool in_config = docs.find('`' + key + '`') != std::string::npos;
    const bool in_laws = laws.find('`' + section + '.' + key + '`') != std::string::npos;
    EXPECT_TRUE(in_config || in_laws) << section << "." << key << " is in neither page";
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
