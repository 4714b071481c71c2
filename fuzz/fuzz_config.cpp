// Fuzz target for the configuration reader: the bytes are a config.toml, parsed, defaulted and
// validated exactly as `granmd run CONFIG` does (config_io.hpp), then written back as TOML and
// parsed again (what a run directory's config.toml and a checkpoint's copy go through).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_input.hpp"
#include "granmd/config/config_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace granmd;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_clean_refusal([&] {
    const Config config = parse_config(text, "fuzz.toml");
    // A configuration that was accepted must survive its own round trip: a refusal here is a
    // finding (to_toml wrote what parse_config does not take back).
    try {
      (void)parse_config(to_toml(config), "round-trip.toml");
    } catch (const InputError&) { std::abort(); }
  });
  return 0;
}
