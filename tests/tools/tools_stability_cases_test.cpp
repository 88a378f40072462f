// The stiff and extreme cases of `syncseg report stability` (issue 17), run through the same
// case functions as the report (tools/report/stability_cases.hpp): one test case per group.
// Each case must pass, and a case whose expectation is a refusal must be refused (a
// core::ParameterError naming its bound), not run, not fail. The labelled-long test runs
// 1e7 events; the 1e9-event run (about 20 min) is the full report's and the one test
// labelled `full`, which CI leaves out (ctest -L full runs it).

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <string>

#include "syncseg/tools/report/stability_cases.hpp"

using namespace syncseg::tools::stability;

namespace {

// The cases' time budgets are for Release builds; ASan + UBSan at -O1 (and a debug build)
// run several times slower.
#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
constexpr double kBudgetScale = 10.0;
#else
constexpr double kBudgetScale = 1.0;
#endif

const std::set<std::string> kGroups = {"restitution", "drive", "scales", "grazing", "late-times", "multipliers",
                                       "contacts", "long"};

void check_group(const std::string& group) {
  const auto list = cases_in(group);
  REQUIRE_FALSE(list.empty());
  for (const Case* c : list) {
    const Outcome o = run_case(*c, kBudgetScale);
    INFO(c->name << " (" << c->parameters << "): expected " << c->expectation << "; " << o.report());
    CHECK(o.passed());
    CHECK(o.status == (c->must_refuse() ? Status::Refused : Status::Pass));
    if (o.status == Status::Pass) {
      CHECK(std::isfinite(o.value));
      CHECK(std::isfinite(o.error));
    }
  }
}

}  // namespace

TEST_CASE("every stability case belongs to a tested group, with a unique name and an expectation") {
  std::set<std::string> names;
  for (const auto& c : cases()) {
    INFO(c.name);
    CHECK(kGroups.count(c.group) == 1);
    CHECK(names.insert(c.name).second);
    CHECK_FALSE(c.expectation.empty());
    CHECK(c.time_budget > 0.0);
    CHECK(c.run);
  }
}

TEST_CASE("a case that throws, returns NaN or overruns its time budget fails") {
  Case throws{"x", "throws", Engine::Core, "", "runs", 10.0, false, [] () -> Outcome { throw std::runtime_error("boom"); }};
  CHECK(run_case(throws).status == Status::Fail);
  Case nan_value{"x", "nan", Engine::Core, "", "runs", 10.0, false, [] {
                   Outcome o;
                   o.status = Status::Pass;
                   o.value = std::nan("");
                   return o;
                 }};
  CHECK(run_case(nan_value).status == Status::Fail);
  Case slow{"x", "slow", Engine::Core, "", "runs", -1.0, false, [] {
              Outcome o;
              o.status = Status::Pass;
              return o;
            }};
  CHECK(run_case(slow).status == Status::Fail);  // over its (negative) time budget
}

TEST_CASE("stability: restitution at 0, 1e-6, 1 - 1e-9 and 1, plates and pairs") { check_group("restitution"); }

TEST_CASE("stability: Gamma to 0, and Gamma omega^2 / g at 1 - 1e-9, 1 and 1 + 1e-9") { check_group("drive"); }

TEST_CASE("stability: f from 1e-12 to 1e12, H from 1e-6 to 10, g = 0") { check_group("scales"); }

TEST_CASE("stability: flights that graze a plate, by 1e-9 and 1e-12 of H and at a window grazing end") { check_group("grazing"); }

TEST_CASE("stability: late times keep the plate phase to rounding") { check_group("late-times"); }

TEST_CASE("stability: multipliers near plus or minus 1 are flagged ill-conditioned") { check_group("multipliers"); }

TEST_CASE("stability: near-simultaneous events, the densest placement, N = 0, 1 and 2") { check_group("contacts"); }

TEST_CASE("stability: a run of 1e7 events keeps energy and invariants", "[long]") { check_group("long"); }

TEST_CASE("stability: a run of 1e9 events keeps energy and invariants", "[full]") {
  std::size_t full_only = 0;
  for (const Case* c : cases_in("long", true)) {
    if (!c->full_only) continue;
    ++full_only;
    const Outcome o = run_case(*c, kBudgetScale);
    INFO(c->name << " (" << c->parameters << "): expected " << c->expectation << "; " << o.report());
    CHECK(o.status == Status::Pass);
    CHECK(o.events >= kFullLongRunEvents);
  }
  CHECK(full_only == 1);
}
