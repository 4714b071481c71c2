#pragma once
// Reading a text file line by line, for the readers of text formats written by other programs
// (LAMMPS data files and dumps): the current line's number is kept so that every message names
// the file, the line and what was expected ("<file>:<line>: expected ..., got '...'").
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace granmd {

class LineReader {
 public:
  // A missing file, a directory or an unreadable file -> InputError naming it.
  explicit LineReader(const std::filesystem::path& path);

  // Reads the next line (a trailing '\r' is dropped); false at the end of the file.
  bool next();
  const std::string& line() const { return line_; }
  std::size_t number() const { return number_; }  // 1-based; 0 before the first line
  const std::string& file() const { return file_; }

  // Byte offset of the start of the current line, and a jump back to one (with its number), for
  // readers that index a file once and come back to a part of it.
  std::streamoff offset() const { return offset_; }
  void seek(std::streamoff offset, std::size_t line_number);

  // The whitespace-separated words of the current line, without a comment ('#' to the end).
  std::vector<std::string_view> words() const;
  // The whitespace-separated words of `s` (views into it), without a comment ('#' to the end).
  static std::vector<std::string_view> split_words(std::string_view s);
  // The text after '#' (trimmed), "" without one.
  std::string comment() const;

  // InputError "<file>:<line>: <message>".
  [[noreturn]] void fail(const std::string& message) const;
  // InputError "<file>: the file ends after line <n>: <message>" (something expected is missing).
  [[noreturn]] void fail_at_end(const std::string& message) const;

  // A word of the current line as a finite number / an integer; anything else ->
  // fail("expected <what>, got '<word>'").
  double real(std::string_view word, std::string_view what) const;
  std::int64_t integer(std::string_view word, std::string_view what) const;

 private:
  std::string file_;
  std::ifstream in_;
  std::string line_;
  std::size_t number_ = 0;
  std::streamoff offset_ = 0;
};

}  // namespace granmd
