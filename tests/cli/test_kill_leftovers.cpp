// What a refused or killed command leaves behind, and read-only runs (issue 23, items 8 and 10):
// a refused `analyze RUNNING --out NEW` leaves no NEW/; the partial outputs and temporaries of a
// killed export are removed by the next command; a read-only run can be exported elsewhere, and
// `granmd plot` on it says in one line why it cannot write there.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include <fmt/format.h>

#include "cli_support.hpp"
#include "granmd/io/directory_lock.hpp"
#include "tiny_run.hpp"

namespace granmd::testing {
namespace {

namespace fs = std::filesystem;

// A finished tiny run, shared by the tests of this file (made once: ~3 s).
const fs::path& finished_run() {
  static const fs::path run = [] {
    const fs::path root = fresh_dir("kill_leftovers");
    write_file(root / "tiny.toml", kTinyRunConfig);
    const CommandResult r = granmd_run(root / "tiny.toml", root / "run");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return root / "run";
  }();
  return run;
}

// The pid of a process that has ended (a child reaped at once).
long dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

// `command` as the unprivileged user nobody when this test runs as root (root writes anywhere,
// so a directory without write permission is read-only only for another user).
std::string as_unprivileged(const std::string& command) {
  if (::geteuid() != 0) return command;
  return "setpriv --reuid=65534 --regid=65534 --clear-groups env HOME=/tmp MPLCONFIGDIR=/tmp " +
         command;
}

TEST(Leftovers, ARefusedAnalyzeOfARunningRunLeavesNoOutputDirectory) {
  // A run that is still running: its thermo log and trajectory are .partial, it holds its lock.
  const fs::path root = finished_run().parent_path();
  const fs::path run = root / "running";
  fs::remove_all(run);
  run_command(fmt::format("cp -r {} {}", quoted(finished_run()), quoted(run)));
  for (const char* name : {"thermo.csv", "trajectory.h5"})
    fs::rename(run / name, run / (std::string(name) + ".partial"));
  const fs::path out = root / "new_out";
  fs::remove_all(out);
  const DirectoryLock running(run, "test");
  const CommandResult r = granmd(fmt::format("analyze {} --out {}", quoted(run), quoted(out)));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("thermo.csv"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "the refusal left " << out;
  const CommandResult p =
      granmd(fmt::format("analyze --from-trajectory {} --out {}", quoted(run), quoted(out)));
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_FALSE(fs::exists(out)) << "the refusal left " << out;
  // an output directory that existed is left as it was
  fs::create_directories(out);
  write_file(out / "mine.txt", "kept");
  EXPECT_EQ(granmd(fmt::format("analyze {} --out {}", quoted(run), quoted(out))).exit_code, 2);
  EXPECT_EQ(read_file(out / "mine.txt"), "kept");
  fs::remove_all(out);
  fs::remove_all(run);
}

TEST(Leftovers, TheNextCommandRemovesWhatAKilledExportLeft) {
  const fs::path run = finished_run();
  // A killed `granmd export RUN --format xyz` (default --out RUN/trajectory.xyz) leaves the
  // partial output and the temporary it is built under.
  const long dead = dead_pid();
  write_file(run / "trajectory.xyz.partial", "3000\nhalf a frame\n");
  write_file(run / fmt::format("trajectory.gsd.partial.tmp.{}", dead), "GSD half");
  const CommandResult r = granmd(fmt::format("analyze {}", quoted(run)));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(run / "trajectory.xyz.partial"));
  EXPECT_FALSE(fs::exists(run / fmt::format("trajectory.gsd.partial.tmp.{}", dead)));
  // and an export elsewhere: the next export to the same file removes the temporaries of dead
  // writers beside it, not those of a live one
  const fs::path out = run.parent_path() / "elsewhere";
  fs::create_directories(out);
  const fs::path orphan = out / fmt::format("x.gsd.partial.tmp.{}", dead);
  const fs::path live = out / fmt::format("x.gsd.partial.tmp.{}", ::getpid());
  write_file(orphan, "GSD half");
  write_file(live, "being written");
  const CommandResult e =
      granmd(fmt::format("export {} --format gsd --out {}", quoted(run), quoted(out / "x.gsd")));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_TRUE(fs::exists(out / "x.gsd"));
  EXPECT_FALSE(fs::exists(orphan));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_FALSE(fs::exists(out / "x.gsd.partial"));
  fs::remove_all(out);
}

TEST(Leftovers, AReadOnlyRunIsExportedElsewhereAndPlotSaysWhyItCannotWrite) {
  const fs::path source = finished_run();
  const fs::path root = source.parent_path() / "read_only";
  fs::remove_all(root);
  fs::create_directories(root / "out");
  const fs::path run = root / "run";
  run_command(fmt::format("cp -r {} {} && chmod -R a-w {} && chmod 777 {} {}", quoted(source),
                          quoted(run), quoted(run), quoted(root), quoted(root / "out")));
  const CommandResult e =
      run_command(as_unprivileged(fmt::format("{} export {} --format gsd --out {}", GRANMD_BINARY,
                                              quoted(run), quoted(root / "out/x.gsd"))));
  EXPECT_EQ(e.exit_code, 0) << e.output;
  EXPECT_GT(fs::file_size(root / "out/x.gsd"), 1000u);
  // without --out the export would go into the run: refused, naming what to do
  const CommandResult d = run_command(
      as_unprivileged(fmt::format("{} export {} --format xyz", GRANMD_BINARY, quoted(run))));
  EXPECT_EQ(d.exit_code, 2) << d.output;
  EXPECT_NE(d.output.find("--out"), std::string::npos) << d.output;
  // granmd plot: one line naming the directory, exit 2, no traceback
  const CommandResult p =
      run_command(as_unprivileged(fmt::format("{} plot {} --no-pdf", GRANMD_BINARY, quoted(run))));
  EXPECT_EQ(p.exit_code, 2) << p.output;
  EXPECT_EQ(p.output.find("Traceback"), std::string::npos) << p.output;
  EXPECT_NE(p.output.find("cannot write the figures to " + (run / "figures").string()),
            std::string::npos)
      << p.output;
  EXPECT_FALSE(fs::exists(run / "figures"));
  run_command(fmt::format("chmod -R u+w {} && rm -rf {}", quoted(run), quoted(root)));
}

}  // namespace
}  // namespace granmd::testing
