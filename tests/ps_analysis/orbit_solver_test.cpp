// all_orbits: every solution of the period-1 equations, checked against core's engine
// (which must repeat every admissible orbit), against an independent NLopt multistart
// search, against GSL's polish, and for admissibility against brute-force flight scans.
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ps_analysis/global_residual_search.hpp"
#include "ps_analysis/support.hpp"
#include "syncseg/core/contact.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

// One period of core's engine repeats an exact orbit to ~1e-13 relative (its impact
// times are good to ~4e-16 T); the brief's bar is 1e-10.
constexpr double kRepeatTol = 1e-10;
// An orbit's error in scaled (V/Γω, φ) units is about its scaled residual; 4x margin.
constexpr double kOrbitErrorFactor = 4.0;
// NLopt stops at a residual of 1e-9 (its tolerance); near a simple root the position
// error is of that order over the local slope, so 1e-6 identifies the same solution.
constexpr double kSameSolution = 1e-6;
// NLopt multistart: a 12x12 grid of starts over (φ1, T1) — 2 to 4 solutions to find.
constexpr int kStarts = 144;
// GSL's polish starts at the orbit and ends at a residual of a few ulps; the shift is
// the two routes' disagreement, ~1e-14 at simple roots (1e-10 leaves room near folds).
constexpr double kPolishResidual = 1e-14;
constexpr double kPolishShift = 1e-10;
// The TOMS748 root in T1 to 1e-15 T gives residuals ~1e-14 (the 2x2 solve's rounding).
constexpr double kOrbitResidual = 1e-12;

struct Case {
  double eps, gravity, frequency;
};

const std::vector<Case> kCases = {{0.5, 980.0, 50.0}, {0.8, 980.0, 50.0}, {0.5, 0.0, 50.0},
                                  {0.8, 0.0, 50.0},   {0.5, 980.0, 200.0}};
const std::vector<double> kGammas = {0.03, 0.06, 0.1, 0.2, 0.25};

OrbitParams params_of(const Case& c) {
  OrbitParams p;
  p.restitution = c.eps;
  p.gravity = c.gravity;
  p.frequency = c.frequency;
  p.room = 0.5;
  return p;
}

}  // namespace

TEST_CASE("every admissible orbit from all_orbits is repeated by core's engine", "[orbit_solver]") {
  int admissible = 0, rejected = 0;
  double worst_stable = 0.0, worst_unstable = 0.0;
  for (const auto& c : kCases)
    for (const double gamma : kGammas) {
      const OrbitParams p = params_of(c);
      const OrbitSet set = all_orbits(p, gamma);
      for (const auto& o : set.orbits) {
        INFO("eps " << c.eps << " g " << c.gravity << " f " << c.frequency << " Gamma " << gamma << ": "
                    << o.orbit.report() << "; " << o.admissibility.report());
        const test::Repeat r = test::engine_repeat(p, gamma, o.orbit.V, o.orbit.phi1);
        if (o.admissible()) {
          ++admissible;
          // An orbit's own small error (about its scaled residual, ~1e-12 near T1 = T/2
          // where the family's 2x2 system is ill-conditioned) shows up in one period
          // multiplied by |D - I|, large for strongly unstable orbits (|D| ~ 1e3). Stable
          // orbits are held to the plain 1e-10 bar.
          Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
          S(0, 0) = gamma * p.omega();
          const double amplification = 1.0 + (S.inverse() * o.D * S).norm();
          const double allowed =
              o.stable() ? kRepeatTol : kRepeatTol + kOrbitErrorFactor * std::max(o.residual, 1e-14) * amplification;
          CHECK(r.ok);
          CHECK(r.dV <= allowed);
          CHECK(r.dphi <= allowed);
          worst_stable = std::max(worst_stable, o.stable() ? std::max(r.dV, r.dphi) : 0.0);
          worst_unstable = std::max(worst_unstable, o.stable() ? 0.0 : std::max(r.dV, r.dphi));
        } else {
          // A rejected solution is not a motion of the bead: the engine does not repeat it.
          ++rejected;
          CHECK_FALSE((r.ok && r.dV <= 1e-6 && r.dphi <= 1e-6));
        }
      }
    }
  CHECK(admissible >= 40);
  CHECK(rejected >= 3);
  WARN("engine repeat: worst stable orbit " << worst_stable << ", worst unstable orbit " << worst_unstable);
}

TEST_CASE("all_orbits and the NLopt multistart search find the same solutions", "[orbit_solver]") {
  for (const auto& c : kCases)
    for (const double gamma : kGammas) {
      const OrbitParams p = params_of(c);
      const OrbitSet set = all_orbits(p, gamma);
      const std::vector<Orbit> other = test::global_residual_search(p, gamma, kStarts);
      INFO("eps " << c.eps << " g " << c.gravity << " f " << c.frequency << " Gamma " << gamma << ":\n"
                  << set.report());
      CHECK(set.orbits.size() == other.size());
      auto matches = [&](const Orbit& a, const Orbit& b) {
        return test::circular_distance(a.phi1, b.phi1) <= kSameSolution &&
               std::abs(a.T1 - b.T1) <= kSameSolution * p.period();
      };
      for (const auto& o : set.orbits) {
        const bool found = std::any_of(other.begin(), other.end(), [&](const Orbit& x) { return matches(o.orbit, x); });
        INFO("missing from NLopt: " << o.orbit.report());
        CHECK(found);
      }
      for (const auto& x : other) {
        const bool found =
            std::any_of(set.orbits.begin(), set.orbits.end(), [&](const OrbitInfo& o) { return matches(o.orbit, x); });
        INFO("missing from all_orbits: " << x.report());
        CHECK(found);
      }
    }
}

TEST_CASE("the known orbit counts: none below the fold, two above it, four at large Γ", "[orbit_solver]") {
  // Γ_min ≈ 0.0525 for species A at f = 50 (README); the asymmetric pair appears above
  // Γ ≈ 0.233 (the other branch's fold).
  OrbitParams p;
  CHECK(all_orbits(p, 0.03).orbits.empty());
  CHECK(all_orbits(p, 0.0).orbits.empty());  // plates at rest: no periodic motion
  CHECK(all_orbits(p, 0.1).orbits.size() == 2);
  CHECK(all_orbits(p, 0.25).orbits.size() == 4);
  // g = 0, Γ > Γ_max: the two symmetric orbits plus the asymmetric mirror pair.
  p.gravity = 0.0;
  const OrbitSet s = all_orbits(p, 0.2);
  REQUIRE(s.orbits.size() == 4);
  int on_line = 0;
  for (const auto& o : s.orbits) on_line += o.symmetric_line ? 1 : 0;
  CHECK(on_line == 2);
  // The mirror pair: T1 ↔ T2.
  CHECK(s.orbits.front().orbit.T1 == Approx(s.orbits.back().orbit.T2).epsilon(1e-12));
}

TEST_CASE("GSL's polish agrees with the family route, residuals are at round-off", "[orbit_solver]") {
  for (const auto& c : kCases)
    for (const double gamma : kGammas) {
      const OrbitParams p = params_of(c);
      const OrbitSet set = all_orbits(p, gamma);
      double largest = 0.0;
      for (const auto& o : set.orbits) {
        INFO(o.orbit.report());
        CHECK(o.polish_residual >= 0.0);
        CHECK(o.polish_residual <= kPolishResidual);
        CHECK(o.polish_shift <= kPolishShift);
        CHECK(o.residual <= kOrbitResidual);
        largest = std::max(largest, o.residual);
      }
      CHECK(set.max_residual == largest);
    }
  OrbitSolverOptions no_polish;
  no_polish.polish = false;
  const OrbitSet s = all_orbits(OrbitParams{}, 0.1, no_polish);
  REQUIRE_FALSE(s.orbits.empty());
  for (const auto& o : s.orbits) CHECK(o.polish_residual == -1.0);
}

TEST_CASE("OrbitInfo: D, multipliers, counts and recovery time are consistent", "[orbit_solver]") {
  const OrbitParams p;
  const OrbitSet set = all_orbits(p, 0.25);
  std::size_t adm = 0, stable = 0;
  for (const auto& o : set.orbits) {
    adm += o.admissible() ? 1 : 0;
    stable += (o.admissible() && o.stable()) ? 1 : 0;
    CHECK(o.multipliers.trace == Approx(o.D.trace()).epsilon(1e-14));
    CHECK(o.stable() == (o.multipliers.max_modulus < 1.0));
    if (o.stable()) CHECK(o.recovery_time == Approx(p.period() / std::log(1.0 / o.multipliers.max_modulus)));
    else CHECK(std::isinf(o.recovery_time));
  }
  CHECK(set.admissible_count() == adm);
  CHECK(set.stable_count() == stable);
  CHECK(set.report().find("4 solutions") != std::string::npos);
}

TEST_CASE("admissibility: a solution whose flight crosses a plate is rejected by both checks", "[orbit_solver]") {
  // Γ = 0.25, species A: one algebraic solution (T1 ≈ 0.507 T) has an ascent that passes
  // through the top plate before the "top impact" the equations assume.
  const OrbitParams p;
  const double gamma = 0.25;
  const OrbitSet set = all_orbits(p, gamma);
  REQUIRE(set.orbits.size() == 4);
  int bad = 0;
  for (const auto& o : set.orbits) {
    const Orbit& x = o.orbit;
    // Brute force: the plain gap formulas on a fine grid along both flights.
    constexpr int kSamples = 20000;
    const double up = test::sampled_min_gap(p, gamma, gamma * std::sin(x.phi1), x.w1, x.phi1, x.T1, kSamples);
    const double down =
        test::sampled_min_gap(p, gamma, p.room + gamma * std::sin(x.phi2), x.w2, x.phi2, x.T2, kSamples);
    const double least = std::min(up, down);
    INFO(x.report() << "; " << o.admissibility.report() << "; sampled least gap " << least);
    CHECK(o.admissibility.approach_bottom > 0.0);
    if (!o.admissible()) {
      ++bad;
      // The ascent rises through the top plate (negative clearance), turns, and meets the
      // top plate again from above: the "top impact" of the equations recedes from it.
      CHECK(o.admissibility.approach_top < 0.0);
      CHECK(o.admissibility.clearance < 0.0);
      CHECK_FALSE(o.admissibility.solver_agrees);
      CHECK(least < 0.0);
      // The sampled minimum approaches the exact one from above (grid spacing T/20000).
      CHECK(least >= o.admissibility.clearance);
      CHECK(least <= o.admissibility.clearance * (1.0 - 1e-3));
      // core's contact solver finds the first contact on the top plate early.
      const core::ContactSolver solver(p.at(gamma));
      const core::Contact c = solver.first_contact({gamma * std::sin(x.phi1), x.w1, x.phi1});
      REQUIRE(c.found());
      CHECK(c.time < x.T1 * (1.0 - 1e-3));
    } else {
      CHECK(o.admissibility.approach_top > 0.0);
      CHECK(o.admissibility.solver_agrees);
      CHECK(o.admissibility.clearance > 0.0);
      CHECK(least > 0.0);
    }
  }
  CHECK(bad == 1);
}

TEST_CASE("flight_clearance: a hand-computed parabola under still plates", "[orbit_solver]") {
  // Γ = 0: the gaps are z(s) and H - z(s); only the top gap has an interior minimum, at
  // the apex s = v/g, where it is H - z0 - v²/(2g).
  const core::PlateMotion still{0.0, 2.0 * std::numbers::pi * 50.0, 0.5};
  const double g = 980.0, z0 = 0.1, v = 2.0;
  const core::FlightGap gap(still, g, {z0, v, 0.3});
  const double apex = v / g;
  CHECK(flight_clearance(gap, 5.0 * apex) == Approx(0.5 - z0 - v * v / (2 * g)).epsilon(1e-14));
  CHECK(std::isinf(flight_clearance(gap, 0.5 * apex)));  // the apex is not reached
  // A descending bead has no interior minimum of either gap.
  const core::FlightGap falling(still, g, {0.4, -1.0, 0.0});
  CHECK(std::isinf(flight_clearance(falling, 1e-3)));
}

TEST_CASE("all_orbits and global_residual_search reject bad input naming the key", "[orbit_solver][errors]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto key_of = [](auto&& call) -> std::string {
    try {
      call();
    } catch (const core::ParameterError& e) {
      return e.name();
    }
    return "(no throw)";
  };
  auto with = [](auto change) {
    OrbitParams p;
    change(p);
    return p;
  };
  struct Bad {
    std::string key;
    OrbitParams p;
  };
  const std::vector<Bad> bad = {
      {"restitution", with([](OrbitParams& p) { p.restitution = 1.0; })},
      {"restitution", with([](OrbitParams& p) { p.restitution = -0.2; })},
      {"restitution", with([&](OrbitParams& p) { p.restitution = nan; })},
      {"gap.H", with([](OrbitParams& p) { p.room = 0.0; })},
      {"gap.H", with([](OrbitParams& p) { p.room = -0.5; })},
      {"drive.frequency", with([](OrbitParams& p) { p.frequency = 0.0; })},
      {"drive.frequency", with([&](OrbitParams& p) { p.frequency = nan; })},
      {"gravity", with([](OrbitParams& p) { p.gravity = -980.0; })},
  };
  for (const auto& b : bad) {
    CHECK(key_of([&] { all_orbits(b.p, 0.1); }) == b.key);
    CHECK(key_of([&] { test::global_residual_search(b.p, 0.1, 4); }) == b.key);
  }
  CHECK(key_of([&] { all_orbits(OrbitParams{}, -0.1); }) == "drive.amplitude");
  CHECK(key_of([&] { all_orbits(OrbitParams{}, nan); }) == "drive.amplitude");
  OrbitSolverOptions o;
  o.grid = 15;
  CHECK(key_of([&] { all_orbits(OrbitParams{}, 0.1, o); }) == "orbit_solver.grid");
  o = {};
  o.time_tolerance = 0.0;
  CHECK(key_of([&] { all_orbits(OrbitParams{}, 0.1, o); }) == "orbit_solver.time_tolerance");
  o = {};
  o.edge = 0.1;
  CHECK(key_of([&] { all_orbits(OrbitParams{}, 0.1, o); }) == "orbit_solver.edge");
  o = {};
  o.edge = nan;
  CHECK(key_of([&] { all_orbits(OrbitParams{}, 0.1, o); }) == "orbit_solver.edge");
}
