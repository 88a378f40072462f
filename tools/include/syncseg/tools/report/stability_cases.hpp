#pragma once
// The stiff and extreme cases of `syncseg report stability` (issue 17), as data: each case
// names its engine, its parameters, what should happen and why, and a function that runs it
// through the libraries' public APIs and checks the outcome. The report and the tests
// (tests/tools/tools_stability_cases_test.cpp) run the same functions.
//
// A case passes when it does what its expectation says; a case the libraries cannot resolve
// must be refused (a core::ParameterError whose message names the bound): that is a pass,
// shown as "refused". It fails if it runs out of its event budget (it would spin), takes
// longer than its time budget, returns NaN, lets beads overlap or cross a plate, or misses
// an event.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace syncseg::tools::stability {

enum class Engine : std::uint8_t {
  Core,  ///< core::BounceEngine, one bead
  Ps,    ///< ps_analysis: orbits, windows, multipliers
  Edmd   ///< edmd::Simulation, many beads
};
const char* to_string(Engine e) noexcept;

enum class Status : std::uint8_t {
  Pass,     ///< did what the expectation says
  Refused,  ///< refused with a message that names the bound, as the expectation says (a pass)
  Fail      ///< anything else
};
const char* to_string(Status s) noexcept;

/// What one case did. Numbers a case does not measure are NaN (shown as "-").
struct Outcome {
  Status status = Status::Fail;
  double value = 0.0;           ///< the case's measured quantity, named in `message`
  double error = 0.0;           ///< the achieved error the engine reports (or the case measures)
  double condition = 0.0;       ///< a condition number, where the case has one
  double seconds = 0.0;         ///< wall time
  std::int64_t events = 0;      ///< events processed (impacts, collisions, cell crossings, ...)
  std::string message;          ///< what happened, in words
  bool passed() const noexcept { return status != Status::Fail; }
  std::string report() const;
};

struct Case {
  std::string group;        ///< the family it belongs to (one test case each): "restitution", "drive", ...
  std::string name;         ///< e.g. "core eps = 0"
  Engine engine = Engine::Core;
  std::string parameters;   ///< the parameters, in words
  std::string expectation;  ///< what should happen and why
  double time_budget = 0.0; ///< seconds (Release, 2 cores); beyond it the case fails
  /// Only in the full form (`--full`): too slow for the default report and for CI.
  bool full_only = false;
  std::function<Outcome()> run;
  /// A case the libraries must refuse: its expectation says so first.
  bool must_refuse() const { return expectation.rfind("refused", 0) == 0; }
};

/// Every case, in report order (the full-only ones included, marked).
const std::vector<Case>& cases();

/// Run one case: time it, turn an unexpected exception into a Fail naming it, fail a NaN
/// value or error, and fail a case over its time budget times `budget_scale` (the budgets
/// are for Release builds: a sanitized or debug build is slower).
Outcome run_case(const Case& c, double budget_scale = 1.0);

/// The cases of one group (for the tests).
std::vector<const Case*> cases_in(const std::string& group, bool include_full_only = false);

/// Events of the full form's long run, and of the default form's and the long test's.
inline constexpr std::int64_t kFullLongRunEvents = 1'000'000'000;
inline constexpr std::int64_t kLongRunEvents = 10'000'000;
/// The long run with `events` events: elastic beads between standing plates (energy exact to
/// rounding), invariants checked in chunks.
Outcome long_run(std::int64_t events);

}  // namespace syncseg::tools::stability
