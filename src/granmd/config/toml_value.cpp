// Values as TOML writes them (config_keys.hpp): to_toml and the messages of validate() share
// them, so a message shows a value exactly as the user would type it.
#include <fmt/format.h>

#include <optional>
#include <string>
#include <vector>

#include "granmd/config/config_keys.hpp"
#include "granmd/core/error.hpp"

namespace granmd {

namespace config_detail {

std::string toml_value(double v) {
  // fmt's "{}" is the shortest representation that reads back to the same double, so to_toml
  // round-trips exactly. It writes integral values without a point ("1"), which TOML would read
  // as an integer: still accepted for a double key, but ".0" keeps the file's types honest.
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // 'n': nan, inf
  return s;
}

std::string toml_value(const std::string& s) {
  // A TOML basic string: escape what TOML requires (quote, backslash, control characters).
  std::string out = "\"";
  for (const char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\t': out += "\\t"; break;
      case '\n': out += "\\n"; break;
      case '\f': out += "\\f"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(ch)));
        } else {
          out += ch;
        }
    }
  }
  return out + '"';
}

std::string toml_value(const std::vector<double>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + toml_value(v[i]);
  return out + ']';
}

std::string toml_value(const std::vector<std::string>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += ", ";
    out += toml_value(v[i]);
  }
  return out + ']';
}

std::string toml_value(const std::optional<std::string>& s) {
  return s ? toml_value(*s) : "(unset)";
}

void check_box_spec(const SystemConfig& system) {
  if (system.number_density && system.box_length) {
    throw InputError(fmt::format(
        "system.number_density and system.box_length are both set ({} and {}); set only one, "
        "the other follows from system.n_particles",
        toml_value(*system.number_density), toml_value(*system.box_length)));
  }
}

}  // namespace config_detail

}  // namespace granmd
