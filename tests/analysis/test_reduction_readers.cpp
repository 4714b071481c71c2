// The readers the reduction stands on: read_hdf5 on what write_hdf5 wrote, the frame file's
// round trip of a FrameResult (every number the descriptors name) and its listing, and
// read_thermo_csv's columns and the errors naming a bad line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "granmd/analysis/analysis_reader.hpp"
#include "granmd/analysis/frame_schema.hpp"
#include "granmd/analysis/observables.hpp"
#include "granmd/analysis/run_reduction.hpp"
#include "granmd/analysis/thermo_log.hpp"
#include "helpers.hpp"

namespace granmd::analysis {
namespace {

namespace fs = std::filesystem;
using testing::expect_input_error;
using testing::TempDir;

TEST(ReadHdf5, ReadsBackWhatWriteHdf5Wrote) {
  TempDir tmp("readback");
  Table a("psi/correlation", "a definition");
  a.column("r", "R1", "radius", {0.0, 1.5, 3.0})
      .column("C", "1", "corr", {1.0, std::nan(""), -0.25})
      .scalar("L_0.25", "R1", "length", 2.75)
      .attribute("note", "text");
  Table b("frame");
  b.scalar("time", "tau", "t", 50.0);
  const fs::path file = tmp.path() / "x.h5";
  write_hdf5(file, std::vector<Table>{a, b}, {{"step", "100000"}});
  const AnalysisFileContent f = read_hdf5(file);
  ASSERT_NE(f.attribute("step"), nullptr);
  EXPECT_EQ(*f.attribute("step"), "100000");
  EXPECT_EQ(*f.attribute("granmd_analysis_format"), "1");
  ASSERT_EQ(f.tables.size(), 2u);
  const Table& t = f.table("psi/correlation");
  EXPECT_EQ(t.definition, "a definition");
  ASSERT_EQ(t.attributes.size(), 1u);
  EXPECT_EQ(t.attributes[0].second, "text");
  const Column* c = t.find_column("C");
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->units, "1");
  EXPECT_EQ(c->definition, "corr");
  ASSERT_EQ(c->values.size(), 3u);
  EXPECT_EQ(c->values[0], 1.0);
  EXPECT_TRUE(std::isnan(c->values[1]));
  EXPECT_EQ(f.scalar("psi/correlation", "L_0.25"), 2.75);
  EXPECT_EQ(f.scalar("frame", "time"), 50.0);
  expect_input_error([&] { (void)f.column("frame", "nope"); }, {"x.h5", "frame/nope"});
  expect_input_error([&] { (void)read_hdf5(tmp.path() / "missing.h5"); },
                     {"missing.h5", "not found"});
  // a truncated file
  const auto size = fs::file_size(file);
  fs::resize_file(file, size / 2);
  expect_input_error([&] { (void)read_hdf5(file); }, {"x.h5"});
}

TEST(FrameFile, RoundTripsTheFrameResult) {
  TempDir tmp("framefile");
  const auto g = testing::random_gas(3000, 100.0, 3);
  const FrameResult<2> r = FrameAnalysis().compute<2>({g.x, g.y}, {g.vx, g.vy}, 100.0, 0, 12.5);
  const fs::path file = frame_file_path(tmp.path(), 25000);
  EXPECT_EQ(file.filename(), "frame_000000025000.h5");
  write_frame_file(file, r, 25000);
  const FrameFile<2> back = read_frame_file<2>(file);
  EXPECT_EQ(back.step, 25000);
  const FrameResult<2>& b = back.frame;
  EXPECT_EQ(b.time, 12.5);
  EXPECT_EQ(b.lattice, r.lattice);
  EXPECT_EQ(b.particles, 3000u);
  EXPECT_EQ(b.psi.c_raw, r.psi.c_raw);
  EXPECT_EQ(b.psi.c, r.psi.c);
  EXPECT_EQ(b.psi.r_count, r.psi.r_count);
  EXPECT_EQ(b.u.s, r.u.s);
  EXPECT_EQ(b.u.k_count, r.u.k_count);
  EXPECT_EQ(b.u.mean, r.u.mean);
  EXPECT_EQ(b.psi.c0, r.psi.c0);
  EXPECT_EQ(b.psi.lengths.quarter.length, r.psi.lengths.quarter.length);
  EXPECT_EQ(b.u.lengths.half.lattice, r.u.lengths.half.lattice);
  EXPECT_EQ(b.velocity.kurtosis, r.velocity.kurtosis);
  EXPECT_EQ(b.velocity.f, r.velocity.f);
  EXPECT_EQ(b.vortices.plus, r.vortices.plus);
  EXPECT_EQ(b.vortices.density_minus, r.vortices.density_minus);
  EXPECT_EQ(b.clusters.size_count, r.clusters.size_count);
  EXPECT_EQ(b.clusters.weight_mean_size, r.clusters.weight_mean_size);
  // Every number the descriptors name comes back: the frame's (stored and derived) and each
  // field's, per component; what the reader infers (crossed, threshold, ok) too.
  auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  for (const FrameNumber<2>& n : kFrameNumbers<2>)
    EXPECT_TRUE(same(n.get(b), n.get(r))) << n.table << "/" << n.name;
  for (const auto& [got, got_porod, want, want_porod] :
       {std::tuple{&b.psi, &b.psi_porod, &r.psi, &r.psi_porod},
        std::tuple{&b.u, &b.u_porod, &r.u, &r.u_porod}}) {
    for (const FieldNumber<2>& n : kFieldNumbers<2>)
      for (int d = 0; d < (n.per_component ? want->components : 1); ++d)
        EXPECT_TRUE(same(n.get(*got, *got_porod, d), n.get(*want, *want_porod, d))) << n.name << d;
    for (const LengthDescription& l : kLengths) {
      EXPECT_EQ((got->lengths.*l.scale).crossed, (want->lengths.*l.scale).crossed) << l.tag;
      EXPECT_TRUE(same((got->lengths.*l.scale).threshold, (want->lengths.*l.scale).threshold));
    }
    EXPECT_EQ(got_porod->ok, want_porod->ok);
  }
  EXPECT_EQ(b.u.mean.size(), 2u);
  EXPECT_EQ(b.psi.mean.size(), 1u);
  // listing ignores temporary and foreign files, sorts by step
  write_frame_file(frame_file_path(tmp.path(), 2000), r, 2000);
  std::ofstream(tmp.path() / "frame_000000002000.h5.tmp.1.2") << "x";
  std::ofstream(tmp.path() / "notes.txt") << "x";
  const auto files = list_frame_files(tmp.path());
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(files[0].filename(), "frame_000000002000.h5");
  EXPECT_EQ(files[1].filename(), "frame_000000025000.h5");
}

TEST(ThermoLog, ReadsColumnsAndNamesBadLines) {
  TempDir tmp("thermo");
  const fs::path file = tmp.path() / "thermo.csv";
  std::ofstream(file) << "step,time,temperature\n-2,-1,0.5\n0,0,0.5\n2,1,nan\n";
  const ThermoLog log = read_thermo_csv(file);
  EXPECT_EQ(log.rows(), 3u);
  EXPECT_EQ(log.column("time")[2], 1.0);
  EXPECT_TRUE(std::isnan(log.column("temperature")[2]));
  expect_input_error([&] { (void)log.column("pressure"); },
                     {"thermo.csv", "pressure", "temperature"});
  std::ofstream(file) << "step,time,temperature\n0,0,0.5\n2,1";
  expect_input_error([&] { (void)read_thermo_csv(file); }, {"thermo.csv:3", "truncated"});
  std::ofstream(file) << "step,time,temperature\n0,0,abc\n";
  expect_input_error([&] { (void)read_thermo_csv(file); }, {"thermo.csv:2", "temperature", "abc"});
}

}  // namespace
}  // namespace granmd::analysis
