#pragma once
// A CSV the tools wrote (`# key = value` lines, a header row, data rows) as rows of
// (column name -> field), for the end-to-end tests that look at columns by name.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "cli_workspace.hpp"
#include "syncseg/tools/cli/text.hpp"

namespace syncseg_test {

using CsvRow = std::map<std::string, std::string>;

inline std::vector<CsvRow> csv_table(const std::filesystem::path& path) {
  const auto rows = data_rows(read_all(path));
  std::vector<CsvRow> out;
  if (rows.empty()) return out;
  const auto header = syncseg::tools::split(rows[0], ',');
  for (std::size_t k = 1; k < rows.size(); ++k) {
    const auto fields = syncseg::tools::split(rows[k], ',');
    CsvRow row;
    for (std::size_t c = 0; c < header.size() && c < fields.size(); ++c) row[header[c]] = fields[c];
    out.push_back(row);
  }
  return out;
}

}  // namespace syncseg_test
