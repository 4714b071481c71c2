#pragma once
// Internal to the config module: the single dissipation slot of configurations written before
// there were two (dissipation.law, docs/config.md "Before the two dissipation slots"), mapped onto
// the slots dissipation.normal and dissipation.tangential.
#include <string>
#include <vector>

#include "granmd/config/config.hpp"

namespace granmd::config_detail {

// Sets the two slots from dissipation.law, if set (parse_config unsets it after validation, whose
// messages name it): "friction" -> normal "none",
// tangential "friction"; "dashpot" and "kuwabara-kono" -> normal that law, tangential "none".
// `assigned` holds the dotted keys the file and the overrides named: a slot key among them whose
// value differs from the mapping is an InputError naming both keys (which one to keep is the
// user's choice, not ours). An unknown old name is an InputError listing the old names.
void resolve_legacy_dissipation_law(Config& c, const std::vector<std::string>& assigned);

// For validate(): a Config that still holds dissipation.law (built in code) must have the slots
// it maps to; InputError naming the keys otherwise.
void check_legacy_dissipation_law(const DissipationConfig& d);

}  // namespace granmd::config_detail
