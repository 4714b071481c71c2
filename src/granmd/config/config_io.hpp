#pragma once
// Reading, overriding, validating and writing the run configuration (config.hpp).
//
// The TOML layout mirrors the structs: [system] n_particles = ..., [friction] mu = ..., and so on;
// docs/config.md lists every key with its unit, default and range. Missing keys keep their
// defaults; unknown sections or keys, wrong types, NaN/inf and impossible values are InputErrors
// whose message names the source (file or --set), the key, the bad value and what was expected.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "granmd/config/config.hpp"

namespace granmd {

// Parses TOML text, applies the overrides in order ("section.key=value", as given to --set), fills
// in the default number density when the box is not specified, and validates. source_name (the
// file path, usually) starts every message.
// An override of system.number_density drops a box_length set by the file, and vice versa: the
// command line replaces the file's choice of box specification. Overriding both is an error.
Config parse_config(std::string_view toml_text, std::string_view source_name,
                    const std::vector<std::string>& overrides = {});

// Reads and parses a file; a missing or unreadable file is an InputError naming it.
Config load_config(const std::filesystem::path& file,
                   const std::vector<std::string>& overrides = {});

// Applies one "section.key=value" override. The value is parsed as a TOML value (1e-3, 20, true,
// "text", [1, 2]); one that is not valid TOML is taken as a bare string, so that
// friction.regularization=none works without shell-escaped quotes. Same key table and type rules
// as a file. Does not validate (parse_config does, once all overrides are in).
void apply_override(Config& config, std::string_view assignment);

// Checks every value and the constraints between them; throws InputError on the first violation.
void validate(const Config& config);

// The full resolved configuration, every key, as TOML. parse_config(to_toml(c), ...) == c for any
// c returned by parse_config or default_config (doubles are written in shortest round-trip form).
std::string to_toml(const Config& config);

// The configuration an empty file gives: the struct defaults with the default number density.
Config default_config();

}  // namespace granmd
