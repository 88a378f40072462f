#include "syncseg/tools/io/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"

namespace syncseg::tools {

std::string csv_header(const Metadata& metadata, const std::vector<std::string>& columns) {
  std::string out;
  for (const auto& m : metadata) {
    out += "# " + m.key + " = " + one_line(m.value);
    if (!m.unit.empty()) out += " [" + m.unit + "]";
    out += '\n';
  }
  std::vector<std::string> names;
  for (const auto& c : columns) names.push_back(csv_field(c));
  out += join(names, ",") + '\n';
  return out;
}

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\n\r") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (const char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_field(double value) {
  if (std::isnan(value)) return "nan";
  return format_number(value);
}

CsvWriter::CsvWriter(std::filesystem::path path, const Metadata& metadata, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw RunError(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  // Large buffer: altitude records run to millions of short rows.
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
  const std::string header = csv_header(metadata, columns_);
  line_ = header;
  write_line();
  rows_ = 0;
}

CsvWriter::~CsvWriter() {
  if (file_) std::fclose(file_);
}

void CsvWriter::append(double value) { line_ += csv_field(value); }

void CsvWriter::append(std::string_view text) { line_ += csv_field(text); }

void CsvWriter::row_fields(const std::vector<std::string>& fields) {
  if (fields.size() != columns_.size()) mismatch(fields.size());
  line_ = join(fields, ",");
  line_ += '\n';
  write_line();
}

void CsvWriter::mismatch(std::size_t fields) const {
  throw std::logic_error(fmt::format("{}: a row of {} fields for {} columns", path_.string(), fields, columns_.size()));
}

void CsvWriter::write_line() {
  if (!file_) throw std::logic_error(path_.string() + ": written after close()");
  if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size())
    throw RunError(fmt::format("cannot write {}: {}", path_.string(), std::strerror(errno)));
  ++rows_;
}

void CsvWriter::close() {
  if (!file_) return;
  // Each step's errno is kept: the flush is where a full disk shows (the rows sit in the buffer).
  const bool flushed = std::fflush(file_) == 0 && std::ferror(file_) == 0;
  const int flush_error = errno;
  const bool closed = std::fclose(file_) == 0;
  const int close_error = errno;
  file_ = nullptr;
  if (!flushed || !closed) {
    const int error = flushed ? close_error : flush_error;
    throw RunError(fmt::format("cannot write {}: {}", path_.string(), std::strerror(error)));
  }
}

}  // namespace syncseg::tools
