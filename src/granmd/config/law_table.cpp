#include "granmd/config/law_table.hpp"

#include <fmt/format.h>

#include <string>
#include <string_view>

#include "granmd/config/config_keys.hpp"
#include "granmd/model/law_registry.hpp"

namespace granmd {
namespace {

using config_detail::toml_value;

std::string quoted(std::string_view s) { return toml_value(std::string(s)); }

// Text for a table cell: a '|' (|F_n|, g/|g|) would end the cell.
std::string cell(std::string_view s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string allowed(const ParamSpec& p) {
  if (p.is_word()) {
    std::string list;
    for (const auto c : p.choices)
      list += (list.empty() ? "" : ", ") + fmt::format("`{}`", quoted(c));
    return list;
  }
  const std::string range = config_detail::expected_range(p);
  return range.empty() ? "any" : range;
}

std::string default_value(const ParamSpec& p) {
  return p.is_word() ? quoted(p.choices[0]) : toml_value(p.default_number);
}

}  // namespace

std::string law_tables_markdown() {
  std::string out =
      "| slot | law | what it is | its keys | defined with |\n|---|---|---|---|---|\n";
  for (const LawSlot& slot : kLawSlots) {
    for (const LawSpec* law : slot.laws) {
      std::string keys;
      for (const ParamSpec* p : law->params)
        keys += (keys.empty() ? "" : ", ") + fmt::format("`{}`", p->dotted());
      std::string with = "every normal law";
      if (!law->needs_normal.empty()) {
        with.clear();
        for (const auto n : law->needs_normal)
          with += (with.empty() ? "" : " or ") + fmt::format("`{}`", quoted(n));
        with += fmt::format(" ({})", cell(law->needs_why));
      }
      const bool is_default = law->name == slot.default_law;
      out += fmt::format("| `{}` | `{}`{} | {} | {} | {} |\n", slot.key, quoted(law->name),
                         is_default ? " (default)" : "", cell(law->doc), keys.empty() ? "–" : keys,
                         slot.key == "potential.law" ? "–" : with);
    }
  }
  out += "\n| key | unit | default | allowed | what it is |\n|---|---|---|---|---|\n";
  for (const ParamSpec* p : law_param_specs()) {
    out += fmt::format("| `{}` | {} | `{}` | {} | {} |\n", p->dotted(),
                       p->unit.empty() ? "–" : cell(p->unit), default_value(*p), allowed(*p),
                       cell(p->doc));
  }
  return out;
}

}  // namespace granmd
