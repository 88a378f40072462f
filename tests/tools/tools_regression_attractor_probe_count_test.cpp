// Regression (issue 16, item 3's sweep): a tiny attractor.probe_step overflowed the probe
// count, an int (1e-300 made ceil(width / step) ~ 1e299: undefined, in practice 2 probes,
// and a wrong unique-attractor window with exit 0). Now the count is bounded by
// ps::kMaxAttractorProbes: the scene refuses the step up front naming the bound, and
// unique_attractor_window refuses it too.

#include <catch2/catch.hpp>

#include <string>

#include "cli_workspace.hpp"
#include "syncseg/core/params.hpp"
#include "syncseg/ps_analysis/basin.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;
using syncseg_test::Result;
using syncseg_test::Workspace;

TEST_CASE("window refuses a probe step that would take more probes than the bound") {
  const Workspace ws("probe_count");
  for (const std::string step : {"1e-300", "5e-324"}) {
    INFO("probe_step = " << step);
    ws.write("s.toml", "[attractor]\nprobe_step = " + step + "\n");
    const Result r = ws.run("window s.toml -q");
    INFO(r.out << r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, StartsWith("s.toml:2: key 'attractor.probe_step' = " ));
    CHECK_THAT(r.err, Contains("over at most 1e+06 probes"));
  }
}

TEST_CASE("unique_attractor_window refuses a probe count beyond the bound") {
  ps::OrbitParams p;
  const ps::WindowReport windows = ps::find_windows(p);
  REQUIRE_FALSE(windows.unique.empty());
  CHECK_THROWS_AS(ps::unique_attractor_window(p, windows, {}, 1e-300), core::ParameterError);
}
