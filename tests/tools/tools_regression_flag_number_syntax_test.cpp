// Regression (issue 16, item 5): a number flag was read by CLI11's own rules, not a scene's:
// "-f 016", "-f .5", "-f 16." and "-f 0x1p4" were taken as numbers that a scene file refuses
// (TOML), and "-f 1_6" or "-f 0o20", which a scene reads as 16, were refused. Now a flag's
// number is read as a scene file reads it (toml++), and refused in the scene's form: the flag
// as the origin, then what is wrong.

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "cli_workspace.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using syncseg_test::Result;
using syncseg_test::Workspace;

TEST_CASE("a number flag TOML does not read as a number is refused, naming the flag") {
  const Workspace ws("flag_number_refused");
  for (const std::string value : {"016", ".5", "16.", "0x1p4", "16f", "1__6"}) {
    INFO("-f " << value);
    const Result r = ws.run("orbit -f " + value);
    INFO(r.out << r.err);
    CHECK(r.status == 2);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK_THAT(r.err, StartsWith("--frequency: " + value + " is not a number as a scene file writes one"));
  }
  const Result integer = ws.run("bounce --periods 1e3 -q");
  INFO(integer.err);
  CHECK(integer.status == 2);
  CHECK_THAT(integer.err, StartsWith("--periods: 1e3 is not an integer as a scene file writes one"));
}

TEST_CASE("a number flag reads as the same value in a scene file") {
  const Workspace ws("flag_number_as_scene");
  for (const std::string value : {"16", "16.0", "1.6e1", "1_6", "0x10", "0o20", "0b10000", "+16"}) {
    INFO("-f " << value);
    const Result r = ws.run("orbit -f " + value);
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK_THAT(r.out, Contains(", f = 16,"));
  }
  // A list's items each, as in a scene's list.
  const Result list = ws.run("orbit --eps 0.5,8e-1");
  INFO(list.err);
  CHECK(list.status == 0);
  CHECK_THAT(list.out, Contains("species B (ε = 0.8)"));
}
