// Regression: the solver skipped the contact-free middle band only when the bead was
// more than 1e-9 (H + Γ) inside it. With g = 0 a slow bead in that margin (e.g. one left
// at the crest of the bottom plate's stroke with a tiny upward speed) crawled through it
// piece by piece: 10^4-10^7 evaluations, or ContactStatus::Exhausted after 10^5 pieces.
// Fix: the band test uses the true band Γ < z < H - Γ; a bead already within the margin
// is aimed at the band's edge itself.
#include <catch2/catch.hpp>

#include <numbers>

#include "syncseg/core/contact.hpp"

using namespace syncseg::core;

TEST_CASE("regression: a bead hovering inside the band margin is skipped in closed form") {
  // Tiny gravity: a bead left at the bottom plate's crest (z = Γ at φ = π/2) with upward
  // speed w rises by w²/(2g) = 2e-10 < the margin 1e-9 (H + Γ) and falls back after 2v/g
  // = 40 s = 2000 periods. Before the fix every half period of that was scanned: 437918
  // evaluations. The answer is well conditioned (the crest is where the plate's phase
  // error matters least): back at z = Γ at 2v/g, met by the next crest within a period.
  BeadPlateParams p;  // Γ = 0.1, f = 50, H = 0.5
  p.gravity = 1e-12;
  const ContactSolver solver(p);
  const PlateMotion m = solver.plates();
  const double phase = std::numbers::pi / 2;
  const double v = m.velocity(phase) + 2e-11;
  const Contact c = solver.first_contact({m.contact_height(Plate::Bottom, phase), v, phase});
  INFO(c.report());
  REQUIRE(c.found());
  REQUIRE(c.plate == Plate::Bottom);
  const double back = 2 * v / p.gravity;
  constexpr double kBackRel = 1e-12;  // 2v/g itself rounded, and the gap's rounding over w
  REQUIRE(c.time >= back * (1 - kBackRel));
  REQUIRE(c.time <= back + p.drive.period());
  REQUIRE(c.evaluations <= 300);  // core_contact_test's bound
}

TEST_CASE("regression: g = 0, a bead drifting slowly off the bottom plate's crest reaches the top plate") {
  // It never meets the bottom plate again (its crest is at z = Γ) and enters the top
  // plate's reach at (H - 2Γ)/v. So far ahead (3e8 s and more) the double phase ωs is
  // good to ~1e-7 rad only, so the time is checked from below only.
  BeadPlateParams p;
  p.gravity = 0.0;
  const ContactSolver solver(p);
  const PlateMotion m = solver.plates();
  const double phase = std::numbers::pi / 2;
  // w = 1e-9 cost 12994 evaluations before the fix; w = 1e-12 gave up (Exhausted).
  for (const double w : {1e-9, 1e-12}) {
    const double v = m.velocity(phase) + w;
    const Contact c = solver.first_contact({m.contact_height(Plate::Bottom, phase), v, phase});
    INFO("w=" << w << ": " << c.report());
    REQUIRE(c.found());
    REQUIRE(c.plate == Plate::Top);
    constexpr double kFarRel = 1e-9;  // the phase ωs is good to ~ωs·eps that far ahead
    constexpr int kMaxEvaluations = 300;  // core_contact_test's bound
    REQUIRE(c.time >= (p.room - 2 * p.drive.amplitude) / v * (1 - kFarRel));
    if (w == 1e-9) REQUIRE(c.evaluations <= kMaxEvaluations);
  }
}
