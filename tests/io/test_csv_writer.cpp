// CSV tables: shortest round-trip numbers, rows on disk as they are written, the final name only
// for a complete table.
#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

#include "granmd/io/atomic_file.hpp"
#include "granmd/io/csv_writer.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

using CsvTest = IoTest;

TEST_F(CsvTest, RowsAreOnDiskAsTheyAreWrittenAndCloseRenames) {
  const fs::path path = file("thermo.csv");
  CsvWriter csv(path, {"step", "time", "kinetic"});
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(read_text(partial_path(path)), "step,time,kinetic\n");
  csv.row({std::int64_t{-10}, 0.5, 0.1});
  EXPECT_EQ(read_text(partial_path(path)), "step,time,kinetic\n-10,0.5,0.1\n");
  const std::vector<double> doubles{20, 1.0, 1.0 / 3.0};  // as thermo_row() gives them
  csv.row(doubles);
  EXPECT_EQ(csv.rows(), 2u);
  csv.close();
  EXPECT_FALSE(csv.is_open());
  EXPECT_EQ(read_text(path), "step,time,kinetic\n-10,0.5,0.1\n20,1,0.3333333333333333\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"thermo.csv"});
}

TEST_F(CsvTest, AWriterThatIsNotClosedLeavesEveryRowInThePartial) {
  const fs::path path = file("thermo.csv");
  {
    CsvWriter csv(path, {"a"});
    csv.row({1.5});
  }  // as when a run dies
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(read_text(partial_path(path)), "a\n1.5\n");
}

TEST_F(CsvTest, DoublesUseTheShortestRoundTripForm) {
  const std::vector<double> values = {0.1,
                                      1.0 / 3.0,
                                      -0.0,
                                      1e-300,
                                      std::numeric_limits<double>::denorm_min(),
                                      1e308,
                                      123456789.125,
                                      2.0 / 3.0 * 1e-5};
  const fs::path path = file("values.csv");
  write_csv_atomically(path, {"v"}, {values});
  const std::string text = read_text(path);
  std::vector<std::string> lines;
  for (std::size_t begin = 0, end; (end = text.find('\n', begin)) != std::string::npos;
       begin = end + 1)
    lines.push_back(text.substr(begin, end - begin));
  ASSERT_EQ(lines.size(), values.size() + 1);
  EXPECT_EQ(lines[0], "v");
  EXPECT_EQ(lines[1], "0.1");
  EXPECT_EQ(lines[3], "-0");
  EXPECT_EQ(lines[4], "1e-300");
  for (std::size_t i = 0; i < values.size(); ++i)
    EXPECT_EQ(bits(std::strtod(lines[i + 1].c_str(), nullptr)), bits(values[i])) << lines[i + 1];
}

TEST_F(CsvTest, IntegersAndSpecialValues) {
  const fs::path path = file("t.csv");
  CsvWriter csv(path, {"i", "u", "nan", "inf"});
  csv.row({std::numeric_limits<std::int64_t>::max(), std::size_t{7},
           std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()});
  csv.close();
  EXPECT_EQ(read_text(path), "i,u,nan,inf\n9223372036854775807,7,nan,-inf\n");
}

TEST_F(CsvTest, WholeTable) {
  const fs::path path = file("table.csv");
  write_csv_atomically(path, {"size", "count"}, {{1, 2, 3}, {10, 0.5, 0}});
  EXPECT_EQ(read_text(path), "size,count\n1,10\n2,0.5\n3,0\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"table.csv"});
}

TEST_F(CsvTest, MisuseIsRejected) {
  const fs::path path = file("t.csv");
  EXPECT_THROW(CsvWriter(path, {"a,b"}), std::invalid_argument);
  EXPECT_THROW(CsvWriter(path, {}), std::invalid_argument);
  EXPECT_THROW(write_csv_atomically(path, {"a", "b"}, {{1.0}, {1.0, 2.0}}), std::invalid_argument);
  EXPECT_THROW(write_csv_atomically(path, {"a", "b"}, {{1.0}}), std::invalid_argument);
  EXPECT_TRUE(listing().empty());
  CsvWriter csv(path, {"a", "b"});
  EXPECT_THROW(csv.row({1.0}), std::invalid_argument);
  EXPECT_THROW(CsvWriter().row({1.0}), std::logic_error);
  EXPECT_THROW(CsvWriter(file("missing") / "t.csv", {"a"}), std::system_error);
}

}  // namespace
}  // namespace granmd::test
