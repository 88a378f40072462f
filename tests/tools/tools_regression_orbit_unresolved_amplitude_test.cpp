// Regression (issue 16, item 5): `orbit --gamma 1e16` found no orbit and said "below the fold
// where the first orbits are born", and 1e14 ended in "internal error" (exit 1): at such Γ the
// flight between plates H apart is lost in the rounding of Γ sin ωt. Now orbit refuses Γ
// beyond 2^32 H up front, as simulate does, with the bound: exit 2 naming drive.amplitude.

#include <catch2/catch.hpp>

#include <string>

#include "cli_workspace.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using syncseg_test::Result;
using syncseg_test::Workspace;

TEST_CASE("orbit refuses an amplitude double precision cannot resolve against the gap") {
  const Workspace ws("orbit_unresolved_amplitude");
  for (const std::string gamma : {"1e14", "1e15", "1e16", "1e300"}) {
    INFO("--gamma " << gamma);
    const Result r = ws.run("orbit --gamma " + gamma);
    INFO(r.out << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, StartsWith("--gamma: key 'drive.amplitude' = "));
    CHECK_THAT(r.err, Contains("allowed <= 2^32 x gap.H = 2147483648"));
    CHECK(r.out.empty());
  }
}

TEST_CASE("orbit still solves at the bound, 2^32 H") {
  const Workspace ws("orbit_amplitude_at_bound");
  const Result r = ws.run("orbit --gamma 2147483648");
  INFO(r.err);
  CHECK(r.status == 0);
}
