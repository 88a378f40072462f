// `syncseg report stability` end to end, on one cheap case (the cases themselves are
// tools_stability_cases_test's): the table, stability.csv and stability.md written, exit 0;
// a --case that matches nothing is bad input (exit 2, one line, nothing written).

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "cli_workspace.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using syncseg_test::data_rows;
using syncseg_test::read_all;
using syncseg_test::Result;
using syncseg_test::Workspace;

TEST_CASE("report stability runs the chosen cases and writes their table as CSV and markdown") {
  const Workspace ws("report_stability");
  const Result r = ws.run("report stability --case \"edmd N = \" --out rep -q");
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("REFUSED  edmd N = 0"));
  CHECK_THAT(r.out, Contains("PASS     edmd N = 1"));
  CHECK_THAT(r.out, Contains("3 of 3 cases pass (1 refused as expected)"));
  CHECK_THAT(r.out, Contains("the full form (--full) adds the 1e+09-event run: about"));
  const auto rows = data_rows(read_all(ws.dir() / "rep" / "stability.csv"));
  REQUIRE(rows.size() == 4);  // the column row and three cases
  CHECK_THAT(rows[0], StartsWith("group,case,engine,parameters,expectation,result"));
  CHECK_THAT(rows[1], StartsWith("contacts,edmd N = 0,edmd,"));
  const std::string md = read_all(ws.dir() / "rep" / "stability.md");
  CHECK_THAT(md, StartsWith("| case | engine |"));
  CHECK(std::count(md.begin(), md.end(), '\n') == 5);  // header, rule, three rows
  CHECK_THAT(md, Contains("| edmd N = 0 | edmd |"));
  CHECK_THAT(md, Contains("refused, as expected"));
}

TEST_CASE("report stability refuses a --case that names no case, and --quick with --full, before writing") {
  const Workspace ws("report_stability_bad");
  const Result r = ws.run("report stability --case \"no such case\" --out rep -q");
  INFO(r.out << r.err);
  CHECK(r.status == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, Contains("--case: \"no such case\""));
  CHECK_FALSE(std::filesystem::exists(ws.dir() / "rep"));
  const Result none = ws.run("report -q");
  CHECK(none.status == 2);  // a report must be named
  const Result both = ws.run("report stability --quick --full --out rep -q");
  CHECK(both.status == 2);  // one form at a time
  CHECK_FALSE(std::filesystem::exists(ws.dir() / "rep"));
}
