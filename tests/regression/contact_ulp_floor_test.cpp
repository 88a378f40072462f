// Regression: the contact solver refined every root to time_tolerance (4e-16 T) absolute.
// For a contact more than ~2 periods away that is below one ulp of s, the bracket could
// not shrink and TOMS748 spent its whole budget (200 iterations): >= 400 evaluations per
// solve instead of ~30. Fix: the bracket is final at max(time_tolerance, 2 eps |s|).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "syncseg/core/contact.hpp"

using namespace syncseg::core;

TEST_CASE("regression: a contact hundreds of periods away costs a bounded number of evaluations") {
  // Analysis bound for a smooth crossing (see core_contact_test): 8 evaluations per piece
  // for a handful of pieces plus two TOMS748 solves; 100 is ample.
  constexpr int kMaxEvaluations = 100;
  constexpr double kUlpsOfS = 4.0;  // the final bracket, in relative epsilons of s
  for (const double f : {50.0, 1e3, 1e4, 1e5}) {
    BeadPlateParams p;
    p.drive.amplitude = 0.01;
    p.drive.frequency = f;
    p.room = 2.0;
    const ContactSolver solver(p);
    // Thrown up from just above the bottom plate's reach: lands ~0.06 s later, i.e. up
    // to ~6000 periods away.
    const Contact c = solver.first_contact({0.011, 30.0, 0.3});
    INFO("f=" << f << ": " << c.report());
    REQUIRE(c.found());
    REQUIRE(c.plate == Plate::Bottom);
    // Lands while falling from z0 = 0.011 through the plate's stroke [-Γ, Γ].
    const double v0 = 30.0, z0 = 0.011, g = 980.0, amp = p.drive.amplitude;
    REQUIRE(c.time >= (v0 + std::sqrt(v0 * v0 + 2 * g * (z0 - amp))) / g);
    REQUIRE(c.time <= (v0 + std::sqrt(v0 * v0 + 2 * g * (z0 + amp))) / g);
    REQUIRE(c.evaluations <= kMaxEvaluations);
    REQUIRE(c.bracket <= std::max(ContactOptions{}.time_tolerance / f, kUlpsOfS * std::numeric_limits<double>::epsilon() * c.time));
  }
}
