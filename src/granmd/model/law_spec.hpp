#pragma once
// What a force law declares about itself, once, in its own model/ file: its config name, the
// keys it reads (section, key, default, unit, bounds, a one-line doc) and its pairing rule
// (which normal laws it is defined with, and why). The registry (model/law_registry.hpp) lists
// the laws per slot; the configuration (the key table, validation, `granmd keys`, the resolved
// TOML), the run's ForceField and the docs table of docs/laws.md walk these declarations, so no
// other file names a law's keys.
//
// A law reads its values from a LawParameters (below), the values of every law's keys, looked
// up by the address of its ParamSpec when the evaluator is built (once per force pass, not in the
// pair loop).
#include <algorithm>
#include <cstddef>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace granmd {

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// One configuration key of a law: a number with bounds, or a word from a list (`choices`
// non-empty; its default is choices[0]).
struct ParamSpec {
  std::string_view section;  // TOML section ("friction")
  std::string_view key;      // key within it ("mu")
  std::string_view unit;     // in the units of docs/units.md ("1" for a pure number)
  std::string_view doc;      // one line: what it is
  double default_number = 0.0;
  double lower = -kUnbounded;  // bounds of a number: lower < (or <=) value < (or <=) upper
  bool lower_inclusive = true;
  double upper = kUnbounded;
  bool upper_inclusive = true;
  std::string_view note = {};                      // added to the bound in messages: "0 = elastic"
  std::span<const std::string_view> choices = {};  // a word parameter: one of these

  constexpr bool is_word() const { return !choices.empty(); }
  std::string dotted() const {
    std::string s{section};
    s += '.';
    s += key;
    return s;
  }
  // The index of `word` in choices; choices.size() if it is none of them.
  std::size_t choice_index(std::string_view word) const {
    return static_cast<std::size_t>(std::find(choices.begin(), choices.end(), word) -
                                    choices.begin());
  }
};

// A law: its name in its slot's key (potential.law, dissipation.normal, dissipation.tangential),
// the keys it reads and the normal laws it is defined with (empty: every normal law).
struct LawSpec {
  std::string_view name;
  std::string_view doc;  // one line
  std::span<const ParamSpec* const> params = {};
  std::span<const std::string_view> needs_normal = {};
  std::string_view needs_why = {};  // why it needs those normal laws
  // Normal laws: the key whose value is the law's range (validation sizes the neighbour cells
  // as that plus the skin, and names the key).
  std::string_view cutoff_key = {};

  constexpr bool pairs_with(std::string_view normal) const {
    if (needs_normal.empty()) return true;
    for (const std::string_view n : needs_normal)
      if (n == normal) return true;
    return false;
  }
};

// Whether dissipation law L is defined with normal law N, from L's declaration.
template <class L, class N>
inline constexpr bool pairs_with = L::spec.pairs_with(N::spec.name);

// The values of every law's keys (one entry per ParamSpec of the registry, in registry order):
// the configuration holds one (Config::law_parameters), the run's ForceField a copy.
class LawParameters {
 public:
  struct Value {
    const ParamSpec* spec;
    double number;     // a number parameter's value
    std::string word;  // a word parameter's value

    bool operator==(const Value&) const = default;
  };

  LawParameters() = default;
  // The defaults of these keys.
  explicit LawParameters(std::span<const ParamSpec* const> specs) {
    for (const ParamSpec* s : specs)
      values_.push_back({s, s->default_number, s->is_word() ? std::string(s->choices[0]) : ""});
  }

  double number(const ParamSpec& s) const { return find(s).number; }
  const std::string& word(const ParamSpec& s) const { return find(s).word; }
  // The index of the word's value in s.choices (validation made it one of them).
  std::size_t choice(const ParamSpec& s) const { return s.choice_index(word(s)); }

  // By dotted key ("friction.mu"), for code that builds a ForceField by hand (tests, benches);
  // std::invalid_argument for a key no law declares or a value of the wrong kind.
  void set(std::string_view dotted_key, double value) {
    Value& v = find(dotted_key);
    if (v.spec->is_word()) throw std::invalid_argument(std::string(dotted_key) + " is a word");
    v.number = value;
  }
  void set(std::string_view dotted_key, std::string_view value) {
    Value& v = find(dotted_key);
    if (!v.spec->is_word()) throw std::invalid_argument(std::string(dotted_key) + " is a number");
    v.word = std::string(value);
  }
  void set(std::string_view dotted_key, const char* value) {
    set(dotted_key, std::string_view(value));
  }
  double number(std::string_view dotted_key) const {
    return const_cast<LawParameters*>(this)->find(dotted_key).number;
  }
  const std::string& word(std::string_view dotted_key) const {
    return const_cast<LawParameters*>(this)->find(dotted_key).word;
  }

  std::vector<Value>& values() { return values_; }
  const std::vector<Value>& values() const { return values_; }

  bool operator==(const LawParameters&) const = default;

 private:
  // A linear search over a handful of entries, once per law per force pass.
  const Value& find(const ParamSpec& s) const {
    for (const Value& v : values_)
      if (v.spec == &s) return v;
    throw std::logic_error("law parameter " + s.dotted() + " is not in the registry");
  }
  Value& find(std::string_view dotted_key) {
    for (Value& v : values_)
      if (v.spec->dotted() == dotted_key) return v;
    throw std::invalid_argument("no law declares the key " + std::string(dotted_key));
  }

  std::vector<Value> values_;
};

}  // namespace granmd
