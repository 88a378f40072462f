// Plate kinematics and the (cycle, fraction) clock.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "syncseg/core/constants.hpp"
#include "syncseg/core/plates.hpp"

using namespace syncseg::core;

namespace {
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

TEST_CASE("plates: Instant keeps its fraction from 0 up to 1 and adds periods exactly") {
  // plus_periods splits dt into whole periods (exact) and a fraction (one rounding).
  constexpr double kFracTol = 4 * kEps;  // two roundings of numbers below 2
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> frac(0.0, 1.0), dt(-1e6, 1e6), small(-3.0, 3.0);
  for (int i = 0; i < 20000; ++i) {
    const Instant a{std::int64_t(rng() % 2000000) - 1000000, frac(rng)};
    const double d = (i % 2) ? dt(rng) : small(rng);
    const Instant b = a.plus_periods(d);
    INFO("a = (" << a.cycle << ", " << a.fraction << ") dt = " << d);
    REQUIRE(b.fraction >= 0.0);
    REQUIRE(b.fraction < 1.0);
    // The difference comes back to within the rounding of the fraction part of dt.
    REQUIRE(std::abs(periods_between(a, b) - d) <= kFracTol * (1.0 + std::abs(d - std::floor(d))) +
                                                       kEps * std::abs(d));
    REQUIRE((d > 0) == (a < b));
  }
  // Landing exactly on a whole period carries into the cycle.
  const Instant c{5, 0.75};
  const Instant d = c.plus_periods(0.25);
  CHECK(d.cycle == 6);
  CHECK(d.fraction == 0.0);
  // Negative steps borrow.
  const Instant e = c.plus_periods(-0.875);
  CHECK(e.cycle == 4);
  CHECK(e.fraction == 0.875);
  // A fraction that would round up to 1 stays below 1.
  const Instant f = Instant{0, std::nextafter(1.0, 0.0)}.plus_periods(1e-300);
  CHECK(f.fraction < 1.0);
}

TEST_CASE("plates: phase stays accurate after very many periods") {
  // t = (cycle + fraction) T: the phase is 2π·fraction whatever the cycle count.
  constexpr double kPhaseTol = 4 * kEps * kTwoPi;
  const Instant late{1000000000, 0.25};
  CHECK(late.phase() == Approx(std::numbers::pi / 2).margin(kPhaseTol));
  const Instant later = late.plus_periods(1e6 + 0.125);
  CHECK(later.cycle == 1001000000);
  CHECK(later.phase() == Approx(0.375 * kTwoPi).margin(kPhaseTol));
  CHECK(periods_between(late, later) == Approx(1e6 + 0.125).epsilon(kEps * 4));
}

TEST_CASE("plates: from_phase inverts phase()") {
  constexpr double kPhaseTol = 8 * kEps * kTwoPi;  // division by 2π and the reduction
  for (const double phi : {0.0, 0.1, 3.0, 6.28, -0.5, -7.0, 100.0, 12.566370614359172}) {
    const Instant t = Instant::from_phase(phi, 3);
    INFO("phi = " << phi);
    CHECK(t.fraction >= 0.0);
    CHECK(t.fraction < 1.0);
    // Same plate phase modulo 2π...
    CHECK(std::abs(std::remainder(t.phase() - phi, kTwoPi)) <= kPhaseTol * (1 + std::abs(phi)));
    // ...and the right number of whole periods after cycle 3.
    CHECK(std::abs(periods_between(Instant{3, 0.0}, t) * kTwoPi - phi) <= kPhaseTol * (1 + std::abs(phi)));
  }
}

TEST_CASE("plates: contact heights, velocity and acceleration are consistent") {
  PlateMotion m;
  m.amplitude = 0.13;
  m.omega = 2 * std::numbers::pi * 37.0;
  m.room = 0.7;
  constexpr double kRel = 1e-15;      // one subtraction of O(1) numbers
  constexpr double kAbs = 1e-17;      // Γ sin φ evaluated twice the same way: rounding of 0.13
  // Central differences in phase: error ~ h² Γω³/6 relative plus rounding ~eps/h.
  constexpr double kH = 1e-5;        // phase step
  constexpr double kDiffRel = 1e-8;  // covers both error terms at this step
  for (double phi = -1.0; phi < 7.5; phi += 0.173) {
    INFO("phi = " << phi);
    CHECK(m.contact_height(Plate::Top, phi) - m.contact_height(Plate::Bottom, phi) == Approx(m.room).epsilon(kRel));
    CHECK(m.contact_height(Plate::Bottom, phi) == Approx(m.amplitude * std::sin(phi)).margin(kAbs));
    const double dz = (m.contact_height(Plate::Bottom, phi + kH) - m.contact_height(Plate::Bottom, phi - kH)) /
                      (2 * kH / m.omega);
    CHECK(dz == Approx(m.velocity(phi)).margin(kDiffRel * m.amplitude * m.omega));
    const double dv = (m.velocity(phi + kH) - m.velocity(phi - kH)) / (2 * kH / m.omega);
    CHECK(dv == Approx(m.acceleration(phi)).margin(kDiffRel * m.amplitude * m.omega * m.omega));
  }
  BeadPlateParams p;
  const PlateMotion q = PlateMotion::of(p);
  CHECK(q.amplitude == p.drive.amplitude);
  CHECK(q.omega == p.drive.omega());
  CHECK(q.room == p.room);
  CHECK(std::string(to_string(Plate::Bottom)) == "bottom");
  CHECK(std::string(to_string(Plate::Top)) == "top");
}
