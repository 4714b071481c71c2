#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <hdf5.h>
#include "../common/file_size_limit.hpp"

#include "granmd/analysis/analysis_file.hpp"
#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/io/hdf5_handle.hpp"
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
    return static_cast<std::size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }
  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

// A scalar string attribute as granmd writes it: fixed-length, NUL-padded UTF-8.
std::string read_string_attr(hid_t obj, const char* name) {
  hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  hid_t t = H5Aget_type(a);
  EXPECT_EQ(H5Tis_variable_str(t), 0) << name;
  EXPECT_EQ(H5Tget_strpad(t), H5T_STR_NULLPAD) << name;
  EXPECT_EQ(H5Tget_cset(t), H5T_CSET_UTF8) << name;
  std::string s(H5Tget_size(t), '\0');
  H5Aread(a, t, s.data());
  s.resize(std::strlen(s.c_str()));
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
  expect_input_error([&] { write_hdf5(dir_ / "a.h5", std::vector<Table>{dup}); },
                     {"duplicate name 'x'"});
  Table slash("a");
  slash.column("x/y", "1", "", {1.0});
  expect_input_error([&] { write_hdf5(dir_ / "a.h5", std::vector<Table>{slash}); },
                     {"contains '/'"});
  expect_input_error([&] { write_hdf5(dir_ / "a.h5", std::vector<Table>{Table("a//b")}); },
                     {"empty path component"});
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

TEST_F(AnalysisFile, Hdf5RefusesNamesThatCollideAcrossTablesNamingTheTable) {
  Table column("a");
  column.column("b", "1", "", {1.0});
  Table below("a/b/c");
  below.scalar("x", "1", "", 1.0);
  expect_input_error(
      [&] {
        write_hdf5(dir_ / "a.h5", std::vector<Table>{column, below});
      },
      {"a.h5", "table 'a/b/c'", "group 'a/b'"});
  Table group("a/b");
  group.scalar("x", "1", "", 1.0);
  expect_input_error(
      [&] {
        write_hdf5(dir_ / "a.h5", std::vector<Table>{group, column});
      },
      {"a.h5", "'a/b' is written twice"});
  Table first("t"), second("t");
  first.attribute("field", "psi");
  second.attribute("field", "u");
  expect_input_error(
      [&] {
        write_hdf5(dir_ / "a.h5", std::vector<Table>{first, second});
      },
      {"a.h5", "attribute 'field' of table 't' is written twice"});
  Table defined("d", "a definition");
  defined.attribute("definition", "again");
  expect_input_error([&] { write_hdf5(dir_ / "a.h5", std::vector<Table>{defined}); },
                     {"attribute 'definition' of table 'd'"});
  expect_input_error(
      [&] {
        write_hdf5(dir_ / "a.h5", std::vector<Table>{}, {{"granmd_analysis_format", "2"}});
      },
      {"file attribute 'granmd_analysis_format' is written twice"});
  // Two tables may share a group when their names do not collide.
  Table more("t");
  more.scalar("y", "1", "", 2.0);
  write_hdf5(dir_ / "a.h5", std::vector<Table>{first, more});
  const AnalysisFileContent back = read_hdf5(dir_ / "a.h5");
  EXPECT_EQ(back.scalar("t", "y"), 2.0);
  EXPECT_EQ(files_in_dir(), 1u);
}

// What write_hdf5 wrote before issue 12, through the C API: the same layout with
// variable-length UTF-8 string attributes. Those files stay readable.
void write_old_format(const fs::path& file) {
  const hid_t f = H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t vlen = H5Tcopy(H5T_C_S1);
  H5Tset_size(vlen, H5T_VARIABLE);
  H5Tset_cset(vlen, H5T_CSET_UTF8);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  auto attr = [&](hid_t obj, const char* key, const char* value) {
    const hid_t a = H5Acreate2(obj, key, vlen, scalar, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(a, 0) << key;
    EXPECT_GE(H5Awrite(a, vlen, &value), 0) << key;
    H5Aclose(a);
  };
  attr(f, "granmd_analysis_format", "1");
  attr(f, "step", "100000");
  const hid_t psi = H5Gcreate2(f, "psi", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t g = H5Gcreate2(psi, "correlation", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const double r[3] = {0.0, 1.5, 3.0};
  const hsize_t n = 3;
  const hid_t line = H5Screate_simple(1, &n, nullptr);
  const hid_t ds = H5Dcreate2(g, "r", H5T_IEEE_F64LE, line, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r);
  attr(ds, "units", "R1");
  attr(ds, "definition", "shell centre");
  H5Dclose(ds);
  const double length = 2.25;
  const hid_t s =
      H5Dcreate2(g, "L_0.25", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(s, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &length);
  attr(s, "units", "R1");
  attr(s, "definition", "length \u2013 where C = 1/4");
  H5Dclose(s);
  attr(g, "definition", "a test table");
  attr(g, "field", "psi");
  H5Sclose(line);
  H5Gclose(g);
  H5Gclose(psi);
  H5Sclose(scalar);
  H5Tclose(vlen);
  H5Fclose(f);
}

TEST_F(AnalysisFile, Hdf5OfTheVariableLengthStringWriterReadsBack) {
  const fs::path file = dir_ / "old.h5";
  write_old_format(file);
  for (bool descriptions : {true, false}) {
    const AnalysisFileContent c = read_hdf5(file, descriptions);
    EXPECT_EQ(c.attributes, (Attributes{{"granmd_analysis_format", "1"}, {"step", "100000"}}));
    ASSERT_EQ(c.tables.size(), 1u);
    const Table& t = c.table("psi/correlation");
    EXPECT_EQ(t.definition, "a test table");
    EXPECT_EQ(t.attributes, (Attributes{{"field", "psi"}}));
    const Column* r = t.find_column("r");
    ASSERT_NE(r, nullptr);
    EXPECT_EQ(r->values, (std::vector<double>{0.0, 1.5, 3.0}));
    EXPECT_EQ(r->units, descriptions ? "R1" : "");
    EXPECT_EQ(r->definition, descriptions ? "shell centre" : "");
    const Scalar* l = t.find_scalar("L_0.25");
    ASSERT_NE(l, nullptr);
    EXPECT_EQ(l->value, 2.25);
    EXPECT_EQ(l->definition, descriptions ? "length \u2013 where C = 1/4" : "");
  }
}

TEST_F(AnalysisFile, Hdf5RoundTripIsIdenticalWithAndWithoutDescriptions) {
  const fs::path file = dir_ / "x.h5";
  Table top("psi");
  top.scalar("C0", "1", "variance", 0.96);
  Table empty("psi/nothing/here");  // only a group on the way: no table read back
  write_hdf5(file, std::vector<Table>{sample_table(), top, empty}, {{"kind", "run"}});
  const AnalysisFileContent full = read_hdf5(file), fast = read_hdf5(file, false);
  for (const AnalysisFileContent* c : {&full, &fast}) {
    EXPECT_EQ(c->attributes, (Attributes{{"granmd_analysis_format", "1"}, {"kind", "run"}}));
    ASSERT_EQ(c->tables.size(), 2u);
    EXPECT_EQ(c->tables[0].name, "psi");  // depth first, a group before the groups in it
    EXPECT_EQ(c->tables[1].name, "psi/correlation");
    EXPECT_EQ(c->scalar("psi", "C0"), 0.96);
    const auto& col = c->column("psi/correlation", "C");
    ASSERT_EQ(col.size(), 3u);
    EXPECT_TRUE(std::isnan(col[2]));
  }
  EXPECT_EQ(full.table("psi/correlation").find_column("r")->definition, "shell centre");
  EXPECT_EQ(fast.table("psi/correlation").find_column("r")->definition, "");
  EXPECT_EQ(full.table("psi/correlation").definition, "a test table");
  EXPECT_EQ(fast.table("psi/correlation").definition, "a test table");
}

TEST_F(AnalysisFile, Hdf5OtherThanFloatScalarsAndColumnsIsRefusedNamingTheDataset) {
  const fs::path ints = dir_ / "ints.h5";
  h5::Handle f = h5::create_file(ints);
  h5::write_dataset<std::int64_t>(f.get(), "t/n", std::vector<std::int64_t>{1, 2});
  h5::close_file(f);
  expect_input_error([&] { (void)read_hdf5(ints, false); }, {"ints.h5", "'t/n'", "floating"});
  const fs::path matrix = dir_ / "matrix.h5";
  f = h5::create_file(matrix);
  const std::vector<double> values(4, 1.0);
  h5::write_dataset<double>(f.get(), "t/m", std::span<const double>(values), h5::Dims{2, 2});
  h5::close_file(f);
  expect_input_error([&] { (void)read_hdf5(matrix); }, {"matrix.h5", "'t/m'", "rank 2"});
}

using granmd::testing::FileSizeLimit;

TEST_F(AnalysisFile, Hdf5OnAFullDiskFailsNamingTheFileAndKeepsTheOldOne) {
  const fs::path file = dir_ / "analysis.h5";
  write_hdf5(file, std::vector<Table>{sample_table()});
  const std::string before = read(file);
  // Small values stay in HDF5's buffers until a dataset or the file is closed: a close fails.
  Table big("big");
  for (int i = 0; i < 40; ++i)
    big.column(std::string("c").append(std::to_string(i)), "1", std::string(200, 'd'), {1.0, 2.0});
  try {
    const FileSizeLimit limit(4096);
    write_hdf5(file, std::vector<Table>{big});
    ADD_FAILURE() << "expected a write failure";
  } catch (const InputError& e) {
    ADD_FAILURE() << "a write failure reported as bad input: " << e.what();
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  }
  EXPECT_EQ(read(file), before);
  EXPECT_EQ(files_in_dir(), 1u);  // no temporary left
}

TEST_F(AnalysisFile, CsvIsPlainAndItsSidecarDescribesIt) {
  const fs::path file = dir_ / "c.csv";
  write_csv(file, sample_table());
  // nothing but the header row and the rows: numpy.genfromtxt(names=True) and pandas read it
  EXPECT_EQ(read(file), "r,C\n0,1\n1.5,0.4\n3,nan\n");
  const auto meta = nlohmann::json::parse(read(csv_metadata_path(file)));
  EXPECT_EQ(meta.at("table"), "psi/correlation");
  EXPECT_EQ(meta.at("csv"), "c.csv");
  EXPECT_EQ(meta.at("definition"), "a test table");
  EXPECT_EQ(meta.at("attributes").at("field"), "psi");
  ASSERT_FALSE(meta.at("scalars").empty());
  const auto& l = meta.at("scalars").at(0);
  EXPECT_EQ(l.at("name"), "L_0.25");
  EXPECT_EQ(l.at("value"), 2.25);
  EXPECT_EQ(l.at("units"), "R1");
  EXPECT_EQ(l.at("definition"), "length");
  ASSERT_EQ(meta.at("columns").size(), 2u);
  EXPECT_EQ(meta.at("columns").at(0).at("name"), "r");
  EXPECT_EQ(meta.at("columns").at(0).at("units"), "R1");
  EXPECT_EQ(meta.at("columns").at(0).at("definition"), "shell centre");
  Table bad("t");
  bad.column("a", "1", "", {1.0, 2.0}).column("b", "1", "", {1.0});
  expect_input_error([&] { write_csv(dir_ / "bad.csv", bad); }, {"column 'b'", "1 rows"});
  EXPECT_EQ(files_in_dir(), 2u);  // c.csv and its sidecar; nothing of the refused table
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
