// Parameter validation: every bad value throws ParameterError naming the parameter, its
// value and the allowed range; defaults are the paper's and valid.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/contact.hpp"
#include "syncseg/core/params.hpp"

using namespace syncseg::core;

namespace {

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Runs `act`, which must throw ParameterError for parameter `name` with value `value`;
// the message must name the parameter, show the value and state the allowed range
// (whose text must contain `range_hint`).
void require_rejected(const std::function<void()>& act, const std::string& name, double value,
                      const std::string& range_hint) {
  INFO("parameter " << name << " = " << value);
  bool thrown = false;
  try {
    act();
  } catch (const ParameterError& e) {
    thrown = true;
    CHECK(e.name() == name);
    if (std::isnan(value)) {
      CHECK(std::isnan(e.value()));
      CHECK(contains(e.what(), "nan"));
    } else {
      CHECK(e.value() == value);
      if (std::isinf(value)) CHECK(contains(e.what(), "inf"));
    }
    CHECK(contains(e.what(), name));
    CHECK(contains(e.what(), e.allowed()));
    CHECK(contains(e.allowed(), range_hint));
  }
  CHECK(thrown);
}

}  // namespace

TEST_CASE("params: defaults are the paper's and valid") {
  const BeadPlateParams p;
  REQUIRE_NOTHROW(p.validate());
  CHECK(p.drive.amplitude == 0.1);
  CHECK(p.drive.frequency == 50.0);
  CHECK(p.room == 0.5);
  CHECK(p.spacing() == 1.5);  // h = 1.5 in the paper
  CHECK(p.gravity == 980.0);
  const RestitutionTable t;
  REQUIRE_NOTHROW(t.validate());
  CHECK(t.plate[t.index_of("A")] == 0.5);
  CHECK(t.plate[t.index_of("B")] == 0.8);
  CHECK(t.pair[0][1] == 0.7);
  REQUIRE_NOTHROW(ContactOptions{}.validate());
  REQUIRE_NOTHROW(BounceOptions{}.validate());
}

TEST_CASE("params: Drive derived quantities") {
  constexpr double kRel = 1e-15;  // a couple of roundings in 2πf, Γω², g/(Γω²)
  Drive d;
  d.amplitude = 0.25;
  d.frequency = 8.0;
  CHECK(d.omega() == Approx(16.0 * std::numbers::pi).epsilon(kRel));
  CHECK(d.period() == 0.125);
  CHECK(d.peak_acceleration() == Approx(0.25 * 256.0 * std::numbers::pi * std::numbers::pi).epsilon(kRel));
  BeadPlateParams p;
  p.drive = d;
  p.gravity = 98.0;
  CHECK(p.gravity_ratio() == Approx(98.0 / d.peak_acceleration()).epsilon(kRel));
  p.drive.amplitude = 0.0;
  CHECK(p.gravity_ratio() == kInf);  // a still plate never out-accelerates gravity
  p.gravity = 0.0;
  CHECK(p.gravity_ratio() == 0.0);
}

TEST_CASE("params: Drive rejects bad amplitude and frequency") {
  for (const double bad : {-1e-300, -0.1, kNaN, kInf, -kInf}) {
    require_rejected([&] { Drive d; d.amplitude = bad; d.validate(); }, "drive.amplitude", bad, ">= 0");
    require_rejected([&] { BeadPlateParams p; p.drive.amplitude = bad; p.validate(); }, "drive.amplitude", bad, ">= 0");
  }
  for (const double bad : {0.0, -0.0, -50.0, kNaN, kInf, -kInf}) {
    require_rejected([&] { Drive d; d.frequency = bad; d.validate(); }, "drive.frequency", bad, "> 0");
  }
  // Γω² overflowing is rejected too (naming the frequency).
  require_rejected([&] { Drive d; d.amplitude = 1e300; d.frequency = 1e10; d.validate(); }, "drive.frequency", 1e10,
                   "finite");
  // Edge values are allowed.
  Drive edge;
  edge.amplitude = 0.0;
  REQUIRE_NOTHROW(edge.validate());
}

TEST_CASE("params: BeadPlateParams rejects bad H, g and restitution") {
  for (const double bad : {0.0, -1e-9, kNaN, kInf}) {
    require_rejected([&] { BeadPlateParams p; p.room = bad; p.validate(); }, "gap.H", bad, "> 0");
  }
  for (const double bad : {-1e-12, -980.0, kNaN, kInf}) {
    require_rejected([&] { BeadPlateParams p; p.gravity = bad; p.validate(); }, "gravity", bad, ">= 0");
  }
  for (const double bad : {-1e-16, -0.5, 1.0 + 1e-15, 2.0, kNaN, kInf, -kInf}) {
    require_rejected([&] { BeadPlateParams p; p.restitution = bad; p.validate(); }, "restitution", bad, "[0, 1]");
  }
  for (const double ok : {0.0, 1.0, 0.5}) {
    BeadPlateParams p;
    p.restitution = ok;
    REQUIRE_NOTHROW(p.validate());
  }
  BeadPlateParams p;
  p.gravity = 0.0;
  REQUIRE_NOTHROW(p.validate());
  // The solver and the engine validate on construction.
  p.room = -1.0;
  require_rejected([&] { ContactSolver s(p); }, "gap.H", -1.0, "> 0");
  require_rejected([&] { BounceEngine e(p); }, "gap.H", -1.0, "> 0");
}

TEST_CASE("params: RestitutionTable rejects bad coefficients and shapes") {
  for (const double bad : {-0.1, 1.5, kNaN, kInf}) {
    require_rejected([&] { RestitutionTable t; t.plate[1] = bad; t.validate(); }, "species.B.restitution", bad,
                     "[0, 1]");
    require_rejected(
        [&] {
          RestitutionTable t;
          t.pair[0][1] = t.pair[1][0] = bad;
          t.validate();
        },
        "restitution.pair.AB", bad, "[0, 1]");
    require_rejected([&] { RestitutionTable t; t.pair[1][1] = bad; t.validate(); }, "restitution.pair.BB", bad,
                     "[0, 1]");
  }
  // Asymmetric pair table: reported at the first of the two entries, AB.
  require_rejected([&] { RestitutionTable t; t.pair[1][0] = 0.6; t.validate(); }, "restitution.pair.AB", 0.7,
                   "equal to restitution.pair.BA (symmetric)");
  // Shapes: counts must match the species.
  require_rejected([&] { RestitutionTable t; t.plate.push_back(0.5); t.validate(); }, "restitution.plate.count", 3.0,
                   "one per species");
  require_rejected([&] { RestitutionTable t; t.pair.pop_back(); t.validate(); }, "restitution.pair.rows", 1.0,
                   "one per species");
  require_rejected([&] { RestitutionTable t; t.pair[0].push_back(0.5); t.validate(); }, "restitution.pair.A.count",
                   3.0, "one per species");
  require_rejected(
      [&] {
        RestitutionTable t;
        t.species.clear();
        t.plate.clear();
        t.pair.clear();
        t.validate();
      },
      "species.count", 0.0, ">= 1");
  // index_of names the known species.
  const RestitutionTable t;
  CHECK(t.index_of("B") == 1);
  try {
    (void)t.index_of("C");
    FAIL("index_of(\"C\") did not throw");
  } catch (const std::out_of_range& e) {
    CHECK(contains(e.what(), "'C'"));
    CHECK(contains(e.what(), "A, B"));
  }
}

TEST_CASE("params: ContactOptions and BounceOptions reject bad values") {
  for (const double bad : {0.0, 1e-18, 0.011, -1e-16, kNaN, kInf}) {
    require_rejected([&] { ContactOptions o; o.time_tolerance = bad; o.validate(); }, "contact.time_tolerance", bad,
                     "[1.0000000000000001e-17, 0.01]");
    require_rejected([&] { BounceOptions o; o.contact.time_tolerance = bad; o.validate(); },
                     "contact.time_tolerance", bad, "[");
    require_rejected([&] { BounceOptions o; o.contact.time_tolerance = bad; BounceEngine e(BeadPlateParams{}, o); },
                     "contact.time_tolerance", bad, "[");
  }
  require_rejected([&] { ContactOptions o; o.max_pieces = 0; o.validate(); }, "contact.max_pieces", 0.0, ">= 1");
  require_rejected([&] { ContactOptions o; o.max_root_iterations = 7; o.validate(); }, "contact.max_root_iterations",
                   7.0, ">= 8");
  for (const double bad : {-1e-9, 2e-3, kNaN, kInf}) {
    require_rejected([&] { BounceOptions o; o.chatter.accumulation_window = bad; o.validate(); },
                     "chatter.accumulation_window", bad, "[0, 0.001]");
    require_rejected(
        [&] {
          BounceOptions o;
          o.chatter.accumulation_window = bad;
          BounceEngine e(BeadPlateParams{}, o);
        },
        "chatter.accumulation_window", bad, "[0, 0.001]");
  }
  require_rejected([&] { BounceOptions o; o.max_events_per_period = 3; o.validate(); }, "max_events_per_period", 3.0,
                   ">= 4");
  require_rejected([&] { BounceOptions o; o.max_events_at_one_instant = 1; o.validate(); },
                   "max_events_at_one_instant", 1.0, ">= 2");
  BounceOptions edge;
  edge.chatter.accumulation_window = 0.0;  // never sum chattering: allowed
  REQUIRE_NOTHROW(edge.validate());
}

TEST_CASE("params: engine entry points validate their arguments") {
  const BounceEngine e{BeadPlateParams{}};
  // flying(): z must lie between the plates at that phase; v finite.
  require_rejected([&] { (void)e.flying(-0.2, 0.0); }, "z", -0.2, "between the plates");
  require_rejected([&] { (void)e.flying(0.6, 0.0); }, "z", 0.6, "between the plates");
  require_rejected([&] { (void)e.flying(kNaN, 0.0); }, "z", kNaN, "between the plates");
  require_rejected([&] { (void)e.flying(0.25, kNaN); }, "v", kNaN, "finite");
  require_rejected([&] { (void)e.flying(0.25, kInf); }, "v", kInf, "finite");
  // At phase π/2 the plates are raised by Γ: z = 0.55 is then between them.
  REQUIRE_NOTHROW(e.flying(0.55, 0.0, Instant::from_phase(std::numbers::pi / 2)));
  BeadState s = e.flying(0.25, 0.0);
  require_rejected([&] { (void)e.run(s, -1.0); }, "periods", -1.0, ">= 0");
  require_rejected([&] { (void)e.run(s, kNaN); }, "periods", kNaN, ">= 0");
}
