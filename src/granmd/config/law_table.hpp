#pragma once
// The force laws and their keys as Markdown tables, from the laws' declarations
// (model/law_registry.hpp): docs/laws.md holds them verbatim (tests/config/test_docs.cpp checks
// it), so the page says what the code declares.
#include <string>

namespace granmd {

// Two tables: the laws of each slot (key, law, what it is, its keys, the normal laws it needs and
// why) and every law key (key, unit, default, allowed values, what it is).
std::string law_tables_markdown();

}  // namespace granmd
