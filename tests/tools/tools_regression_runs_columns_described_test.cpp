// Regression (issue 15, the paper-scale runs CSV): phase_diagram_runs.csv's `# columns` line
// described a column `recovered_s` that the table does not have, and said nothing of the
// `knocked_off_s` it does have. Now every column of the header row is named in the line (a
// per-species column by its stem with `_s`).

#include <catch2/catch.hpp>

#include <string>

#include "cli_workspace.hpp"
#include "syncseg/tools/cli/text.hpp"

using syncseg_test::data_rows;
using syncseg_test::read_all;
using syncseg_test::Workspace;

namespace {

const char* kScene = R"(name = "columns"
[system]
beads = 60
box = 8
[grid]
frequencies = [50]
amplitudes = [0.1]
[run]
t_end = 0.4
runs = 1
[verdict]
relabellings = 19
tile = 2
[time_scales]
)";

// The value of the `# columns = ...` line.
std::string columns_line(const std::string& text) {
  const std::string key = "# columns = ";
  const auto at = text.find(key);
  REQUIRE(at != std::string::npos);
  return text.substr(at + key.size(), text.find('\n', at) - at - key.size());
}

}  // namespace

TEST_CASE("every column of the runs CSV is described in its columns line", "[tools][cli]") {
  Workspace ws("pd_columns_described");
  ws.write("columns.toml", kScene);
  const auto r = ws.run("phase-diagram columns.toml -q --no-figures --out out");
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string text = read_all(ws.dir() / "out/phase_diagram_runs.csv");
  const std::string described = columns_line(text);
  const auto header = syncseg::tools::split(data_rows(text).at(0), ',');
  CHECK(described.find("recovered_s") == std::string::npos);
  for (std::string column : header) {
    // Per-species columns (…_A, …_B) are described once, as …_s.
    if (column.size() > 2 && (column.ends_with("_A") || column.ends_with("_B")))
      column = column.substr(0, column.size() - 2) + "_s";
    INFO(column);
    CHECK(described.find(column) != std::string::npos);
  }
}
