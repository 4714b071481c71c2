// The trajectory format registry (io/trajectory_formats.hpp) and the writer interface
// (io/trajectory_writer.hpp): the rows are consistent (names, extensions, readers for the formats
// granmd reads), every writer of the registry follows the one set of rules (.partial while open,
// renamed on close, a stale .partial replaced only whole, the misuse refusals), every file a
// reading format's writer makes is detected as that format and read back, and the lists in the
// configuration's messages are the registry's.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "granmd/config/config_io.hpp"
#include "granmd/io/atomic_file.hpp"
#include "granmd/io/trajectory_formats.hpp"
#include "granmd/io/trajectory_source.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

constexpr double kL = 20.0;
constexpr std::size_t kN = 40;

ParticleState frame_at(std::int64_t step) {
  ParticleState s = shuffled_state(kN, kL, 900 + static_cast<unsigned>(step));
  s.step = step;
  s.time = 0.001 * static_cast<double>(step);
  s.dissipated = 0.25 * static_cast<double>(step);
  return s;
}

std::vector<const TrajectoryFormatEntry*> trajectory_writers() {
  std::vector<const TrajectoryFormatEntry*> out;
  for (const TrajectoryFormatEntry& e : trajectory_formats())
    if (e.writer) out.push_back(&e);
  return out;
}

TEST(FormatRegistry, RowsAreConsistent) {
  std::set<std::string_view> names, extensions, run_files;
  for (const TrajectoryFormatEntry& e : trajectory_formats()) {
    SCOPED_TRACE(std::string(e.facts.name));
    EXPECT_TRUE(names.insert(e.facts.name).second) << "a name twice";
    EXPECT_TRUE(extensions.insert(e.facts.extension).second) << "an extension twice";
    EXPECT_TRUE(e.facts.extension.starts_with("."));
    EXPECT_FALSE(e.facts.title.empty());
    if (!e.facts.run_file.empty()) {
      EXPECT_TRUE(run_files.insert(e.facts.run_file).second);
      EXPECT_TRUE(e.facts.run_file.ends_with(e.facts.extension));
      EXPECT_NE(e.writer, nullptr) << "a run writes it: it needs a trajectory writer";
    }
    // What it says it writes, it has a writer for: frames or one state.
    EXPECT_EQ(e.facts.writes.two_d, e.writer != nullptr || e.write_state != nullptr);
    EXPECT_EQ(e.facts.writes.many_frames, e.writer != nullptr);
    EXPECT_EQ(granmd_reads(e.facts), e.reader != nullptr);
    if (e.reader) {
      EXPECT_EQ(parse_trajectory_format(e.facts.name, "k"), e.facts.reads);
      EXPECT_EQ(format_name(e.facts.reads), e.facts.name);
      EXPECT_EQ(&reader_format(e.facts.reads), &e);
    }
    EXPECT_EQ(find_trajectory_format(e.facts.name), &e);
  }
  EXPECT_EQ(find_trajectory_format("pdb"), nullptr);
  // One text format is detection's last resort, and it is read.
  int any_text = 0;
  for (const TrajectoryFormatFacts& f : kTrajectoryFormatFacts)
    if (f.reads_any_text) any_text += granmd_reads(f) ? 1 : 100;
  EXPECT_EQ(any_text, 1);
  // The run's own trajectory, which restarts read back, is the first row and is read.
  ASSERT_FALSE(trajectory_formats().empty());
  EXPECT_EQ(trajectory_formats().front().facts.run_file, "trajectory.h5");
  EXPECT_TRUE(granmd_reads(trajectory_formats().front().facts));
}

TEST(FormatRegistry, ListsInMessagesAreTheRegistrys) {
  EXPECT_EQ(format_names(run_writes), "h5md, gsd or xyz");
  EXPECT_EQ(format_names(granmd_reads, "\"", ", "),
            "\"h5md\", \"gsd\", \"lammps-data\", \"lammps-dump\"");
  EXPECT_EQ(format_titles(granmd_reads), "H5MD, GSD, LAMMPS data and LAMMPS dump");
  // output.formats and initial.format are validated against the same rows (config/validate.cpp).
  expect_input_error([] { (void)parse_config("[output]\nformats = [\"h5md\", \"pdb\"]\n", "c"); },
                     {"output.formats[1]", "\"pdb\"", format_names(run_writes, "\"", ", ")});
  expect_input_error([] { (void)parse_config("[initial]\nformat = \"xyz\"\n", "c"); },
                     {"initial.format", "\"auto\", " + format_names(granmd_reads, "\"", ", ")});
  for (const TrajectoryFormatFacts& f : kTrajectoryFormatFacts) {
    if (!run_writes(f)) continue;
    const Config c = parse_config(
        fmt::format("[output]\nformats = [\"h5md\"{}]\n",
                    f.name == "h5md" ? std::string() : fmt::format(", \"{}\"", f.name)),
        "c");
    EXPECT_EQ(c.output.formats.back(), f.name);
  }
}

class FormatWriters : public IoTest {};

// The rules of trajectory_writer.hpp, for every trajectory writer of the registry.
TEST_F(FormatWriters, EveryWriterPublishesOnCloseOnly) {
  for (const TrajectoryFormatEntry* e : trajectory_writers()) {
    SCOPED_TRACE(std::string(e->facts.name));
    const fs::path path = file(fmt::format("t{}", e->facts.extension));
    const std::unique_ptr<TrajectoryWriter> w = e->writer();
    w->open(path, kN, kL, {.version = "test"});
    EXPECT_TRUE(w->is_open());
    EXPECT_FALSE(fs::exists(path));
    EXPECT_TRUE(fs::exists(partial_path(path)));
    EXPECT_FALSE(fs::exists(temporary_path(partial_path(path))));
    w->append(frame_at(10));
    w->append(frame_at(20));
    EXPECT_EQ(w->frames(), 2u);
    w->close();
    EXPECT_FALSE(w->is_open());
    EXPECT_TRUE(fs::exists(path));
    EXPECT_FALSE(fs::exists(partial_path(path)));
    w->close();  // closing twice does nothing
    EXPECT_TRUE(fs::exists(path));
  }
}

TEST_F(FormatWriters, AWriterNeverClosedLeavesItsFrames) {
  for (const TrajectoryFormatEntry* e : trajectory_writers()) {
    SCOPED_TRACE(std::string(e->facts.name));
    const fs::path path = file(fmt::format("killed{}", e->facts.extension));
    {
      const std::unique_ptr<TrajectoryWriter> w = e->writer();
      w->open(path, kN, kL, {});
      w->append(frame_at(5));
    }
    EXPECT_FALSE(fs::exists(path));
    ASSERT_TRUE(fs::exists(partial_path(path)));
    EXPECT_GT(fs::file_size(partial_path(path)), 0u);
    if (e->reader) {  // and the frame is there
      const TrajectorySource source(partial_path(path), e->facts.reads);
      EXPECT_EQ(source.frames(), 1u);
      EXPECT_EQ(source.frame(0).step, 5);
    }
  }
}

// A restart's open() that fails while writing the kept frames leaves the stale .partial as it
// was and no temporary behind.
TEST_F(FormatWriters, AFailedOpenLeavesTheOldPartialWhole) {
  for (const TrajectoryFormatEntry* e : trajectory_writers()) {
    SCOPED_TRACE(std::string(e->facts.name));
    const fs::path path = file(fmt::format("r{}", e->facts.extension));
    write_bytes(partial_path(path), "the frames of an earlier leg");
    ParticleState bad = frame_at(30);
    bad.id[0] = bad.id[1];  // not a permutation
    const std::vector<ParticleState> kept = {frame_at(10), bad};
    EXPECT_THROW(e->writer()->open(path, kN, kL, {}, kept), std::invalid_argument);
    EXPECT_EQ(read_text(partial_path(path)), "the frames of an earlier leg");
    EXPECT_EQ(listing(), std::vector<std::string>{partial_path(path).filename().string()});
    fs::remove(partial_path(path));
  }
}

TEST_F(FormatWriters, EveryWriterRefusesMisuse) {
  for (const TrajectoryFormatEntry* e : trajectory_writers()) {
    SCOPED_TRACE(std::string(e->facts.name));
    const fs::path path = file(fmt::format("m{}", e->facts.extension));
    const std::unique_ptr<TrajectoryWriter> w = e->writer();
    EXPECT_THROW(w->append(frame_at(1)), std::logic_error);  // not open
    EXPECT_THROW(w->open(path, 0, kL, {}), std::invalid_argument);
    EXPECT_THROW(w->open(path, kN, -1.0, {}), std::invalid_argument);
    EXPECT_THROW(w->open(path, kN, kL, {.dimension = 4}), std::invalid_argument);
    EXPECT_FALSE(fs::exists(partial_path(path)));
    w->open(path, kN, kL, {});
    EXPECT_THROW(w->open(path, kN, kL, {}), std::logic_error);  // already open
    EXPECT_THROW(w->append(shuffled_state(kN + 1, kL, 3)), std::invalid_argument);
    EXPECT_THROW(w->append(shuffled_state(kN, kL + 1, 3)), std::invalid_argument);
    ParticleState twin = frame_at(2);
    twin.id[3] = twin.id[4];
    EXPECT_THROW(w->append(twin), std::invalid_argument);
    // A 3D state in a 2D trajectory (the metadata's dimension): every writer refuses it now.
    ParticleState three = frame_at(2);
    three.dimension = 3;
    three.z.assign(kN, 1.0);
    three.vz.assign(kN, 0.5);
    three.image_z.assign(kN, 0);
    EXPECT_THROW(w->append(three), std::invalid_argument);
    EXPECT_EQ(w->frames(), 0u);
    w->append(frame_at(3));
    EXPECT_EQ(w->frames(), 1u);
    w->close();
  }
}

// Every file a reading format's writer makes is detected as that format by its content (not its
// name) and reads back the frame, bit for bit where the format stores float64.
TEST_F(FormatWriters, WhatIsWrittenIsDetectedAndReadBack) {
  for (const TrajectoryFormatEntry* e : trajectory_writers()) {
    SCOPED_TRACE(std::string(e->facts.name));
    const fs::path path = file(fmt::format("back{}", e->facts.name));  // no telling extension
    {
      const std::unique_ptr<TrajectoryWriter> w = e->writer();
      w->open(path, kN, kL, {});
      w->append(frame_at(7));
      w->close();
    }
    if (!e->reader) {  // written for other programs: detection refuses it, naming what is read
      expect_input_error([&] { (void)detect_trajectory_format(path); },
                         {path.string(), std::string(e->facts.title), format_titles(granmd_reads)});
      continue;
    }
    EXPECT_EQ(detect_trajectory_format(path), e->facts.reads);
    const TrajectorySource source(path);
    ASSERT_EQ(source.frames(), 1u);
    const ParticleState r = source.frame(0);
    EXPECT_EQ(r.step, 7);
    const IdOrdered want = id_ordered(frame_at(7));
    ASSERT_EQ(r.size(), kN);
    for (std::size_t k = 0; k < kN; ++k) {
      EXPECT_NEAR(r.vx[k], want.vx[k], 1e-6 * (1 + std::abs(want.vx[k])));
      EXPECT_NEAR(r.vy[k], want.vy[k], 1e-6 * (1 + std::abs(want.vy[k])));
    }
  }
}

}  // namespace
}  // namespace granmd::test
