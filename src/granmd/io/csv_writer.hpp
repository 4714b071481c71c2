#pragma once
// CSV tables: the thermo log (one row per thermo interval, written during the run) and small
// analysis tables (written at once). Format: a header line of column names, then one line per
// row, comma-separated, '\n' line ends, no quoting (names may not contain ',', '"' or line
// breaks). Doubles are printed in the shortest form that reads back to the same double (fmt
// "{}": 0.1 -> "0.1", 3.0 -> "3", 1e-300 -> "1e-300", "nan", "inf"); integers as integers.
//
// A growing table (CsvWriter) lives at "<path>.partial" while it is written and is renamed to
// `path` by close(), like the trajectory: `path` only ever holds a complete table. Each row is
// flushed to the operating system as it is written, so a run that dies leaves every row so far in
// "<path>.partial". (Append mode was rejected: after a crash it would leave a `path` that looks
// complete but is not, and a restart appending to it would have to guess where to resume.)
//
// Write failures throw std::system_error naming the file; misuse (a row of the wrong width, a bad
// column name) throws std::invalid_argument.
#include <concepts>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace granmd {

// One cell: a double, or an integer (any integral type, stored as int64).
class CsvCell {
 public:
  CsvCell(double value) : real_(value), is_integer_(false) {}  // NOLINT: implicit on purpose
  template <std::integral T>
  CsvCell(T value) : integer_(static_cast<std::int64_t>(value)), is_integer_(true) {}  // NOLINT

  bool is_integer() const { return is_integer_; }
  double real() const { return real_; }
  std::int64_t integer() const { return integer_; }

 private:
  double real_ = 0.0;
  std::int64_t integer_ = 0;
  bool is_integer_;
};

class CsvWriter {
 public:
  CsvWriter();
  // Same as open(path, header).
  CsvWriter(const std::filesystem::path& path, std::vector<std::string> header);
  // Closes the file without publishing it: "<path>.partial" stays, with every row written.
  ~CsvWriter();
  CsvWriter(CsvWriter&&) noexcept;
  CsvWriter& operator=(CsvWriter&&) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Creates "<path>.partial" (truncating a stale one) and writes the header.
  void open(const std::filesystem::path& path, std::vector<std::string> header);
  // Writes and flushes one row; it must have one cell per column.
  void row(std::span<const CsvCell> cells);
  void row(std::initializer_list<CsvCell> cells) { row(std::span<const CsvCell>(cells)); }
  // A row of doubles only (e.g. thermo_row()).
  void row(std::span<const double> values);
  // fsyncs and renames "<path>.partial" to `path`. Does nothing when not open.
  void close();

  bool is_open() const;
  std::size_t rows() const { return rows_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  void write_line(const std::string& line);

  std::filesystem::path path_, partial_;
  std::vector<std::string> header_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::size_t rows_ = 0;
};

// A whole table at once, atomically (temp + rename): columns[c][r] is row r of column c; all
// columns must have the same length and there must be one per header name.
void write_csv_atomically(const std::filesystem::path& path, const std::vector<std::string>& header,
                          const std::vector<std::vector<double>>& columns);

}  // namespace granmd
