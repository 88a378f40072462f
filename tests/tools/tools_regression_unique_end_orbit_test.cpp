// Regression (issue 16, found by ps_analysis's precise reference): at a unique-level end where
// the other stable orbit disappears in a grazing (not a fold), the end carries that other
// orbit, but window's JSON said orbit_branch "primary" and its text "orbit": only ends named
// OtherBranchFold were shown as the other branch's. Now every end that carries the other
// orbit (ps::WindowEnd::other_orbit) is shown so, with what happens to it there.

#include <catch2/catch.hpp>

#include <string>

#include "syncseg/ps_analysis/windows.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"

using Catch::Matchers::Contains;
using namespace syncseg;

TEST_CASE("window shows the other stable orbit at every unique-level end that carries it") {
  ps::OrbitParams p;  // regression_unique_end_kind_test's point: a grazing ends the other orbit
  p.restitution = 0.45864845985442737;
  p.room = 1.3154939116955415;
  p.frequency = 3388.460933956294;
  const ps::WindowReport r = ps::find_windows(p);
  INFO(r.report());
  REQUIRE(r.unique.size() == 2);
  REQUIRE(r.stable);

  const tools::Json born = tools::window_end_json(r.unique[0].high, p, true);
  CHECK(born.at("orbit_branch").get<std::string>() == "other");
  CHECK_THAT(born.at("orbit_label").get<std::string>(), Contains("appears here in its fold"));

  const tools::Json grazes = tools::window_end_json(r.unique[1].low, p, false);
  CHECK(grazes.at("kind").get<std::string>() == "grazing");
  CHECK(grazes.at("orbit_branch").get<std::string>() == "other");
  CHECK_THAT(grazes.at("orbit_label").get<std::string>(), Contains("disappears here as it grazes a plate"));

  // The primary's own ends stay the primary's.
  for (const ps::WindowEnd* end : {&r.stable->low, &r.stable->high, &r.unique[0].low, &r.unique[1].high}) {
    CHECK(tools::window_end_json(*end, p, end == &r.stable->high || end == &r.unique[1].high)
              .at("orbit_branch")
              .get<std::string>() == "primary");
    CHECK(tools::orbit_label(*end, false) == "orbit");
  }
}
