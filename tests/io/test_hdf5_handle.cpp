// The HDF5 layer as the analysis files use it: groups made on the way, 0-D and 1-D datasets,
// string attributes in the one encoding granmd writes (fixed-length, NUL-padded UTF-8) and in
// every encoding other writers use (variable-length, space- or NUL-terminated), the depth-first
// walk in name order, and failures (a missing directory, a disk that fills up while a dataset or
// the file is closed) that name the file.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <sys/resource.h>
#include "../common/file_size_limit.hpp"

#include <cmath>
#include <csignal>
#include <limits>

#include "granmd/io/hdf5_handle.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

using Hdf5HandleTest = IoTest;

using granmd::testing::FileSizeLimit;

// Expects a write failure (std::runtime_error, not InputError: exit code 1, not 2) whose message
// holds every one of `parts`.
void expect_write_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no exception was thrown";
  } catch (const InputError& e) {
    ADD_FAILURE() << "a write failure reported as bad input: " << e.what();
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    for (const auto& p : parts)
      EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
  }
}

// What one walk met, in order, with the values and string attributes of every object.
std::vector<std::string> walk_log(const h5::Reader& reader) {
  std::vector<std::string> log;
  auto attributes = [](const h5::StringAttributes& a) {
    std::string s;
    for (const auto& [k, v] : a) s += " @" + k + "=" + v;
    return s;
  };
  reader.walk(
      [&](const h5::Group& g) {
        log.push_back("group '" + g.path + "'" + attributes(reader.string_attributes(g)));
      },
      [&](const h5::Group& g, const h5::Dataset& d) {
        std::string entry = "dataset " + d.path + " in '" + g.path + "' rank " +
                            std::to_string(d.rank()) + (d.floating() ? " float" : " other");
        if (d.floating())
          for (double v : reader.read<double>(d)) entry.append(" ").append(std::to_string(v));
        log.push_back(entry + attributes(reader.string_attributes(d)));
      });
  return log;
}

TEST_F(Hdf5HandleTest, GroupsDatasetsAndStringAttributesRoundTrip) {
  const fs::path path = file("round.h5");
  h5::Handle f = h5::create_file(path);
  // Written out of name order; "b" is made as a parent first and opened again afterwards.
  h5::Handle deep = h5::open_or_create_group(f.get(), "b/deep/er");
  h5::write_dataset<double>(deep.get(), "x", std::vector<double>{1.5, -0.0, 2.0});
  h5::write_string_attribute(deep.get(), "x", "units", "R\u2081/\u03c4");  // UTF-8
  h5::write_string_attribute(deep.get(), ".", "definition", "");
  h5::close_object(deep);
  h5::Handle b = h5::open_or_create_group(f.get(), "b");
  h5::write_scalar<double>(b.get(), "s", 2.5);
  h5::write_string_attribute(b.get(), "s", "definition", "a scalar");
  h5::close_object(b);
  h5::Handle a = h5::open_or_create_group(f.get(), "a");
  h5::write_dataset<double>(a.get(), "empty", std::vector<double>{});
  h5::write_dataset<std::int64_t>(a.get(), "n", std::vector<std::int64_t>{1, 2});
  h5::close_object(a);
  h5::write_string_attribute(f.get(), ".", "format", "1");
  h5::write_attribute<int>(f.get(), ".", "version", 3);  // not a string: not listed
  h5::write_string_attribute(f.get(), ".", "list", std::vector<std::string>{"p", "q"});  // 1-D
  h5::close_file(f);

  h5::Reader reader(path);
  EXPECT_EQ(walk_log(reader),
            (std::vector<std::string>{
                "group '' @format=1",
                "group 'a'",
                "dataset a/empty in 'a' rank 1 float",
                "dataset a/n in 'a' rank 1 other",
                "group 'b'",
                "dataset b/s in 'b' rank 0 float 2.500000 @definition=a scalar",
                "group 'b/deep'",
                "group 'b/deep/er' @definition=",
                "dataset b/deep/er/x in 'b/deep/er' rank 1 float 1.500000 -0.000000 2.000000 "
                "@units=R\u2081/\u03c4",
            }));
  reader.close();
}

TEST_F(Hdf5HandleTest, StringsAreWrittenFixedLengthNulPaddedUtf8) {
  const fs::path path = file("strings.h5");
  h5::Handle f = h5::create_file(path);
  h5::write_string_attribute(f.get(), ".", "units", "tau");
  h5::close_file(f);
  const hid_t file_id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file_id, 0);
  const hid_t attribute = H5Aopen(file_id, "units", H5P_DEFAULT);
  const hid_t type = H5Aget_type(attribute);
  EXPECT_EQ(H5Tget_class(type), H5T_STRING);
  EXPECT_EQ(H5Tis_variable_str(type), 0);
  EXPECT_EQ(H5Tget_size(type), 3u);
  EXPECT_EQ(H5Tget_strpad(type), H5T_STR_NULLPAD);
  EXPECT_EQ(H5Tget_cset(type), H5T_CSET_UTF8);
  H5Tclose(type);
  H5Aclose(attribute);
  H5Fclose(file_id);
}

// A scalar string attribute written through the C API with the given type.
void raw_string_attribute(hid_t object, const char* name, hid_t type, const void* data) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attribute = H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(attribute, 0) << name;
  EXPECT_GE(H5Awrite(attribute, type, data), 0) << name;
  H5Aclose(attribute);
  H5Sclose(space);
}

hid_t fixed_string_type(std::size_t size, H5T_str_t pad, H5T_cset_t cset) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, size);
  H5Tset_strpad(type, pad);
  H5Tset_cset(type, cset);
  return type;
}

TEST_F(Hdf5HandleTest, StringAttributesOfOtherEncodingsReadBack) {
  // Variable-length UTF-8 is what write_hdf5 wrote before issue 12 (and h5py's default);
  // fixed-length strings come NUL-terminated, NUL-padded (a cell filled to the last byte has no
  // NUL) or space-padded (Fortran).
  const fs::path path = file("foreign.h5");
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t g = H5Gcreate2(f, "g", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hid_t vlen = H5Tcopy(H5T_C_S1);
  H5Tset_size(vlen, H5T_VARIABLE);
  H5Tset_cset(vlen, H5T_CSET_UTF8);
  const char* old_value = "friends-of-friends \u2013 periodic";
  raw_string_attribute(g, "a_vlen", vlen, &old_value);
  const char* empty = "";
  raw_string_attribute(g, "b_vlen_empty", vlen, &empty);
  const hid_t nullterm = fixed_string_type(8, H5T_STR_NULLTERM, H5T_CSET_ASCII);
  const char nullterm_cell[8] = {'a', 'b', 'c', '\0', 'x', 'x', 'x', '\0'};
  raw_string_attribute(g, "c_nullterm", nullterm, nullterm_cell);
  const hid_t full = fixed_string_type(6, H5T_STR_NULLPAD, H5T_CSET_UTF8);
  raw_string_attribute(g, "d_full", full, "abcdef");
  const hid_t spaces = fixed_string_type(6, H5T_STR_SPACEPAD, H5T_CSET_ASCII);
  raw_string_attribute(g, "e_spacepad", spaces, "ab    ");
  const double number = 1.0;
  raw_string_attribute(g, "f_number", H5T_NATIVE_DOUBLE, &number);
  for (hid_t t : {vlen, nullterm, full, spaces}) H5Tclose(t);
  H5Gclose(g);
  H5Fclose(f);

  h5::Reader reader(path);
  std::vector<std::string> log;
  reader.walk(
      [&](const h5::Group& group) {
        for (const auto& [k, v] : reader.string_attributes(group)) log.push_back(k + "=" + v);
      },
      [](const h5::Group&, const h5::Dataset&) {});
  EXPECT_EQ(log, (std::vector<std::string>{"a_vlen=friends-of-friends \u2013 periodic",
                                           "b_vlen_empty=", "c_nullterm=abc", "d_full=abcdef",
                                           "e_spacepad=ab"}));
  EXPECT_EQ(reader.read_string_attribute("g", "a_vlen"),
            std::vector<std::string>{"friends-of-friends \u2013 periodic"});
  EXPECT_EQ(reader.read_string_attribute("g", "d_full"), std::vector<std::string>{"abcdef"});
  reader.close();
}

TEST_F(Hdf5HandleTest, AVisitorsExceptionStopsTheWalkAndLeavesTheReaderUsable) {
  const fs::path path = file("throw.h5");
  h5::Handle f = h5::create_file(path);
  h5::write_dataset<double>(f.get(), "g/x", std::vector<double>{1.0});
  h5::write_dataset<double>(f.get(), "g/y", std::vector<double>{2.0});
  h5::close_file(f);
  h5::Reader reader(path);
  std::vector<std::string> seen;
  expect_input_error(
      [&] {
        reader.walk([](const h5::Group&) {},
                    [&](const h5::Group&, const h5::Dataset& d) {
                      seen.push_back(d.path);
                      reader.fail("refused '" + d.path + "'");
                    });
      },
      {path.string(), "refused 'g/x'"});
  EXPECT_EQ(seen, std::vector<std::string>{"g/x"});  // the walk stops at the first exception
  // The reader is still usable after the exception crossed HDF5's iteration.
  EXPECT_TRUE(reader.has_dataset("g/y"));
  reader.close();
}

TEST_F(Hdf5HandleTest, AGroupInTheWayOfADatasetIsAWriteFailureNamingThePath) {
  const fs::path path = file("clash.h5");
  h5::Handle f = h5::create_file(path);
  h5::write_scalar<double>(f.get(), "a/b", 1.0);
  expect_write_error([&] { (void)h5::open_or_create_group(f.get(), "a/b"); },
                     {path.string(), "'a/b'"});
  expect_write_error([&] { (void)h5::open_or_create_group(f.get(), "a/b/c"); },
                     {path.string(), "'a/b/c'"});
  h5::Handle a = h5::open_or_create_group(f.get(), "a");
  // A dataset written through a group is named by its whole path.
  expect_write_error([&] { h5::write_scalar<double>(a.get(), "b", 2.0); },
                     {path.string(), "cannot create dataset 'a/b'"});
  h5::close_object(a);
  h5::close_file(f);
}

TEST_F(Hdf5HandleTest, AMissingDirectoryIsAWriteFailureNamingTheFile) {
  const fs::path path = file("missing") / "a.h5";
  expect_write_error([&] { (void)h5::create_file(path); }, {path.string(), "cannot create"});
  EXPECT_TRUE(listing().empty());
}

TEST_F(Hdf5HandleTest, AFullDiskWhenADatasetIsClosedNamesTheFileAndTheDataset) {
  // HDF5 keeps a small dataset's values in its sieve buffer and writes them when the dataset is
  // closed: that close is where the disk is found full.
  const fs::path path = file("full.h5");
  h5::Handle f = h5::create_file(path);
  {
    const FileSizeLimit limit(fs::file_size(path));
    h5::Handle g = h5::open_or_create_group(f.get(), "psi/correlation");
    expect_write_error(
        [&] { h5::write_dataset<double>(g.get(), "r", std::vector<double>(10, 1.0)); },
        {path.string(), "'psi/correlation/r'", "File too large"});
  }
  f.reset();  // the file is damaged; nothing more to check in it
}

TEST_F(Hdf5HandleTest, AFullDiskWhenTheFileIsClosedNamesTheFile) {
  // Groups and attributes live in HDF5's metadata cache until the file is closed.
  const fs::path path = file("full.h5");
  h5::Handle f = h5::create_file(path);
  h5::create_group(f.get(), "g");
  h5::write_string_attribute(f.get(), "g", "definition", std::string(600, 'x'));
  const FileSizeLimit limit(fs::file_size(path));
  expect_write_error([&] { h5::close_file(f); }, {path.string(), "File too large"});
}

TEST_F(Hdf5HandleTest, ReadFailuresNameTheFile) {
  expect_input_error([&] { h5::Reader reader(file("nope.h5")); }, {"nope.h5", "file not found"});
  expect_input_error([&] { h5::Reader reader(dir_); }, {dir_.string(), "directory"});
  write_bytes(file("text.h5"), "not HDF5");
  expect_input_error([&] { h5::Reader reader(file("text.h5")); }, {"text.h5", "not an HDF5 file"});
}

}  // namespace
}  // namespace granmd::test
