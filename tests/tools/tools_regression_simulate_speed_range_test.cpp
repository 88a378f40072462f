// Regression (issue 16, item 3's sweep): system.initial_speed (allowed [0, 1e6] by its
// --scene-keys line) and system.roughness were checked by core only for >= 0, so 1e300 was
// taken: the collisions' times collapsed and `simulate` never advanced. The schema now checks
// both against [0, 1e6]: exit 2 naming the key.

#include <catch2/catch.hpp>

#include <string>

#include "cli_workspace.hpp"

using Catch::Matchers::Contains;
using syncseg_test::Result;
using syncseg_test::Workspace;

TEST_CASE("simulate refuses bead speeds beyond 1e6") {
  const Workspace ws("simulate_speed_range");
  for (const std::string key : {"initial_speed", "roughness"}) {
    INFO(key);
    ws.write("s.toml", "[system]\nbeads = 16\nbox = 8.0\n" + key + " = 1e300\n[run]\nt_end = 0.01\n");
    // The old code ran for ever: bounded, so that it fails rather than hangs.
    const Result r = ws.run("simulate s.toml -q", "timeout 60");
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains("s.toml:4: key 'system." + key + "' = 1e+300 is out of range: allowed [0, 1000000]"));
  }
}
