#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "granmd/analysis/analysis_file.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {
using testing::expect_input_error;
namespace fs = std::filesystem;

class AnalysisFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("granmd_analysis_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::size_t files_in_dir() const {
    return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

std::string read_string_attr(hid_t obj, const char* name) {
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  char* p = nullptr;
  H5Aread(a, t, &p);
  std::string s = p ? p : "";
  H5free_memory(p);
  H5Tclose(t);
  H5Aclose(a);
  return s;
}

std::vector<double> read_doubles(hid_t file, const char* path) {
  hid_t d = H5Dopen2(file, path, H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  hid_t sp = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  std::vector<double> v(static_cast<std::size_t>(n));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  return v;
}

Table sample_table() {
  Table t("psi/correlation", "a test table");
  t.column("r", "R1", "shell centre", {0.0, 1.5, 3.0})
      .column("C", "1", "C/C(0)", {1.0, 0.4, std::nan("")})
      .scalar("L_0.25", "R1", "length", 2.25)
      .attribute("field", "psi");
  return t;
}

TEST_F(AnalysisFile, Hdf5IsSelfDescribing) {
  const fs::path file = dir_ / "analysis.h5";
  std::vector<Table> tables = {sample_table()};
  Table top("psi");
  top.scalar("C0", "1", "variance", 0.96);
  tables.push_back(top);
  write_hdf5(file, tables, {{"granmd_version", "0.1.0"}});
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary left behind

  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(read_doubles(f, "/psi/correlation/r"), (std::vector<double>{0.0, 1.5, 3.0}));
  const auto c = read_doubles(f, "/psi/correlation/C");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_TRUE(std::isnan(c[2]));
  EXPECT_EQ(read_doubles(f, "/psi/correlation/L_0.25"), (std::vector<double>{2.25}));
  EXPECT_EQ(read_doubles(f, "/psi/C0"), (std::vector<double>{0.96}));
  hid_t d = H5Dopen2(f, "/psi/correlation/r", H5P_DEFAULT);
  EXPECT_EQ(read_string_attr(d, "units"), "R1");
  EXPECT_EQ(read_string_attr(d, "definition"), "shell centre");
  H5Dclose(d);
  hid_t g = H5Gopen2(f, "/psi/correlation", H5P_DEFAULT);
  EXPECT_EQ(read_string_attr(g, "field"), "psi");
  EXPECT_EQ(read_string_attr(g, "definition"), "a test table");
  H5Gclose(g);
  hid_t root = H5Gopen2(f, "/", H5P_DEFAULT);
  EXPECT_EQ(read_string_attr(root, "granmd_analysis_format"), "1");
  EXPECT_EQ(read_string_attr(root, "granmd_version"), "0.1.0");
  H5Gclose(root);
  H5Fclose(f);
}

TEST_F(AnalysisFile, Hdf5RejectsBadTablesAndPaths) {
  Table dup("a");
  dup.column("x", "1", "", {1.0}).scalar("x", "1", "", 2.0);
  expect_input_error([&] { write_hdf5(dir_ / "a.h5", std::vector<Table>{dup}); }, {"duplicate name 'x'"});
  Table slash("a");
  slash.column("x/y", "1", "", {1.0});
  expect_input_error([&] { write_hdf5(dir_ / "a.h5", std::vector<Table>{slash}); }, {"contains '/'"});
  expect_input_error([&] { write_hdf5(dir_ / "a.h5", std::vector<Table>{Table("a//b")}); }, {"empty path component"});
  const std::vector<Table> twice = {sample_table(), sample_table()};
  expect_input_error([&] { write_hdf5(dir_ / "a.h5", twice); }, {"written twice"});
  // A directory that cannot be written is an I/O failure (exit 1), not bad input (exit 2).
  try {
    write_hdf5(dir_ / "missing" / "a.h5", twice);
    ADD_FAILURE() << "expected an I/O error";
  } catch (const InputError& e) {
    ADD_FAILURE() << "an I/O failure reported as bad input: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create"), std::string::npos) << e.what();
  }
  EXPECT_EQ(files_in_dir(), 0u);  // failed writes leave nothing
}

TEST_F(AnalysisFile, CsvHasCommentedMetadataAndRows) {
  const fs::path file = dir_ / "c.csv";
  write_csv(file, sample_table());
  const std::string s = read(file);
  EXPECT_NE(s.find("# granmd analysis table: psi/correlation\n"), std::string::npos);
  EXPECT_NE(s.find("# field: psi\n"), std::string::npos);
  EXPECT_NE(s.find("# scalar L_0.25 = 2.25 [R1]: length\n"), std::string::npos);
  EXPECT_NE(s.find("# column r [R1]: shell centre\n"), std::string::npos);
  EXPECT_NE(s.find("\nr,C\n0,1\n1.5,0.4\n3,nan\n"), std::string::npos);
  Table bad("t");
  bad.column("a", "1", "", {1.0, 2.0}).column("b", "1", "", {1.0});
  expect_input_error([&] { write_csv(dir_ / "bad.csv", bad); }, {"column 'b'", "1 rows"});
  EXPECT_EQ(files_in_dir(), 1u);
}

TEST_F(AnalysisFile, JsonFileIsValidKeepsKeyOrderAndWritesNaNAsNull) {
  Json j = Json::object();
  j["name"] = "psi \"field\"\n";
  j["L"] = 0.1;
  j["M"] = 128;
  j["ok"] = true;
  j["missing"] = std::nan("");
  j["curve"] = std::vector<double>{1.0, 0.5};
  j["nested"]["runs"] = std::size_t{10};
  const fs::path file = dir_ / "summary.json";
  write_json(file, j);
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary left
  const Json back = Json::parse(read(file));
  std::vector<std::string> keys;
  for (auto it = back.begin(); it != back.end(); ++it) keys.push_back(it.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"name", "L", "M", "ok", "missing", "curve", "nested"}));
  EXPECT_EQ(back.at("name").get<std::string>(), "psi \"field\"\n");
  EXPECT_EQ(back.at("L").get<double>(), 0.1);  // shortest form reads back exactly
  EXPECT_TRUE(back.at("M").is_number_integer());
  EXPECT_TRUE(back.at("missing").is_null());
  EXPECT_EQ(back.at("nested").at("runs").get<int>(), 10);
}

}  // namespace
}  // namespace granmd::analysis
