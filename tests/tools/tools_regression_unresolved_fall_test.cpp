// Regression (issue 16, item 3): a frequency or a gap the engines cannot resolve against the
// fall across the gap was accepted: `phase-diagram` with grid.frequencies = [1e-300] never
// finished, `simulate` at drive.frequency <= 1e-12 exited 1 (the engine's own invariant
// check), and `bounce` with gap.H = 1e300 exited 1 ("contact solver gave up"). Now every
// subcommand that takes a frequency refuses them up front (core::require_resolved_fall):
// exit 2, one line naming the key and the bound.

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "cli_workspace.hpp"

using Catch::Matchers::Contains;
using syncseg_test::Result;
using syncseg_test::Workspace;

namespace {

void check_refused(const Result& r, const std::string& key, const std::string& bound) {
  INFO(r.out << r.err);
  CHECK(r.status == 2);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK_THAT(r.err, Contains(key));
  CHECK_THAT(r.err, Contains(bound));
}

}  // namespace

TEST_CASE("a frequency too low to resolve the fall across the gap is refused by every subcommand") {
  const Workspace ws("unresolved_fall_frequency");
  ws.write("slow.toml", "[drive]\nfrequency = 1e-12\n");
  for (const std::string command : {"window", "orbit", "bounce --out o", "simulate --out o", "fig3 --out o"}) {
    INFO(command);
    check_refused(ws.run(command + " slow.toml -q"), "key 'drive.frequency' = 1e-12", "2^-32 / sqrt(2 gap.H / g)");
  }
  ws.write("grid.toml", "[grid]\nfrequencies = [1e-300]\namplitudes = [0.1]\n");
  check_refused(ws.run("phase-diagram grid.toml -q --out o"), "key 'grid.frequencies' element 1 = 1e-300", "2^-32 / sqrt(2 gap.H / g)");
}

TEST_CASE("a gap whose fall spans more periods than the phase resolves is refused") {
  const Workspace ws("unresolved_fall_gap");
  ws.write("deep.toml", "[gap]\nH = 1e300\n");
  // (orbit and window refuse it too, by their pole check of (1 - eps) g / (omega^2 H), first.)
  check_refused(ws.run("bounce deep.toml -q --out o"), "key 'gap.H' = 1e+300", "(g / 2) (2^32 / f)^2");
}
