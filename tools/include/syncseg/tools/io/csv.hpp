#pragma once
// CSV output: `# key = value [unit]` header lines, one row of column names, then data.
//
//   # program = syncseg 0.1.0
//   # drive.amplitude = 0.1 [bead diameters]
//   t,bead,species,z
//   0,0,A,0.2713
//
// Numbers are written in the shortest form that reads back to the same double; text
// fields are quoted only when they contain a comma, a quote or a line break.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "syncseg/tools/io/metadata.hpp"

namespace syncseg::tools {

/// The header block (metadata lines and the column row), each line ending in '\n'.
std::string csv_header(const Metadata& metadata, const std::vector<std::string>& columns);

/// One field as it appears in a row.
std::string csv_field(std::string_view text);
std::string csv_field(double value);

class CsvWriter {
 public:
  /// Creates (truncates) `path` and writes the header; throws RunError when it cannot.
  CsvWriter(std::filesystem::path path, const Metadata& metadata, std::vector<std::string> columns);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  /// One data row; the number of fields must match the columns (std::logic_error).
  template <class... Fields>
  void row(const Fields&... fields) {
    if (sizeof...(Fields) != columns_.size()) mismatch(sizeof...(Fields));
    line_.clear();
    bool first = true;
    ((append_separator(first), append(fields)), ...);
    line_ += '\n';
    write_line();
  }

  /// A row of fields each already formatted by csv_field (for rows whose width is known
  /// only at run time); the count must match the columns (std::logic_error).
  void row_fields(const std::vector<std::string>& fields);

  /// Flush and close; throws RunError if anything failed to reach the file.
  void close();
  std::int64_t rows() const noexcept { return rows_; }
  const std::filesystem::path& path() const noexcept { return path_; }

 private:
  void append_separator(bool& first) {
    if (!first) line_ += ',';
    first = false;
  }
  void append(double value);
  void append(std::string_view text);
  void append(const std::string& text) { append(std::string_view(text)); }
  void append(const char* text) { append(std::string_view(text)); }
  template <class Int, std::enable_if_t<std::is_integral_v<Int>, int> = 0>
  void append(Int value) {
    line_ += std::to_string(value);
  }
  [[noreturn]] void mismatch(std::size_t fields) const;
  void write_line();

  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::FILE* file_ = nullptr;
  std::string line_;
  std::int64_t rows_ = 0;
};

}  // namespace syncseg::tools
