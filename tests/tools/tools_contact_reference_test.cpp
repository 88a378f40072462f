// The long-double first-contact reference that `bench core` measures core's solver
// against: it must itself be right (closed form) and agree with the solver.

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "syncseg/core/contact.hpp"
#include "syncseg/core/random.hpp"
#include "syncseg/tools/commands/bench/contact_reference.hpp"

using namespace syncseg::tools;
namespace core = syncseg::core;

TEST_CASE("the contact reference matches the closed form when the plates stand still") {
  core::BeadPlateParams p;
  p.drive.amplitude = 0.0;
  const core::FlightStart start{0.3, 2.0, 0.0};
  const ReferenceContact r = reference_first_contact(p, start);
  REQUIRE(r.found);
  CHECK(r.plate == core::Plate::Bottom);
  const double exact = (2.0 + std::sqrt(4.0 + 2.0 * 980.0 * 0.3)) / 980.0;
  CHECK(double(r.time) == Approx(exact).epsilon(1e-15));
}

TEST_CASE("the contact reference agrees with core's solver at the paper's parameters") {
  const core::BeadPlateParams p;
  const core::ContactSolver solver(p);
  const core::PlateMotion plates = core::PlateMotion::of(p);
  std::mt19937_64 rng(3);
  auto u = [](std::mt19937_64& g) { return core::uniform01(g); };
  for (int i = 0; i < 20; ++i) {
    core::FlightStart s;
    s.phase = 2.0 * std::numbers::pi * u(rng);
    const double lo = plates.contact_height(core::Plate::Bottom, s.phase);
    s.z = lo + p.room * (0.01 + 0.98 * u(rng));
    s.v = 40.0 * (2.0 * u(rng) - 1.0);
    const core::Contact c = solver.first_contact(s);
    const ReferenceContact r = reference_first_contact(p, s);
    REQUIRE(c.found());
    REQUIRE(r.found);
    CHECK(c.plate == r.plate);
    CHECK(std::abs(c.time - double(r.time)) < 1e-12 * p.drive.period());
  }
}
