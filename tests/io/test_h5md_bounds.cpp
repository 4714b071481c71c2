// Shapes read from an H5MD file are bounded before anything is allocated (issue 23, item 2): a
// dataset declaring more values than its file could hold (a chunked dataset whose chunks were
// never written reads as fill values) is refused at once, naming the file and the dataset, and a
// selection larger than the memory this process may use is refused the same way. Fixtures by
// h5py: the shapes of the issue's cases, (3, 2^31, 2) and (3, 5e7, 2) chunked in files of a few
// kB, and 1e9 frames of which one was written.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <optional>
#include <string>

#include "granmd/io/h5md.hpp"
#include "io_test_support.hpp"

namespace granmd::test {
namespace {

// One <dir>/<variant>.h5 per variant: an H5MD 1.1 file with particles/all/{box, position,
// velocity}; the variants differ in the position's (and velocity's) value dataset.
const char* const kFixture = R"(
import os, sys, h5py, numpy as np
def make(path, variant):
  n = 100
  with h5py.File(path, 'w') as f:
    f.create_group('h5md').attrs['version'] = np.array([1, 1], dtype=np.int32)
    box = f.create_group('particles/all/box')
    box.attrs['dimension'] = 2
    box.attrs['boundary'] = ['periodic', 'periodic']
    box['edges'] = np.array([20.0, 20.0])
    rng = np.random.default_rng(1)
    for name in ('position', 'velocity'):
      g = f.create_group('particles/all/' + name)
      if variant == 'sparse_2e31':      # the issue's (3, 2^31, 2), chunked, nothing written
        g.create_dataset('value', shape=(3, 2**31, 2), chunks=(1, 65536, 2), dtype='f8')
      elif variant == 'sparse_5e7':     # (3, 5e7, 2), one chunk of frame 0 written
        d = g.create_dataset('value', shape=(3, 50000000, 2), chunks=(1, 4096, 2), dtype='f8')
        d[0, :n] = rng.uniform(0, 20, (n, 2))
      elif variant == 'sparse_frames':  # 1e9 frames of 100 particles, frame 0 written
        d = g.create_dataset('value', shape=(10**9, n, 2), chunks=(1, n, 2), dtype='f8',
                             maxshape=(None, n, 2))
        d[0] = rng.uniform(0, 20, (n, 2))
      elif variant == 'compressed':     # 2 frames of 20000 particles, zeros but for a few, gzip
        v = np.zeros((2, 20000, 2)); v[:, :5] = rng.uniform(0, 20, (2, 5, 2))
        v[:, 5:, 0] = np.arange(5, 20000) * 1e-3
        g.create_dataset('value', data=v, chunks=(1, 20000, 2), compression='gzip')
      elif variant == 'plain':          # 2 frames of 20000 particles, contiguous
        g['value'] = rng.uniform(0, 20, (2, 20000, 2))
for variant in sys.argv[2:]:
  make(os.path.join(sys.argv[1], variant + '.h5'), variant)
print('ok')
)";

class H5mdBoundsTest : public IoTest {
 protected:
  void fixtures(const std::vector<std::string>& variants) {
    std::vector<std::string> args{dir_.string()};
    args.insert(args.end(), variants.begin(), variants.end());
    EXPECT_PYTHON_OK(run_python(dir_, kFixture, args));
  }
};

// The process's address space is capped for the reads below, so that a reader that allocates a
// declared shape before checking it fails here (std::bad_alloc, not an InputError) instead of
// taking the machine's memory.
// Not under AddressSanitizer (the sanitizer gate): it reserves terabytes of address space for its
// shadow memory, so any cap fails its own mappings; the Release build's run of this test keeps it.
#if defined(__SANITIZE_ADDRESS__)
#define GRANMD_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GRANMD_TEST_UNDER_ASAN 1
#endif
#endif
class AddressSpaceCap {
 public:
  explicit AddressSpaceCap(rlim_t bytes) {
#ifdef GRANMD_TEST_UNDER_ASAN
    (void)bytes;
    return;
#endif
    ::getrlimit(RLIMIT_AS, &old_);
    rlimit capped = old_;
    capped.rlim_cur = std::min<rlim_t>(bytes, old_.rlim_max);
    ::setrlimit(RLIMIT_AS, &capped);
  }
  ~AddressSpaceCap() {
    if (old_.rlim_cur != 0 || old_.rlim_max != 0) ::setrlimit(RLIMIT_AS, &old_);
  }

 private:
  rlimit old_{};
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

TEST_F(H5mdBoundsTest, SparseChunkedShapesAreRefusedBeforeTheyAreRead) {
  fixtures({"sparse_2e31", "sparse_5e7", "sparse_frames"});
  for (const std::string variant : {"sparse_2e31", "sparse_5e7", "sparse_frames"}) {
    const fs::path path = file(variant + ".h5");
    ASSERT_LT(fs::file_size(path), 200000u) << variant;  // a few kB on disk
    const auto start = std::chrono::steady_clock::now();
    {
      const AddressSpaceCap cap(4ull << 30);  // 4 GB: far below any of the declared shapes
      expect_input_error([&] { (void)read_h5md_frame(path, 0); },
                         {path.string(), "particles/all/position/value", "more than the",
                          "uncompressed", "refused before it is read"});
      expect_input_error([&] { (void)h5md_frame_count(path); },
                         {path.string(), "particles/all/position/value"});
      expect_input_error([&] { (void)h5md_frame_times(path); },
                         {path.string(), "particles/all/position/value"});
    }
    EXPECT_LT(seconds_since(start), 5.0) << variant << ": refused at once, not after reading";
  }
}

TEST_F(H5mdBoundsTest, WhatTheFileHoldsIsRead) {
  // A contiguous file holds its values; a compressed one may declare up to 1032 times its size
  // (deflate's limit): both are read, the compressed one from far fewer bytes than its values.
  fixtures({"plain", "compressed"});
  const ParticleState plain = read_h5md_frame(file("plain.h5"), 1);
  EXPECT_EQ(plain.size(), 20000u);
  const fs::path packed = file("compressed.h5");
  ASSERT_LT(fs::file_size(packed), 2 * 20000 * 2 * 8u);  // smaller than its values uncompressed
  const ParticleState s = read_h5md_frame(packed, 1);
  ASSERT_EQ(s.size(), 20000u);
  EXPECT_DOUBLE_EQ(s.x[19999], 19.999);
}

TEST_F(H5mdBoundsTest, ASelectionLargerThanTheAvailableMemoryIsRefused) {
  fixtures({"plain"});
  const fs::path path = file("plain.h5");
  const char* old = std::getenv("GRANMD_MEMORY_LIMIT_BYTES");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  // A frame is 20000 x 2 doubles = 320 kB; 1e5 bytes are available.
  ::setenv("GRANMD_MEMORY_LIMIT_BYTES", "1e5", 1);
  expect_input_error([&] { (void)read_h5md_frame(path, 0); },
                     {path.string(), "particles/all/position/value", "320 kB", "of memory",
                      "GRANMD_MEMORY_LIMIT_BYTES"});
  ::setenv("GRANMD_MEMORY_LIMIT_BYTES", "1e7", 1);
  EXPECT_EQ(read_h5md_frame(path, 0).size(), 20000u);
  if (saved)
    ::setenv("GRANMD_MEMORY_LIMIT_BYTES", saved->c_str(), 1);
  else
    ::unsetenv("GRANMD_MEMORY_LIMIT_BYTES");
}

}  // namespace
}  // namespace granmd::test
