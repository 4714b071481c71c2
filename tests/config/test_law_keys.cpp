// The force-law keys (potential.law, the laws' own keys, the dissipation slots): defaults keep
// the paper's model, each law and its parameters read and write back, the two dissipation slots
// combine, the older single slot dissipation.law still reads (and conflicts with the slots are
// refused naming both keys), bad values and undefined pairs of laws are refused naming the keys.
#include <gtest/gtest.h>

#include <string>

#include <fmt/format.h>

#include "expect_input_error.hpp"
#include "granmd/config/config_io.hpp"

namespace granmd {
namespace {

TEST(LawKeys, DefaultsAreThePapersModel) {
  const Config c = default_config();
  EXPECT_EQ(c.potential.law, "shell");
  EXPECT_EQ(c.dissipation.normal, "none");
  EXPECT_EQ(c.dissipation.tangential, "friction");
  EXPECT_FALSE(c.dissipation.law.has_value());
  EXPECT_EQ(c.law_number("friction.mu"), 0.10);
  EXPECT_EQ(c.law_number("potential.k_n"), 2000.0);
  EXPECT_EQ(c.law_number("dissipation.restitution"), 0.9);
  EXPECT_EQ(c.law_number("dissipation.damping"), 5.0);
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
  EXPECT_EQ(c.dissipation.normal, "dashpot");
  EXPECT_EQ(c.dissipation.tangential, "none");
  EXPECT_EQ(c.law_number("dissipation.restitution"), 0.5);
}

// Normal damping and the friction force are two slots: both at once is a valid law.
TEST(LawKeys, TheTwoDissipationSlotsCombine) {
  const Config c = parse_config(
      "[potential]\nlaw = \"spring\"\n[friction]\nmu = 0.3\n[dissipation]\n"
      "normal = \"dashpot\"\ntangential = \"friction\"\nrestitution = 0.8\n",
      "both.toml");
  EXPECT_EQ(c.dissipation.normal, "dashpot");
  EXPECT_EQ(c.dissipation.tangential, "friction");
  EXPECT_EQ(parse_config(to_toml(c), "resolved.toml"), c);
  // The resolved file names the slots, not the older key.
  EXPECT_NE(to_toml(c).find("normal = \"dashpot\"\ntangential = \"friction\""), std::string::npos)
      << to_toml(c);
  EXPECT_EQ(to_toml(c).find("\nlaw = \"dashpot\""), std::string::npos);
  EXPECT_INPUT_ERROR(
      parse_config("[dissipation]\nnormal = \"viscous\"", "bad.toml"),
      {"dissipation.normal", "\"none\", \"dashpot\", \"kuwabara-kono\"", "\"viscous\""});
  EXPECT_INPUT_ERROR(parse_config("[dissipation]\ntangential = \"coulomb\"", "bad.toml"),
                     {"dissipation.tangential", "\"none\", \"friction\"", "\"coulomb\""});
  EXPECT_INPUT_ERROR(parse_config("[dissipation]\nnormal = \"dashpot\"", "bad.toml"),
                     {"dissipation.normal = \"dashpot\"", "needs potential.law = \"spring\"",
                      "got potential.law = \"shell\""});
}

// Every configuration written before the two slots reads as it did: dissipation.law maps onto
// them (config/dissipation_slots.hpp), alone or with slot keys that agree; a slot key that
// disagrees is refused naming both keys.
TEST(LawKeys, TheOlderSingleSlotMapsOntoTheTwo) {
  struct Case {
    const char* law;
    const char* normal;
    const char* tangential;
    const char* potential;
  };
  for (const Case& k :
       {Case{"friction", "none", "friction", "shell"}, Case{"dashpot", "dashpot", "none", "spring"},
        Case{"kuwabara-kono", "kuwabara-kono", "none", "hertz"}}) {
    const std::string old =
        fmt::format("[potential]\nlaw = \"{}\"\n[dissipation]\nlaw = \"{}\"\n", k.potential, k.law);
    const Config c = parse_config(old, "old.toml");
    EXPECT_EQ(c.dissipation.normal, k.normal) << k.law;
    EXPECT_EQ(c.dissipation.tangential, k.tangential) << k.law;
    EXPECT_FALSE(c.dissipation.law.has_value());
    const Config written_new = parse_config(
        fmt::format(
            "[potential]\nlaw = \"{}\"\n[dissipation]\nnormal = \"{}\"\ntangential = \"{}\"\n",
            k.potential, k.normal, k.tangential),
        "new.toml");
    EXPECT_EQ(c, written_new) << k.law;
    // The old key with slot keys that agree, from the file or --set.
    EXPECT_EQ(parse_config(old, "old.toml", {fmt::format("dissipation.normal={}", k.normal)}), c);
  }
  EXPECT_INPUT_ERROR(parse_config("[potential]\nlaw = \"spring\"\n[dissipation]\n"
                                  "law = \"dashpot\"\ntangential = \"friction\"\n",
                                  "mixed.toml"),
                     {"mixed.toml", "dissipation.law = \"dashpot\"",
                      "dissipation.tangential = \"friction\"", "drop dissipation.law"});
  EXPECT_INPUT_ERROR(parse_config("[dissipation]\nlaw = \"friction\"\n", "old.toml",
                                  {"dissipation.normal=dashpot"}),
                     {"dissipation.law = \"friction\"", "dissipation.normal = \"dashpot\""});
  // A Config built in code with the older key must agree with its slots too.
  Config c = default_config();
  c.dissipation.law = "dashpot";
  EXPECT_INPUT_ERROR(validate(c),
                     {"dissipation.law = \"dashpot\"", "dissipation.normal = \"none\""});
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
