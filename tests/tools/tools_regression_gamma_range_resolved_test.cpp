// Regression (issue 16, item 3's sweep): a Γ range reaching beyond 2^32 x gap.H, which core
// refuses mid-run, ended in "internal error" (exit 1): the window search, which solves for
// orbits up to twice window.gamma_high (gap.H = 1e-300 with the default gamma_high = 1, or
// gamma_high = 1e300; window, windows-map, fig3), and fig3's histogram.gamma_high = 1e300.
// Now the scene refuses the range's top up front with the bound.

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "cli_workspace.hpp"

using Catch::Matchers::Contains;
using syncseg_test::Result;
using syncseg_test::Workspace;

TEST_CASE("a window search beyond what double precision resolves against the gap is refused up front") {
  const Workspace ws("window_search_reach");
  ws.write("tiny_gap.toml", "[gap]\nH = 1e-300\n");
  ws.write("huge_high.toml", "[window]\ngamma_high = 1e300\n");
  for (const std::string command : {"window", "windows-map --out o", "fig3 --out o"})
    for (const std::string scene : {"tiny_gap.toml", "huge_high.toml"}) {
      INFO(command << " " << scene);
      const Result r = ws.run(command + " " + scene + " -q");
      INFO(r.out << r.err);
      CHECK(r.status == 2);
      CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
      if (scene == "tiny_gap.toml") {
        // Since the fall across the gap is checked (regression_unresolved_fall), a gap whose
        // fall is far shorter than the period's resolution is refused before the Γ range.
        CHECK_THAT(r.err, Contains("key 'gap.H' = 1e-300"));
        CHECK_THAT(r.err, Contains("(g / 2) (2^-32 / f)^2"));
        continue;
      }
      CHECK_THAT(r.err, Contains("key 'window.gamma_high'"));
      CHECK_THAT(r.err, Contains(" x gap.H = "));
    }
}

TEST_CASE("fig3's histogram beyond what double precision resolves against the gap is refused up front") {
  const Workspace ws("histogram_reach");
  ws.write("s.toml", "[histogram]\ngamma_high = 1e300\n");
  const Result r = ws.run("fig3 s.toml -q --out o");
  INFO(r.out << r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("s.toml:2: key 'histogram.gamma_high' = 1e+300 is out of range: allowed <= 2^32 x gap.H"));
}

TEST_CASE("a search up to the bound still runs") {
  const Workspace ws("window_search_at_reach");
  // 2^31 x 0.5 = 2^30: the largest gamma_high gap.H = 0.5 allows.
  ws.write("at.toml", "[window]\ngamma_high = 1073741824.0\n[attractor]\nenabled = false\n");
  const Result r = ws.run("window at.toml -q");
  INFO(r.err);
  CHECK(r.status == 0);
}
