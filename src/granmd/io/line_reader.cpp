#include "granmd/io/line_reader.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <system_error>

#include <fmt/format.h>

#include "granmd/core/error.hpp"

namespace granmd {

LineReader::LineReader(const std::filesystem::path& path) : file_(path.string()) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(file_ + ": file not found");
  if (std::filesystem::is_directory(path, ec))
    throw InputError(file_ + ": is a directory, not a file");
  in_.open(path, std::ios::binary);
  if (!in_) throw InputError(file_ + ": cannot be opened for reading");
}

bool LineReader::next() {
  offset_ = in_.tellg();
  if (!std::getline(in_, line_)) {
    if (in_.bad()) throw InputError(fmt::format("{}: read error after line {}", file_, number_));
    line_.clear();
    return false;
  }
  if (!line_.empty() && line_.back() == '\r') line_.pop_back();
  ++number_;
  return true;
}

void LineReader::seek(std::streamoff offset, std::size_t line_number) {
  in_.clear();
  in_.seekg(offset);
  if (!in_) throw InputError(fmt::format("{}: cannot seek to line {}", file_, line_number + 1));
  number_ = line_number;
}

std::vector<std::string_view> LineReader::words() const { return split_words(line_); }

std::vector<std::string_view> LineReader::split_words(std::string_view s) {
  s = s.substr(0, s.find('#'));
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string LineReader::comment() const {
  const std::size_t hash = line_.find('#');
  if (hash == std::string::npos) return {};
  std::string_view c(line_);
  c.remove_prefix(hash + 1);
  while (!c.empty() && (c.front() == ' ' || c.front() == '\t')) c.remove_prefix(1);
  while (!c.empty() && (c.back() == ' ' || c.back() == '\t')) c.remove_suffix(1);
  return std::string(c);
}

namespace {
// A message quotes the file's words: bytes that are not printable text (a binary or compressed
// file taken for text) are shown as \xNN, never sent to the terminal raw, and a long quote is cut.
std::string printable(const std::string& message) {
  constexpr std::size_t kMax = 600;
  std::string out;
  for (std::size_t i = 0; i < message.size() && out.size() < kMax; ++i) {
    const auto c = static_cast<unsigned char>(message[i]);
    std::size_t len = c < 0x80           ? 1
                      : (c >> 5) == 0x6  ? 2
                      : (c >> 4) == 0xe  ? 3
                      : (c >> 3) == 0x1e ? 4
                                         : 0;
    bool ok =
        len > 0 && i + len <= message.size() && (len > 1 || c == '\t' || (c >= 0x20 && c != 0x7f));
    for (std::size_t k = 1; ok && k < len; ++k)
      ok = (static_cast<unsigned char>(message[i + k]) >> 6) == 0x2;
    if (ok) {
      out.append(message, i, len);
      i += len - 1;
    } else {
      out += fmt::format("\\x{:02x}", c);
    }
  }
  if (out.size() >= kMax) out += "...";
  return out;
}
}  // namespace

void LineReader::fail(const std::string& message) const {
  throw InputError(fmt::format("{}:{}: {}", file_, number_, printable(message)));
}

void LineReader::fail_at_end(const std::string& message) const {
  throw InputError(fmt::format("{}: the file ends after line {}: {}", file_, number_, message));
}

double LineReader::real(std::string_view word, std::string_view what) const {
  // strtod (not from_chars) for the forms other programs print: "1e+01", "-0", "inf" (refused).
  const std::string text(word);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size())
    fail(fmt::format("expected {}, got '{}'", what, text));
  if (!std::isfinite(v)) fail(fmt::format("expected {} (a finite number), got '{}'", what, text));
  return v;
}

std::int64_t LineReader::integer(std::string_view word, std::string_view what) const {
  std::int64_t v = 0;
  const char* first = word.data();
  const char* last = word.data() + word.size();
  if (!word.empty() && *first == '+') ++first;
  const auto [ptr, ec] = std::from_chars(first, last, v);
  if (word.empty() || ec != std::errc() || ptr != last)
    fail(fmt::format("expected {} (an integer), got '{}'", what, std::string(word)));
  return v;
}

}  // namespace granmd
