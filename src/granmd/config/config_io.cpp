#include "granmd/config/config_io.hpp"

#include <fmt/format.h>

#include <toml++/toml.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "granmd/config/config_keys.hpp"
#include "granmd/config/dissipation_slots.hpp"
#include "granmd/core/error.hpp"

namespace granmd {

namespace {

using config_detail::dotted;
using config_detail::for_each_key;
using config_detail::toml_value;

// ---- Describing TOML input in messages ----------------------------------------------------------

std::string_view type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "string";
    case toml::node_type::integer: return "integer";
    case toml::node_type::floating_point: return "float";
    case toml::node_type::boolean: return "boolean";
    case toml::node_type::array: return "array";
    case toml::node_type::table: return "table";
    case toml::node_type::date: return "date";
    case toml::node_type::time: return "time";
    case toml::node_type::date_time: return "date-time";
    default: return "nothing";
  }
}

std::string render(const toml::node& n) {
  if (const auto* s = n.as_string()) return toml_value(s->get());
  if (const auto* f = n.as_floating_point()) return toml_value(f->get());
  if (const auto* a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + render(*a->get(i));
    return out + ']';
  }
  if (n.is_table()) return "{...}";
  std::ostringstream os;  // integers, booleans, dates: toml++ prints them as TOML
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

// "string \"abc\"", "float 1.5": the type first, since the type is usually what is wrong.
std::string describe(const toml::node& n) {
  constexpr std::size_t kMaxShown = 60;  // a long array would bury the message
  std::string shown = render(n);
  if (shown.size() > kMaxShown) shown = shown.substr(0, kMaxShown - 3) + "...";
  return fmt::format("{} {}", type_name(n), shown);
}

// ---- Reading one value into its field -----------------------------------------------------------

// Where a value came from, for messages: the origin (file name or "--set a.b=c") and the key.
struct Where {
  std::string_view origin;
  std::string key;
};

[[noreturn]] void wrong_value(const Where& w, std::string_view expected, const toml::node& n) {
  throw InputError(
      fmt::format("{}: '{}' must be {}, got {}", w.origin, w.key, expected, describe(n)));
}

// Each overload reads into a local first, so a failed read leaves the Config untouched.
void read_value(const toml::node& n, const Where& w, double& out) {
  double v = 0.0;
  if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());  // dt = 1 means 1.0
  } else {
    wrong_value(w, "a number", n);
  }
  if (!std::isfinite(v)) wrong_value(w, "a finite number", n);
  out = v;
}

void read_value(const toml::node& n, const Where& w, std::optional<double>& out) {
  double v = 0.0;
  read_value(n, w, v);
  out = v;
}

// Integers only: a float for a count (n_particles = 1.5) is a mistake, not something to round.
template <std::integral T>
requires(!std::same_as<T, bool>) void read_value(const toml::node& n, const Where& w, T& out) {
  const auto expected = [] {
    if constexpr (std::is_unsigned_v<T>) {
      return std::string("a non-negative integer");
    } else if constexpr (sizeof(T) < sizeof(std::int64_t)) {
      return fmt::format("an integer between {} and {}", std::numeric_limits<T>::min(),
                         std::numeric_limits<T>::max());
    } else {
      return std::string("an integer");
    }
  };
  const auto* i = n.as_integer();
  if (!i || !std::in_range<T>(i->get())) wrong_value(w, expected(), n);
  out = static_cast<T>(i->get());
}

void read_value(const toml::node& n, const Where& w, bool& out) {
  const auto* b = n.as_boolean();
  if (!b) wrong_value(w, "a boolean (true or false)", n);
  out = b->get();
}

void read_value(const toml::node& n, const Where& w, std::string& out) {
  const auto* s = n.as_string();
  if (!s) wrong_value(w, "a string", n);
  out = s->get();
}

void read_value(const toml::node& n, const Where& w, std::optional<std::string>& out) {
  std::string v;
  read_value(n, w, v);
  out = std::move(v);
}

void read_value(const toml::node& n, const Where& w, std::vector<double>& out) {
  const auto* a = n.as_array();
  if (!a) wrong_value(w, "an array of numbers", n);
  std::vector<double> v(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    read_value(*a->get(i), Where{w.origin, fmt::format("{}[{}]", w.key, i)}, v[i]);
  }
  out = std::move(v);
}

void read_value(const toml::node& n, const Where& w, std::vector<std::string>& out) {
  const auto* a = n.as_array();
  if (!a) wrong_value(w, "an array of strings", n);
  std::vector<std::string> v(a->size());
  for (std::size_t i = 0; i < a->size(); ++i) {
    read_value(*a->get(i), Where{w.origin, fmt::format("{}[{}]", w.key, i)}, v[i]);
  }
  out = std::move(v);
}

// ---- Known sections and keys (from the key table) -----------------------------------------------

struct KeyList {
  std::vector<std::string_view> sections;  // in table order
  std::vector<std::pair<std::string_view, std::string_view>> keys;
};

const KeyList& key_list() {
  static const KeyList list = [] {
    KeyList l;
    const Config c;
    for_each_key(c, [&](std::string_view section, std::string_view key, const auto&, unsigned) {
      if (l.sections.empty() || l.sections.back() != section) l.sections.push_back(section);
      l.keys.emplace_back(section, key);
    });
    return l;
  }();
  return list;
}

bool is_section(std::string_view section) {
  for (const auto s : key_list().sections) {
    if (s == section) return true;
  }
  return false;
}

std::string known_sections() {
  std::string list;
  for (const auto s : key_list().sections) list += fmt::format("{}{}", list.empty() ? "" : ", ", s);
  return list;
}

std::string known_keys(std::string_view section) {
  std::string list;
  for (const auto& [s, k] : key_list().keys) {
    if (s == section) list += fmt::format("{}{}", list.empty() ? "" : ", ", k);
  }
  return list;
}

void check_section(std::string_view origin, std::string_view section) {
  if (!is_section(section)) {
    throw InputError(fmt::format("{}: unknown section '{}' (known sections: {})", origin, section,
                                 known_sections()));
  }
}

// The dotted keys a file and its overrides named, in order (the legacy dissipation.law is
// resolved against them: dissipation_slots.hpp).
using AssignedKeys = std::vector<std::string>;

// The single entry point for setting a key from TOML, used by the file reader and by --set.
void set_key(Config& c, std::string_view origin, std::string_view section, std::string_view key,
             const toml::node& value, AssignedKeys& assigned) {
  check_section(origin, section);
  bool found = false;
  for_each_key(c, [&](std::string_view s, std::string_view k, auto& field, unsigned) {
    if (s != section || k != key) return;
    read_value(value, Where{origin, dotted(s, k)}, field);
    assigned.push_back(dotted(s, k));
    found = true;
  });
  if (!found) {
    throw InputError(fmt::format("{}: unknown key '{}' (known keys in [{}]: {})", origin,
                                 dotted(section, key), section, known_keys(section)));
  }
}

// ---- Files and overrides ------------------------------------------------------------------------

toml::table parse_toml(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, std::string(source));
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                                 e.source().begin.column, e.description()));
  }
}

void read_tables(const toml::table& root, std::string_view source, Config& c,
                 AssignedKeys& assigned) {
  for (const auto& [name, node] : root) {
    const toml::table* section = node.as_table();
    if (!section && !is_section(name.str())) {
      throw InputError(fmt::format("{}: key '{}' is outside any section (known sections: {})",
                                   source, name.str(), known_sections()));
    }
    check_section(source, name.str());
    if (!section) {
      throw InputError(fmt::format("{}: '{}' must be a table (a [{}] section), got {}", source,
                                   name.str(), name.str(), describe(node)));
    }
    for (const auto& [key, value] : *section)
      set_key(c, source, name.str(), key.str(), value, assigned);
  }
}

struct Assignment {
  std::string_view section, key, value;
};

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

Assignment split_assignment(std::string_view assignment, std::string_view origin) {
  const auto eq = assignment.find('=');
  const std::string_view name = trim(assignment.substr(0, eq));
  const auto dot = name.find('.');
  if (eq == std::string_view::npos || dot == std::string_view::npos) {
    throw InputError(fmt::format("{}: expected section.key=value, e.g. friction.mu=0.2", origin));
  }
  return {name.substr(0, dot), name.substr(dot + 1), trim(assignment.substr(eq + 1))};
}

// The value of an override as a one-entry table {v = value}: parsed as TOML when it is a valid
// TOML value, otherwise the text itself as a string (a bare word like none or a file path).
toml::table parse_override_value(std::string_view value) {
  try {
    toml::table t = toml::parse("v = " + std::string(value));
    if (t.size() == 1) return t;  // more entries: a newline smuggled in a second key
  } catch (const toml::parse_error&) {}
  toml::table t;
  t.insert("v", std::string(value));
  return t;
}

// Two overrides of the box specification would silently drop one (each replaces the other), so
// they are refused together.
void check_override_box_spec(const std::vector<std::string>& overrides) {
  bool density = false, box = false;
  for (const auto& o : overrides) {
    const Assignment a = split_assignment(o, "--set " + o);
    density |= a.section == "system" && a.key == "number_density";
    box |= a.section == "system" && a.key == "box_length";
  }
  if (density && box) {
    throw InputError(
        "--set: system.number_density and system.box_length are both overridden; give only one");
  }
}

void resolve_box_spec(Config& c) {
  if (!c.system.number_density && !c.system.box_length) {
    c.system.number_density = kDefaultNumberDensity;
  }
}

// Runs f, prefixing the message of any InputError it throws with origin.
template <class F>
void with_origin(std::string_view origin, F&& f) {
  try {
    f();
  } catch (const InputError& e) { throw InputError(fmt::format("{}: {}", origin, e.what())); }
}

// ---- Writing ------------------------------------------------------------------------------------

template <class T>
void append_key(std::string& out, std::string_view key, const T& value) {
  out += fmt::format("{} = {}\n", key, toml_value(value));
}

void append_key(std::string& out, std::string_view key, const std::optional<double>& value) {
  if (value) append_key(out, key, *value);  // the unset one of number_density / box_length
}

void append_key(std::string& out, std::string_view key, const std::optional<std::string>& value) {
  if (value) append_key(out, key, *value);  // dissipation.law, unset once resolved
}

// apply_override, recording the key it set.
void override_key(Config& config, std::string_view assignment, AssignedKeys& assigned) {
  const std::string origin = fmt::format("--set {}", assignment);
  const Assignment a = split_assignment(assignment, origin);
  const toml::table value = parse_override_value(a.value);
  set_key(config, origin, a.section, a.key, *value.get("v"), assigned);
  // The command line replaces the file's choice of box specification rather than adding to it.
  if (a.section == "system" && a.key == "number_density") config.system.box_length.reset();
  if (a.section == "system" && a.key == "box_length") config.system.number_density.reset();
}

}  // namespace

void apply_override(Config& config, std::string_view assignment) {
  AssignedKeys assigned;
  override_key(config, assignment, assigned);
}

Config parse_config(std::string_view toml_text, std::string_view source_name,
                    const std::vector<std::string>& overrides) {
  const toml::table root = parse_toml(toml_text, source_name);
  Config c;
  AssignedKeys assigned;
  read_tables(root, source_name, c, assigned);
  with_origin(source_name, [&] { config_detail::check_box_spec(c.system); });
  check_override_box_spec(overrides);
  for (const auto& o : overrides) override_key(c, o, assigned);
  resolve_box_spec(c);
  const std::string origin = overrides.empty()
                                 ? std::string(source_name)
                                 : fmt::format("{} with --set overrides", source_name);
  with_origin(origin, [&] {
    config_detail::resolve_legacy_dissipation_law(c, assigned);
    validate(c);
  });
  c.dissipation.law.reset();  // the slots say it now: to_toml writes them
  return c;
}

Config load_config(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    const bool exists = std::filesystem::exists(file, ec);
    throw InputError(fmt::format("{}: cannot read configuration file: {}", file.string(),
                                 exists ? "not a regular file" : "no such file"));
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) {
    throw InputError(
        fmt::format("{}: cannot read configuration file: {}", file.string(), std::strerror(errno)));
  }
  return parse_config(text.str(), file.string(), overrides);
}

std::string to_toml(const Config& config) {
  Config c = config;
  resolve_box_spec(c);
  std::string out = fmt::format(
      "# granmd configuration: every key, resolved (docs/config.md). Box side L = {}.\n",
      toml_value(c.box_length()));
  std::string_view section;
  for_each_key(std::as_const(c),
               [&](std::string_view s, std::string_view key, const auto& value, unsigned) {
                 if (s != section) {
                   out += fmt::format("\n[{}]\n", s);
                   section = s;
                 }
                 append_key(out, key, value);
               });
  return out;
}

Config default_config() {
  Config c;
  resolve_box_spec(c);
  return c;
}

namespace {
// (dotted key, value as TOML writes it, facts) for every key of a resolved configuration.
struct KeyValue {
  std::string key, value;
  unsigned facts;
};
template <class T>
std::string value_text(const T& value) {
  return toml_value(value);
}
std::string value_text(const std::optional<double>& value) {
  return value ? toml_value(*value) : "(unset)";
}

std::vector<KeyValue> key_values(const Config& config) {
  Config c = config;
  resolve_box_spec(c);
  std::vector<KeyValue> out;
  for_each_key(std::as_const(c),
               [&](std::string_view s, std::string_view key, const auto& value, unsigned f) {
                 out.push_back({dotted(s, key), value_text(value), f});
               });
  return out;
}
}  // namespace

std::vector<KeyInfo> configuration_keys() {
  std::vector<KeyInfo> out;
  for (KeyValue& kv : key_values(default_config()))
    out.push_back({std::move(kv.key), std::move(kv.value), kv.facts});
  return out;
}

std::vector<std::string> fact_names(unsigned facts) {
  std::vector<std::string> out;
  for (const auto& [bit, name] :
       {std::pair{kMayChangeOnRestart, "may_change_on_restart"},
        std::pair{kMayDifferInEnsemble, "may_differ_in_ensemble"},
        std::pair{kReductionOnly, "reduction_only"}, std::pair{kFrameAnalysis, "frame_analysis"}})
    if (facts & bit) out.emplace_back(name);
  return out;
}

std::vector<std::string> keys_with(unsigned facts) {
  std::vector<std::string> out;
  for (const KeyInfo& k : configuration_keys())
    if ((k.facts & facts) == facts) out.push_back(k.name);
  return out;
}

std::string listed_keys(unsigned facts) {
  std::string s;
  for (const std::string& k : keys_with(facts)) s += (s.empty() ? "" : ", ") + k;
  return s;
}

std::vector<KeyDifference> differing_keys(const Config& a, const Config& b, unsigned ignored) {
  const std::vector<KeyValue> va = key_values(a), vb = key_values(b);
  std::vector<KeyDifference> out;
  for (std::size_t i = 0; i < va.size(); ++i)
    if (!(va[i].facts & ignored) && va[i].value != vb[i].value)
      out.push_back({va[i].key, va[i].value, vb[i].value});
  return out;
}

}  // namespace granmd
