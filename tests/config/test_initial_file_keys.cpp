// initial.format, initial.frame and initial.time: how initial.file is read. The frame is chosen
// by one of frame and time, and none of the three means anything without a file.
#include <gtest/gtest.h>

#include <string>

#include "expect_input_error.hpp"
#include "granmd/config/config_io.hpp"

namespace granmd {
namespace {

TEST(InitialFileKeys, DefaultsAndValuesRoundTrip) {
  const Config d = default_config();
  EXPECT_EQ(d.initial.format, "auto");
  EXPECT_EQ(d.initial.frame, -1);
  EXPECT_FALSE(d.initial.time.has_value());
  const Config c = parse_config(
      "[initial]\nfile = \"x.dump\"\nformat = \"lammps-dump\"\ntime = 2.5\n", "in.toml");
  EXPECT_EQ(c.initial.format, "lammps-dump");
  ASSERT_TRUE(c.initial.time.has_value());
  EXPECT_EQ(*c.initial.time, 2.5);
  EXPECT_EQ(parse_config(to_toml(c), "again.toml"), c);
  EXPECT_EQ(parse_config("[initial]\nfile = \"x.h5\"\nframe = -2\n", "in.toml").initial.frame, -2);
}

TEST(InitialFileKeys, ImpossibleCombinationsNameTheKeys) {
  EXPECT_INPUT_ERROR(parse_config("[initial]\nfile = \"x.h5\"\nframe = 3\ntime = 1.0\n", "a.toml"),
                     {"a.toml", "initial.frame = 3 and initial.time = 1.0 are both set"});
  EXPECT_INPUT_ERROR(parse_config("[initial]\ntime = 1.0\n", "b.toml"),
                     {"b.toml", "initial.time is set but initial.file is empty"});
  EXPECT_INPUT_ERROR(parse_config("[initial]\nframe = 0\n", "c.toml"),
                     {"initial.frame is set but initial.file is empty"});
  EXPECT_INPUT_ERROR(parse_config("[initial]\nfile = \"x.h5\"\nformat = \"gro\"\n", "d.toml"),
                     {"initial.format must be one of", "\"lammps-data\"", "got \"gro\""});
  EXPECT_INPUT_ERROR(parse_config("[initial]\nfile = \"x.h5\"\n", "e.toml", {"initial.time=nan"}),
                     {"initial.time"});
}

}  // namespace
}  // namespace granmd
