// output.formats and output.author: read, written back, validated with messages that name the key,
// the bad value and the allowed ones; what a restart and an ensemble may change.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "expect_input_error.hpp"
#include "granmd/config/config_io.hpp"

namespace granmd {
namespace {

TEST(OutputFormats, DefaultIsH5mdOnlyAndAuthorEmpty) {
  const Config c = default_config();
  EXPECT_EQ(c.output.formats, std::vector<std::string>{"h5md"});
  EXPECT_EQ(c.output.author, "");
  const std::string toml = to_toml(c);
  EXPECT_NE(toml.find("formats = [\"h5md\"]\n"), std::string::npos) << toml;
  EXPECT_NE(toml.find("author = \"\"\n"), std::string::npos) << toml;
}

TEST(OutputFormats, ReadFromTomlAndOverridesAndWrittenBack) {
  Config c =
      parse_config("[output]\nformats = [\"h5md\", \"xyz\"]\nauthor = \"Jo \\\"Q\\\" Doe\"\n",
                   "c.toml", {"output.formats=[\"gsd\", \"h5md\", \"xyz\"]"});
  EXPECT_EQ(c.output.formats, (std::vector<std::string>{"gsd", "h5md", "xyz"}));
  EXPECT_EQ(c.output.author, "Jo \"Q\" Doe");
  EXPECT_EQ(parse_config(to_toml(c), "written.toml"), c);
}

TEST(OutputFormats, UnknownFormatNamesKeyValueAndAllowedOnes) {
  EXPECT_INPUT_ERROR(parse_config("[output]\nformats = [\"h5md\", \"pdb\"]\n", "c.toml"),
                     {"c.toml", "output.formats[1]", "\"pdb\"", "\"h5md\"", "\"gsd\"", "\"xyz\""});
}

TEST(OutputFormats, RepeatsAndAMissingH5mdAreRefused) {
  EXPECT_INPUT_ERROR(parse_config("[output]\nformats = [\"h5md\", \"gsd\", \"gsd\"]\n", "c.toml"),
                     {"output.formats", "repeats", "\"gsd\""});
  EXPECT_INPUT_ERROR(parse_config("[output]\nformats = [\"gsd\"]\n", "c.toml"),
                     {"output.formats", "\"h5md\"", "restart"});
  EXPECT_INPUT_ERROR(parse_config("[output]\nformats = []\n", "c.toml"),
                     {"output.formats", "\"h5md\""});
}

TEST(OutputFormats, WrongTypesNameTheKey) {
  EXPECT_INPUT_ERROR(parse_config("[output]\nformats = \"gsd\"\n", "c.toml"),
                     {"'output.formats' must be an array of strings"});
  EXPECT_INPUT_ERROR(parse_config("[output]\nformats = [\"h5md\", 3]\n", "c.toml"),
                     {"'output.formats[1]' must be a string"});
  EXPECT_INPUT_ERROR(parse_config("[output]\nauthor = 3\n", "c.toml"),
                     {"'output.author' must be a string"});
}

TEST(OutputFormats, AuthorMayChangeOnRestartFormatsMayNot) {
  const auto restart = keys_with(kMayChangeOnRestart);
  EXPECT_NE(std::find(restart.begin(), restart.end(), "output.author"), restart.end());
  EXPECT_EQ(std::find(restart.begin(), restart.end(), "output.formats"), restart.end());
  const auto ensemble = keys_with(kMayDifferInEnsemble);
  EXPECT_NE(std::find(ensemble.begin(), ensemble.end(), "output.formats"), ensemble.end());
  EXPECT_NE(std::find(ensemble.begin(), ensemble.end(), "output.author"), ensemble.end());
}

}  // namespace
}  // namespace granmd
