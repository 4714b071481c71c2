// Fuzz target for the checkpoint reader (an HDF5 file, io/checkpoint.hpp): read_checkpoint checks
// every dataset's shape and every value it restores, so a corrupt or hostile checkpoint must end
// in an InputError naming the file and dataset.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "granmd/io/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmd;
  const auto& path = fuzz::write_input(data, size, ".h5");
  fuzz::expect_clean_refusal([&] { (void)read_checkpoint(path); });
  return 0;
}
