// The GSD file layer (io/gsd_file.hpp): what GsdFileWriter writes, GsdFileReader reads back
// (chunks of every type, names and frames enough to outgrow both blocks), the file's structure as
// the specification lays it out, python3-gsd reading it, a kill in the middle of a frame, and
// the reader's errors.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "granmd/io/gsd_file.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

using gsd::GsdFileReader;
using gsd::GsdFileWriter;

class GsdFile : public IoTest {};

const gsd::Schema kTestSchema{"test-schema", 3, 7};

TEST_F(GsdFile, ChunksOfEveryTypeRoundTrip) {
  const auto path = file("types.gsd");
  const std::vector<std::uint8_t> u8{0, 255, 7};
  const std::vector<std::uint16_t> u16{1, 65535};
  const std::vector<std::uint32_t> u32{4000000000u};
  const std::vector<std::uint64_t> u64{0xFFFFFFFFFFFFFFFFull, 1};
  const std::vector<std::int8_t> i8{-128, 127};
  const std::vector<std::int16_t> i16{-32768, 5};
  const std::vector<std::int32_t> i32{-7, 1, 2, 3, 4, 5};  // 3 x 2
  const std::vector<std::int64_t> i64{-(1ll << 62)};
  const std::vector<float> f32{1.5f, -0.0f, 3.4e38f};
  const std::vector<double> f64{0.1, -1e-300, 2.0 / 3.0};
  {
    GsdFileWriter w(path, "granmd-test", kTestSchema);
    w.write_chunk<std::uint8_t>("u8", u8, 3, 1);
    w.write_chunk<std::uint16_t>("u16", u16, 1, 2);
    w.write_chunk<std::uint32_t>("u32", u32, 1, 1);
    w.write_chunk<std::uint64_t>("u64", u64, 2, 1);
    w.write_chunk<std::int8_t>("i8", i8, 2, 1);
    w.write_chunk<std::int16_t>("i16", i16, 2, 1);
    w.write_chunk<std::int32_t>("i32", i32, 3, 2);
    w.write_chunk<std::int64_t>("i64", i64, 1, 1);
    w.write_chunk<float>("f32", f32, 3, 1);
    w.write_chunk<double>("f64", f64, 1, 3);
    w.end_frame();
    EXPECT_EQ(w.frames(), 1u);
    w.close();
  }
  const GsdFileReader r(path);
  EXPECT_EQ(r.frames(), 1u);
  EXPECT_EQ(r.application(), "granmd-test");
  EXPECT_EQ(r.schema().name, "test-schema");
  EXPECT_EQ(r.schema().major, 3);
  EXPECT_EQ(r.schema().minor, 7);
  EXPECT_EQ(r.version_major(), 2);
  const auto chunk = [&](const char* name) {
    const auto c = r.find(0, name);
    EXPECT_TRUE(c.has_value()) << name;
    return c.value_or(gsd::ChunkInfo{});
  };
  EXPECT_EQ(r.read<std::uint8_t>(chunk("u8")), u8);
  EXPECT_EQ(r.read<std::uint16_t>(chunk("u16")), u16);
  EXPECT_EQ(r.read<std::uint32_t>(chunk("u32")), u32);
  EXPECT_EQ(r.read<std::uint64_t>(chunk("u64")), u64);
  EXPECT_EQ(r.read<std::int8_t>(chunk("i8")), i8);
  EXPECT_EQ(r.read<std::int16_t>(chunk("i16")), i16);
  EXPECT_EQ(r.read<std::int32_t>(chunk("i32")), i32);
  EXPECT_EQ(r.read<std::int64_t>(chunk("i64")), i64);
  const std::vector<float> f = r.read<float>(chunk("f32"));
  ASSERT_EQ(f.size(), 3u);
  EXPECT_EQ(std::memcmp(f.data(), f32.data(), sizeof(float) * 3), 0);  // -0.0 kept
  expect_same_bits(r.read<double>(chunk("f64")), f64, "f64");
  const gsd::ChunkInfo c = chunk("i32");
  EXPECT_EQ(c.n, 3u);
  EXPECT_EQ(c.m, 2u);
  EXPECT_EQ(c.type, static_cast<std::uint8_t>(gsd::Type::int32));
  EXPECT_EQ(r.read_real(chunk("f32")),
            (std::vector<double>{1.5, -0.0, static_cast<double>(3.4e38f)}));
  // A read as another type names the chunk, its type and the expected one.
  expect_input_error([&] { (void)r.read<double>(chunk("f32")); },
                     {path.string(), "chunk 'f32' of frame 0", "float32", "float64"});
  expect_input_error([&] { (void)r.read_real(chunk("i32")); }, {"chunk 'i32'", "int32"});
  EXPECT_FALSE(r.find(0, "absent").has_value());
  EXPECT_FALSE(r.find(1, "u8").has_value());
}

// 300 frames of chunks (more than the first index block holds) with names that appear late and
// are long (more than the first namelist block holds): every chunk reads back, frame by frame.
TEST_F(GsdFile, ManyFramesAndNamesOutgrowBothBlocks) {
  const auto path = file("many.gsd");
  constexpr int kFrames = 300;
  const auto long_name = [](int k) {
    return fmt::format("log/a/rather/long/name/of/quantity/{:03d}", k);
  };
  {
    GsdFileWriter w(path, "granmd-test", kTestSchema);
    for (int f = 0; f < kFrames; ++f) {
      const std::vector<double> value{static_cast<double>(f), f * 0.5};
      w.write_chunk<double>("value", value, 2, 1);
      const std::uint64_t step = 1000u * static_cast<std::uint64_t>(f);
      w.write_chunk<std::uint64_t>("step", std::span(&step, 1), 1, 1);
      if (f % 10 == 0) {  // a new name every 10 frames: 30 names of ~40 bytes > 1024 bytes
        const std::int32_t k = f / 10;
        w.write_chunk<std::int32_t>(long_name(k), std::span(&k, 1), 1, 1);
      }
      w.end_frame();
    }
    w.close();
  }
  const GsdFileReader r(path);
  ASSERT_EQ(r.frames(), static_cast<std::uint64_t>(kFrames));
  EXPECT_EQ(r.names().size(), 2u + kFrames / 10);
  for (int f = 0; f < kFrames; ++f) {
    EXPECT_EQ(r.read<double>(*r.find(f, "value")), (std::vector<double>{double(f), f * 0.5})) << f;
    EXPECT_EQ(r.read<std::uint64_t>(*r.find(f, "step")).front(), 1000u * f) << f;
    const auto named = r.find(f, long_name(f / 10));
    EXPECT_EQ(named.has_value(), f % 10 == 0) << f;
    if (named) { EXPECT_EQ(r.read<std::int32_t>(*named).front(), f / 10); }
  }
}

// The bytes on disk as the specification has them: magic, version 2.0, index entries of 32
// bytes sorted by frame and then name id, NUL-separated names.
TEST_F(GsdFile, OnDiskLayoutFollowsTheSpecification) {
  const auto path = file("layout.gsd");
  {
    GsdFileWriter w(path, "app", {"hoomd", 1, 4});
    const std::uint32_t one = 1;
    w.write_chunk<std::uint32_t>("b", std::span(&one, 1), 1, 1);
    w.write_chunk<std::uint32_t>("a", std::span(&one, 1), 1, 1);  // id 1, written after id 0
    w.end_frame();
    w.write_chunk<std::uint32_t>("a", std::span(&one, 1), 1, 1);
    w.write_chunk<std::uint32_t>("b", std::span(&one, 1), 1, 1);
    w.end_frame();
    w.close();
  }
  const std::string bytes = read_text(path);
  ASSERT_GE(bytes.size(), 256u);
  const auto u64 = [&](std::size_t at) {
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + at, 8);
    return v;
  };
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  EXPECT_EQ(u64(0), 0x65DF65DF65DF65DFull);
  EXPECT_EQ(u32(40), (1u << 16) | 4u);  // schema version 1.4
  EXPECT_EQ(u32(44), 2u << 16);         // file layer 2.0
  EXPECT_EQ(std::string(bytes.data() + 48), "app");
  EXPECT_EQ(std::string(bytes.data() + 112), "hoomd");
  const std::uint64_t index = u64(8), namelist = u64(24);
  EXPECT_EQ(std::string(bytes.data() + namelist, 4), std::string("b\0a\0", 4));
  // (frame, id) of the four entries: (0,0) (0,1) (1,0) (1,1), then an empty entry.
  const std::vector<std::pair<std::uint64_t, std::uint16_t>> expected{
      {0, 0}, {0, 1}, {1, 0}, {1, 1}};
  for (std::size_t e = 0; e < expected.size(); ++e) {
    const std::size_t at = index + 32 * e;
    std::uint16_t id;
    std::memcpy(&id, bytes.data() + at + 28, 2);
    EXPECT_EQ(u64(at), expected[e].first) << e;
    EXPECT_EQ(id, expected[e].second) << e;
    EXPECT_EQ(u64(at + 8), 1u);                      // N
    EXPECT_EQ(u32(at + 24), 1u);                     // M
    EXPECT_EQ(static_cast<int>(bytes[at + 30]), 3);  // uint32
    EXPECT_EQ(static_cast<int>(bytes[at + 31]), 0);  // flags
  }
  EXPECT_EQ(u64(index + 32 * 4 + 16), 0u) << "the list ends with a zero location";
}

// gsd's own readers (the C file layer behind gsd.fl, and the pure-Python gsd.pygsd) read the file
// with the same chunks, frames and values, after both the index and the namelist have moved to
// larger blocks at the end of the file.
TEST_F(GsdFile, Python3GsdReadsTheFileLayer) {
  const auto path = file("py.gsd");
  {
    GsdFileWriter w(path, "granmd-test", kTestSchema);
    for (int f = 0; f < 200; ++f) {  // 400 entries: the index has moved to the end of the file
      const std::vector<float> xy{float(f), -float(f), 0.25f, 0.5f};
      w.write_chunk<float>("xy", xy, 2, 2);
      const std::int64_t tag = -f;
      w.write_chunk<std::int64_t>(
          fmt::format("tag/with/a/name/long/enough/to/fill/the/list/{}", f % 30),
          std::span(&tag, 1), 1, 1);
      w.end_frame();
    }
    w.close();
  }
  const char* script = R"PY(
import sys, numpy as np, gsd.fl, gsd.pygsd
path = sys.argv[1]
tag = 'tag/with/a/name/long/enough/to/fill/the/list/%d'
with gsd.fl.open(name=path, mode='rb') as f:
    assert f.nframes == 200, f.nframes
    assert f.schema == 'test-schema' and tuple(f.schema_version) == (3, 7), (f.schema, f.schema_version)
    assert f.application == 'granmd-test'
    for i in (0, 1, 117, 199):
        xy = f.read_chunk(frame=i, name='xy')
        assert xy.dtype == np.float32 and xy.shape == (2, 2), (xy.dtype, xy.shape)
        assert (xy == np.array([[i, -i], [0.25, 0.5]], dtype=np.float32)).all(), xy
        assert f.chunk_exists(frame=i, name=tag % (i % 30))
        assert not f.chunk_exists(frame=i, name=tag % ((i + 1) % 30))
        assert f.read_chunk(frame=i, name=tag % (i % 30))[0] == -i
    assert sorted(f.find_matching_chunk_names('tag/')) == sorted(tag % k for k in range(30))
with open(path, 'rb') as fh:
    g = gsd.pygsd.GSDFile(fh)
    assert g.nframes == 200
    assert (g.read_chunk(frame=57, name='xy')[0] == [57, -57]).all()
print("ok")
)PY";
  const PythonResult r = run_python(dir_, script, {path.string()});
  EXPECT_PYTHON_OK(r);
}

// A copy of the file taken in the middle of a frame (its data written, its index entries not
// yet) reads as the frames before it; so does one taken just after end_frame, with one more.
TEST_F(GsdFile, AKillInsideAFrameLeavesTheEndedFrames) {
  const auto path = file("growing.gsd");
  GsdFileWriter w(path, "granmd-test", kTestSchema);
  for (int f = 0; f < 3; ++f) {
    const std::vector<double> v(100, f);
    w.write_chunk<double>("v", v, 100, 1);
    w.end_frame();
  }
  const std::vector<double> big(5000, 9.0);
  w.write_chunk<double>("v", big, 5000, 1);
  w.write_chunk<double>("late/name", big, 5000, 1);  // a new name, not yet in the namelist
  fs::copy_file(path, file("mid.gsd"));
  w.end_frame();
  fs::copy_file(path, file("after.gsd"));
  {
    const GsdFileReader mid(file("mid.gsd"));
    EXPECT_EQ(mid.frames(), 3u);
    EXPECT_EQ(mid.read<double>(*mid.find(2, "v")), std::vector<double>(100, 2.0));
    EXPECT_FALSE(mid.find(3, "v").has_value());
  }
  const GsdFileReader after(file("after.gsd"));
  EXPECT_EQ(after.frames(), 4u);
  EXPECT_EQ(after.read<double>(*after.find(3, "late/name")), big);
  w.close();
}

TEST_F(GsdFile, ReaderErrorsNameTheFileAndWhatIsWrong) {
  expect_input_error([&] { GsdFileReader r(file("missing.gsd")); },
                     {"missing.gsd", "file not found"});
  write_bytes(file("short.gsd"), "GSD?");
  expect_input_error([&] { GsdFileReader r(file("short.gsd")); }, {"short.gsd", "not a GSD file"});
  write_bytes(file("text.gsd"), std::string(300, 'x'));
  expect_input_error([&] { GsdFileReader r(file("text.gsd")); }, {"text.gsd", "magic"});
  expect_input_error([&] { GsdFileReader r(dir_); }, {dir_.string(), "not a regular file"});

  // A good file, then damaged copies of it.
  const auto good = file("good.gsd");
  {
    GsdFileWriter w(good, "granmd-test", kTestSchema);
    const std::vector<double> v(1000, 1.0);
    w.write_chunk<double>("particles/position", v, 1000, 1);
    w.end_frame();
    w.close();
  }
  const std::string bytes = read_text(good);
  // Truncated: the chunk's data lies beyond the end.
  write_bytes(file("cut.gsd"), bytes.substr(0, bytes.size() - 100));
  expect_input_error(
      [&] { GsdFileReader r(file("cut.gsd")); },
      {"cut.gsd", "chunk 'particles/position' of frame 0", "beyond the end", "truncated"});
  // Version 1.0 of the file layer.
  std::string v1 = bytes;
  const std::uint32_t version1 = 1u << 16;
  std::memcpy(v1.data() + 44, &version1, 4);
  write_bytes(file("v1.gsd"), v1);
  expect_input_error([&] { GsdFileReader r(file("v1.gsd")); }, {"v1.gsd", "version 1.0", "2.x"});
  // An unknown type code in the index entry.
  std::string bad_type = bytes;
  std::uint64_t index_location;
  std::memcpy(&index_location, bytes.data() + 8, 8);
  bad_type[index_location + 30] = 42;
  write_bytes(file("type.gsd"), bad_type);
  expect_input_error([&] { GsdFileReader r(file("type.gsd")); },
                     {"type.gsd", "chunk 'particles/position' of frame 0", "unknown type code 42"});
  // An index entry of frame 2^40 in a file of one chunk: refused, not walked frame by frame.
  std::string far_frame = bytes;
  const std::uint64_t frame_2_40 = 1ull << 40;
  std::memcpy(far_frame.data() + index_location, &frame_2_40, 8);
  write_bytes(file("far_frame.gsd"), far_frame);
  expect_input_error([&] { GsdFileReader r(file("far_frame.gsd")); },
                     {"far_frame.gsd", "names frame 1099511627776", "only 1 chunk(s)"});
  // An index that points outside the file.
  std::string bad_index = bytes;
  const std::uint64_t far = 1ull << 40;
  std::memcpy(bad_index.data() + 8, &far, 8);
  write_bytes(file("index.gsd"), bad_index);
  expect_input_error([&] { GsdFileReader r(file("index.gsd")); },
                     {"index.gsd", "the index", "beyond the end"});
}

TEST_F(GsdFile, WriterMisuseIsRefused) {
  GsdFileWriter w(file("misuse.gsd"), "granmd-test", kTestSchema);
  const double x = 1;
  EXPECT_THROW(w.end_frame(), std::logic_error);  // a frame needs a chunk
  w.write_chunk<double>("x", std::span(&x, 1), 1, 1);
  EXPECT_THROW(w.write_chunk<double>("x", std::span(&x, 1), 1, 1), std::logic_error);
  EXPECT_THROW(w.write_chunk<double>("y", std::span(&x, 1), 2, 1), std::invalid_argument);
  EXPECT_THROW(w.write_chunk<double>("", std::span(&x, 1), 1, 1), std::invalid_argument);
  w.end_frame();
  w.close();
  EXPECT_THROW(w.write_chunk<double>("x", std::span(&x, 1), 1, 1), std::logic_error);
  EXPECT_THROW(GsdFileWriter(dir_ / "no" / "such" / "dir.gsd", "a", kTestSchema),
               std::system_error);
}

}  // namespace
}  // namespace granmd::test
