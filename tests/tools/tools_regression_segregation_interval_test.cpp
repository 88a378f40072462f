// Regression (issue 16, item 3's sweep): observe.segregation.interval = 1e-300 (or any
// subnormal) was taken: t + interval == t, and `simulate` sampled for ever. The samples per
// run are now bounded as the invariant checks are (a million): exit 2 naming the key.

#include <catch2/catch.hpp>

#include <string>

#include "cli_workspace.hpp"

using Catch::Matchers::Contains;
using syncseg_test::Result;
using syncseg_test::Workspace;

TEST_CASE("simulate refuses a segregation interval of more than a million samples per run") {
  const Workspace ws("segregation_interval");
  for (const std::string interval : {"1e-300", "5e-324", "1e-9"}) {
    INFO(interval);
    ws.write("s.toml", "[system]\nbeads = 16\nbox = 8.0\n[run]\nt_end = 0.01\n[observe.segregation]\ninterval = " +
                           interval + "\n");
    // The old code ran for ever: bounded, so that it fails rather than hangs.
    const Result r = ws.run("simulate s.toml -q", "timeout 60");
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains("key 'observe.segregation.interval' = "));
    CHECK_THAT(r.err, Contains("(at most a million samples per run)"));
  }
}
