#include "granmd/io/csv_writer.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>

#include "granmd/io/atomic_file.hpp"

namespace granmd {
namespace {

[[noreturn]] void throw_errno(const std::filesystem::path& file, const char* what) {
  throw std::system_error(errno, std::generic_category(), file.string() + ": " + what);
}

// The header line; column names must not need CSV quoting.
std::string header_line(const std::vector<std::string>& header) {
  if (header.empty()) throw std::invalid_argument("CSV table without columns");
  std::string line;
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header[c];
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos)
      throw std::invalid_argument(fmt::format(
          "CSV column name '{}' is empty or contains a comma, quote or line break", name));
    line += (c ? "," : "") + name;
  }
  return line + "\n";
}

// One row. The only place where numbers become text, for both writers.
std::string row_line(std::span<const CsvCell> cells) {
  fmt::memory_buffer out;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (c) out.push_back(',');
    if (cells[c].is_integer())
      fmt::format_to(std::back_inserter(out), "{}", cells[c].integer());
    else
      fmt::format_to(std::back_inserter(out), "{}", cells[c].real());  // shortest round trip
  }
  out.push_back('\n');
  return fmt::to_string(out);
}

}  // namespace

CsvWriter::CsvWriter() = default;
CsvWriter::CsvWriter(const std::filesystem::path& path, std::vector<std::string> header) {
  open(path, std::move(header));
}
CsvWriter::~CsvWriter() = default;
CsvWriter::CsvWriter(CsvWriter&&) noexcept = default;
CsvWriter& CsvWriter::operator=(CsvWriter&&) noexcept = default;

bool CsvWriter::is_open() const { return file_ != nullptr; }

void CsvWriter::open(const std::filesystem::path& path, std::vector<std::string> header) {
  if (is_open()) throw std::logic_error("CsvWriter::open: already open");
  const std::string line = header_line(header);
  path_ = path;
  partial_ = partial_path(path);
  header_ = std::move(header);
  rows_ = 0;
  file_.reset(std::fopen(partial_.c_str(), "wb"));
  if (!file_) throw_errno(partial_, "cannot create");
  write_line(line);
}

void CsvWriter::write_line(const std::string& line) {
  if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size() ||
      std::fflush(file_.get()) != 0)
    throw_errno(partial_, "cannot write");
}

void CsvWriter::row(std::span<const CsvCell> cells) {
  if (!is_open()) throw std::logic_error("CsvWriter::row: not open");
  if (cells.size() != header_.size())
    throw std::invalid_argument(fmt::format("CsvWriter::row: {} cells for the {} columns of {}",
                                            cells.size(), header_.size(), path_.string()));
  write_line(row_line(cells));
  ++rows_;
}

void CsvWriter::row(std::span<const double> values) {
  const std::vector<CsvCell> cells(values.begin(), values.end());
  row(std::span<const CsvCell>(cells));
}

void CsvWriter::close() {
  if (!is_open()) return;
  if (std::fclose(file_.release()) != 0) throw_errno(partial_, "cannot write");
  commit_file(partial_, path_);
}

void write_csv_atomically(const std::filesystem::path& path, const std::vector<std::string>& header,
                          const std::vector<std::vector<double>>& columns) {
  if (columns.size() != header.size())
    throw std::invalid_argument(fmt::format("write_csv_atomically: {} columns for {} names in {}",
                                            columns.size(), header.size(), path.string()));
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c].size() != rows)
      throw std::invalid_argument(
          fmt::format("write_csv_atomically: column '{}' has {} rows, '{}' has {}", header[c],
                      columns[c].size(), header.front(), rows));
  std::string text = header_line(header);
  std::vector<CsvCell> cells;
  for (std::size_t r = 0; r < rows; ++r) {
    cells.clear();
    for (const auto& column : columns) cells.emplace_back(column[r]);
    text += row_line(cells);
  }
  write_text_atomically(path, text);
}

}  // namespace granmd
