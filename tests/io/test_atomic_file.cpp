// Atomic writes: the target is the old complete file or the new complete file, never a mix, and
// no temporary is left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <stdexcept>

#include "granmd/io/atomic_file.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

using AtomicFileTest = IoTest;

TEST_F(AtomicFileTest, WritesAndReplaces) {
  const fs::path path = file("summary.txt");
  write_text_atomically(path, "first\n");
  EXPECT_EQ(read_text(path), "first\n");
  write_text_atomically(path, "second, longer\n");
  EXPECT_EQ(read_text(path), "second, longer\n");
  write_text_atomically(path, "");
  EXPECT_EQ(read_text(path), "");
  EXPECT_EQ(listing(), std::vector<std::string>{"summary.txt"});
}

TEST_F(AtomicFileTest, TemporaryIsBesideTheTargetWithThePid) {
  const fs::path path = file("out.bin");
  fs::path seen;
  write_file_atomically(path, [&](const fs::path& tmp) {
    seen = tmp;
    EXPECT_FALSE(fs::exists(path));  // nothing visible under the final name yet
    write_bytes(tmp, "data");
  });
  EXPECT_EQ(seen, fs::path(path.string() + ".tmp." + std::to_string(::getpid())));
  EXPECT_EQ(seen, temporary_path(path));
  EXPECT_EQ(read_text(path), "data");
  EXPECT_FALSE(fs::exists(seen));
}

TEST_F(AtomicFileTest, AThrowingWriterLeavesTheOldFileAndNoTemporary) {
  const fs::path path = file("summary.txt");
  write_text_atomically(path, "old content\n");
  EXPECT_THROW(write_file_atomically(path,
                                     [&](const fs::path& tmp) {
                                       write_bytes(tmp, "half a new fi");
                                       throw std::runtime_error("disk on fire");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_text(path), "old content\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"summary.txt"});
}

TEST_F(AtomicFileTest, AWriterThatWritesNothingFailsAndChangesNothing) {
  const fs::path path = file("summary.txt");
  write_text_atomically(path, "old\n");
  EXPECT_THROW(write_file_atomically(path, [](const fs::path&) {}), std::system_error);
  EXPECT_EQ(read_text(path), "old\n");
  EXPECT_EQ(listing(), std::vector<std::string>{"summary.txt"});
}

TEST_F(AtomicFileTest, MissingDirectoryIsASystemErrorNamingThePath) {
  const fs::path path = file("no-such-dir") / "summary.txt";
  try {
    write_text_atomically(path, "x");
    ADD_FAILURE() << "no exception";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("no-such-dir"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(listing().empty());
}

TEST_F(AtomicFileTest, CommitFileRenamesOver) {
  const fs::path from = file("a.partial"), to = file("a");
  write_bytes(from, "new");
  write_bytes(to, "old");
  commit_file(from, to);
  EXPECT_EQ(read_text(to), "new");
  EXPECT_EQ(listing(), std::vector<std::string>{"a"});
  EXPECT_EQ(partial_path(to), fs::path(to.string() + ".partial"));
}

}  // namespace
}  // namespace granmd::test
