// The force-law keys (potential.law, potential.k_n, [dissipation]): defaults keep the paper's
// model, each law and its parameters read and write back, bad values and undefined pairs of
// laws are refused naming the keys.
#include <gtest/gtest.h>

#include <string>

#include "expect_input_error.hpp"
#include "granmd/config/config_io.hpp"

namespace granmd {
namespace {

TEST(LawKeys, DefaultsAreThePapersModel) {
  const Config c = default_config();
  EXPECT_EQ(c.potential.law, "shell");
  EXPECT_EQ(c.dissipation.law, "friction");
  EXPECT_EQ(c.potential.k_n, 2000.0);
  EXPECT_EQ(c.dissipation.restitution, 0.9);
  EXPECT_EQ(c.dissipation.damping, 5.0);
}

TEST(LawKeys, EachLawReadsAndWritesBack) {
  for (const char* toml : {"[potential]\nlaw = \"spring\"\nk_n = 5000\n[dissipation]\n"
                           "law = \"dashpot\"\nrestitution = 0.75\n",
                           "[potential]\nlaw = \"hertz\"\nk_n = 3e4\n[dissipation]\n"
                           "law = \"kuwabara-kono\"\ndamping = 12.5\n",
                           "[potential]\nlaw = \"hertz\"\n[friction]\nmu = 0.2\n"}) {
    const Config c = parse_config(toml, "laws.toml");
    EXPECT_EQ(parse_config(to_toml(c), "resolved.toml"), c) << toml;
  }
  const Config c = parse_config(
      "", "empty.toml",
      {"potential.law=spring", "dissipation.law=dashpot", "dissipation.restitution=0.5"});
  EXPECT_EQ(c.potential.law, "spring");
  EXPECT_EQ(c.dissipation.law, "dashpot");
  EXPECT_EQ(c.dissipation.restitution, 0.5);
}

TEST(LawKeys, BadValuesAreRefusedNamingTheKey) {
  EXPECT_INPUT_ERROR(parse_config("[potential]\nlaw = \"lj\"", "bad.toml"),
                     {"bad.toml", "potential.law", "\"shell\", \"spring\", \"hertz\"", "\"lj\""});
  EXPECT_INPUT_ERROR(parse_config("[potential]\nk_n = 0", "bad.toml"),
                     {"potential.k_n", "> 0", "got 0"});
  EXPECT_INPUT_ERROR(parse_config("[dissipation]\nlaw = \"viscous\"", "bad.toml"),
                     {"dissipation.law", "\"friction\", \"dashpot\", \"kuwabara-kono\""});
  for (const char* e : {"0.0", "-0.5", "1.5"}) {
    EXPECT_INPUT_ERROR(parse_config(std::string("[dissipation]\nrestitution = ") + e, "bad.toml"),
                       {"dissipation.restitution", "in (0, 1]", e});
  }
  EXPECT_INPUT_ERROR(parse_config("[dissipation]\ndamping = -1", "bad.toml"),
                     {"dissipation.damping", ">= 0"});
  // e = 1 (elastic) and zero damping are allowed.
  EXPECT_NO_THROW(
      parse_config("[potential]\nlaw = \"spring\"\n[dissipation]\nlaw = \"dashpot\"\n"
                   "restitution = 1.0\n",
                   "ok.toml"));
  EXPECT_NO_THROW(
      parse_config("[potential]\nlaw = \"hertz\"\n[dissipation]\n"
                   "law = \"kuwabara-kono\"\ndamping = 0\n",
                   "ok.toml"));
}

TEST(LawKeys, UndefinedPairsOfLawsAreRefusedNamingBothKeys) {
  EXPECT_INPUT_ERROR(parse_config("[dissipation]\nlaw = \"dashpot\"", "bad.toml"),
                     {"dissipation.law = \"dashpot\"", "needs potential.law = \"spring\"",
                      "got potential.law = \"shell\""});
  EXPECT_INPUT_ERROR(
      parse_config("[potential]\nlaw = \"hertz\"\n[dissipation]\nlaw = \"dashpot\"", "bad.toml"),
      {"needs potential.law = \"spring\"", "got potential.law = \"hertz\""});
  EXPECT_INPUT_ERROR(parse_config("[potential]\nlaw = \"spring\"\n[dissipation]\n"
                                  "law = \"kuwabara-kono\"",
                                  "bad.toml"),
                     {"dissipation.law = \"kuwabara-kono\"", "needs potential.law = \"hertz\""});
  EXPECT_INPUT_ERROR(parse_config("[dissipation]\nlaw = \"kuwabara-kono\"", "bad.toml"),
                     {"needs potential.law = \"hertz\"", "got potential.law = \"shell\""});
  // Solid friction goes with every normal law.
  for (const char* normal : {"shell", "spring", "hertz"}) {
    EXPECT_NO_THROW(parse_config(std::string("[potential]\nlaw = \"") + normal + "\"", "ok.toml"))
        << normal;
  }
}

// The soft laws interact below r1, so the neighbour cells are r1 + skin, and the limit on the
// box names r1.
TEST(LawKeys, NeighbourCellsOfTheSoftLawsUseTheContactDistance) {
  EXPECT_INPUT_ERROR(
      parse_config("[system]\nn_particles = 2\n[potential]\nlaw = \"spring\"", "bad.toml"),
      {"potential.r1 + neighbor.skin = 1.3", "L >= 3.9"});
  EXPECT_INPUT_ERROR(parse_config("[system]\nn_particles = 2", "bad.toml"),
                     {"potential.r2 + neighbor.skin = 1.4", "L >= 4.2"});
}

}  // namespace
}  // namespace granmd
