// The period-1 orbit equations (i)-(iii), complete_orbit and the explicit family Γ(T1).
//
// Known answers come from two independent routes: synthetic orbits built by hand from
// the linear structure of the equations (for chosen (Γ, φ1, T1) the equations are affine
// in (H, g), so the (H, g) that make the point an orbit follow from a 2x2 solve written
// out here), and core's engine, which must repeat every such orbit.
#include <catch2/catch.hpp>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ps_analysis/support.hpp"
#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/ps_analysis/orbit_equations.hpp"

using namespace syncseg;
using namespace syncseg::ps;
using test::kTwoPi;

namespace {

// Residuals of the equations are sums of terms of size Γω·T, H, gT²; 1e-12 of the scale
// is ~5000 ulps, room for the cancellation in (i) (factor 1/(1 - ε²) up to ~10).
constexpr double kResidualTol = 1e-12;
// The family's 2x2 solve loses ~cond(M) ulps; away from T1 = T/2 cond(M) < 1e4.
constexpr double kFamilyTol = 1e-11;
// core's engine places impacts to ~4e-16 T; one period of the map then repeats an exact
// orbit to ~1e-13 relative. 1e-10 leaves three orders for the 2x2 solve below.
constexpr double kEngineRepeatTol = 1e-10;
// Hand formulas and complete_orbit evaluate the same expressions in a different order.
constexpr double kSameFormulaTol = 1e-13;

struct Synthetic {
  OrbitParams params;  // restitution, frequency chosen; room, gravity solved
  double gamma, phi1, T1;
  double V, V_top, w1, w2;
};

// Chosen (ε, f, Γ, φ1, T1): solve (ii), (iii) with V from (i) for (H, g). Everything is
// written out from the README's derivation, independently of orbit_equations.cpp.
Synthetic synthetic_orbit(double eps, double f, double gamma, double phi1, double T1_periods) {
  Synthetic s;
  s.params.restitution = eps;
  s.params.frequency = f;
  const double omega = 2.0 * std::numbers::pi * f;
  const double T = 1.0 / f;
  const double T1 = T1_periods * T, T2 = T - T1;
  const double phi2 = phi1 + omega * T1;
  const double u1 = gamma * omega * std::cos(phi1), u2 = gamma * omega * std::cos(phi2);
  const double L = gamma * (std::sin(phi2) - std::sin(phi1));
  // V = Va + g Vg from (i).
  const double Va = (1 + eps) * (u2 - eps * u1) / (1 - eps * eps);
  const double Vg = (eps * T1 - T2) / (1 - eps * eps);
  // w1 = w1a + g w1g;  V_top = w1 - g T1;  w2 = (1+ε)u2 - ε V_top = w2a + g w2g.
  const double w1a = (1 + eps) * u1 - eps * Va, w1g = -eps * Vg;
  const double w2a = (1 + eps) * u2 - eps * w1a, w2g = -eps * (w1g - T1);
  // (ii):  H - g (w1g T1 - T1²/2) = w1a T1 - L
  // (iii): H + g (w2g T2 - T2²/2) = -(w2a T2 + L)
  Eigen::Matrix2d A;
  A << 1.0, -(w1g * T1 - 0.5 * T1 * T1), 1.0, (w2g * T2 - 0.5 * T2 * T2);
  const Eigen::Vector2d b(w1a * T1 - L, -(w2a * T2 + L));
  const Eigen::Vector2d Hg = A.partialPivLu().solve(b);
  s.params.room = Hg(0);
  s.params.gravity = Hg(1);
  s.gamma = gamma;
  s.phi1 = phi1;
  s.T1 = T1;
  const double g = Hg(1);
  s.V = Va + g * Vg;
  s.w1 = w1a + g * w1g;
  s.V_top = s.w1 - g * T1;
  s.w2 = w2a + g * w2g;
  return s;
}

// (ε, f, Γ, φ1, T1/T), chosen near physical orbits of the paper's species (the solved H
// and g come out positive and the orbits admissible, checked below).
struct Choice {
  double eps, f, gamma, phi1, T1;
};
const std::vector<Choice> kChoices = {
    {0.5, 50.0, 0.10, -0.90, 0.53},   // species A at the paper's drive
    {0.8, 50.0, 0.20, -1.00, 0.37},   // species B, an asymmetric orbit
    {0.3, 120.0, 0.08, -0.70, 0.505}, // a third restitution and frequency
};

}  // namespace

TEST_CASE("OrbitParams: omega, period, one-bead parameters", "[orbit_equations]") {
  OrbitParams p;
  p.restitution = 0.7;
  p.room = 0.8;
  p.frequency = 25.0;
  p.gravity = 500.0;
  CHECK(p.omega() == Approx(50.0 * std::numbers::pi).epsilon(1e-15));
  CHECK(p.period() == Approx(0.04).epsilon(1e-15));
  const core::BeadPlateParams b = p.at(0.125);
  CHECK(b.drive.amplitude == 0.125);
  CHECK(b.drive.frequency == 25.0);
  CHECK(b.room == 0.8);
  CHECK(b.gravity == 500.0);
  CHECK(b.restitution == 0.7);
}

TEST_CASE("OrbitParams::validate names the bad key", "[orbit_equations][errors]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Bad {
    const char* key;
    OrbitParams p;
  };
  auto with = [](auto change) {
    OrbitParams p;
    change(p);
    return p;
  };
  const std::vector<Bad> cases = {
      {"restitution", with([](OrbitParams& p) { p.restitution = 1.0; })},
      {"restitution", with([](OrbitParams& p) { p.restitution = -0.1; })},
      {"restitution", with([&](OrbitParams& p) { p.restitution = nan; })},
      {"gap.H", with([](OrbitParams& p) { p.room = 0.0; })},
      {"gap.H", with([](OrbitParams& p) { p.room = -1.0; })},
      {"gap.H", with([&](OrbitParams& p) { p.room = nan; })},
      {"drive.frequency", with([](OrbitParams& p) { p.frequency = 0.0; })},
      {"drive.frequency", with([](OrbitParams& p) { p.frequency = -50.0; })},
      {"drive.frequency", with([](OrbitParams& p) { p.frequency = std::numeric_limits<double>::infinity(); })},
      {"gravity", with([](OrbitParams& p) { p.gravity = -1.0; })},
      {"gravity", with([&](OrbitParams& p) { p.gravity = nan; })},
      // Beyond what the family resolves in double precision (README, "Near the pole").
      {"restitution", with([](OrbitParams& p) { p.restitution = 1.0 - 1e-12; })},
      {"drive.frequency", with([](OrbitParams& p) { p.frequency = 1e9; })},
      {"gravity", with([](OrbitParams& p) { p.gravity = 1e-300; })},
  };
  for (const auto& c : cases) {
    INFO("expected key " << c.key);
    bool thrown = false;
    try {
      c.p.validate();
    } catch (const core::ParameterError& e) {
      thrown = true;
      CHECK(e.name() == c.key);
    }
    CHECK(thrown);
    CHECK_THROWS_AS(OrbitFamily(c.p), core::ParameterError);
  }
  OrbitParams ok;
  ok.restitution = 0.0;  // the closed end of [0, 1)
  ok.gravity = 0.0;      // g = 0 is allowed
  CHECK_NOTHROW(ok.validate());
  // The resolved corner's edges, each measured exact (regression_window_near_pole_test).
  for (const auto& edge : {with([](OrbitParams& p) { p.frequency = 1e8; }),
                           with([](OrbitParams& p) { p.restitution = 1.0 - 1e-11; }),
                           with([](OrbitParams& p) { p.gravity = 3e-10; })})
    CHECK_NOTHROW(edge.validate());
}

TEST_CASE("synthetic orbits: complete_orbit, residuals and the family reproduce them", "[orbit_equations]") {
  for (const auto& c : kChoices) {
    const Synthetic s = synthetic_orbit(c.eps, c.f, c.gamma, c.phi1, c.T1);
    INFO("eps " << c.eps << " f " << c.f << " Gamma " << c.gamma << ": solved H = " << s.params.room
                << ", g = " << s.params.gravity);
    REQUIRE(s.params.room > 0.0);
    REQUIRE(s.params.gravity > 0.0);

    // complete_orbit: V from (i) and the derived velocities are the hand values.
    const Orbit o = complete_orbit(s.params, s.gamma, s.phi1, s.T1);
    const double vs = s.gamma * s.params.omega();
    CHECK(std::abs(o.V - s.V) <= kSameFormulaTol * vs);
    CHECK(std::abs(o.V_top - s.V_top) <= kSameFormulaTol * vs);
    CHECK(std::abs(o.w1 - s.w1) <= kSameFormulaTol * vs);
    CHECK(std::abs(o.w2 - s.w2) <= kSameFormulaTol * vs);
    CHECK(o.T2 == Approx(s.params.period() - s.T1).epsilon(1e-15));
    CHECK(o.phi2 == Approx(s.phi1 + s.params.omega() * s.T1).epsilon(1e-15));
    CHECK(o.gamma == s.gamma);

    // The three residuals vanish; perturbing V breaks (i) by exactly (1 - ε²) dV.
    const Eigen::Vector3d r = orbit_residuals(s.params, s.gamma, s.V, s.phi1, s.T1);
    CHECK(scaled_residual(s.params, s.gamma, r) <= kResidualTol);
    const double dV = 1e-3 * vs;
    const Eigen::Vector3d r2 = orbit_residuals(s.params, s.gamma, s.V + dV, s.phi1, s.T1);
    CHECK(r2(0) == Approx((1 - c.eps * c.eps) * dV).epsilon(1e-6));

    // The explicit family at this T1 returns the chosen (Γ, φ1).
    const OrbitFamily family(s.params);
    const OrbitFamily::Point pt = family.at(s.T1);
    REQUIRE(pt.regular);
    CHECK(std::abs(pt.gamma - s.gamma) <= kFamilyTol * s.gamma);
    CHECK(test::circular_distance(pt.phi1, s.phi1) <= kFamilyTol);
    CHECK(pt.y(0) == Approx(s.gamma * std::cos(s.phi1)).epsilon(kFamilyTol));
    CHECK(pt.y(1) == Approx(s.gamma * std::sin(s.phi1)).epsilon(kFamilyTol));
    const Orbit fo = family.orbit(s.T1);
    CHECK(std::abs(fo.V - s.V) <= kFamilyTol * vs);

    // Physics: core's engine, knowing nothing of the equations, repeats the orbit.
    const test::Repeat rep = test::engine_repeat(s.params, s.gamma, s.V, s.phi1);
    CHECK(rep.ok);
    CHECK(rep.dV <= kEngineRepeatTol);
    CHECK(rep.dphi <= kEngineRepeatTol);
  }
}

TEST_CASE("every regular point of the family solves equations (i)-(iii)", "[orbit_equations]") {
  for (const double g : {980.0, 0.0})
    for (const double eps : {0.0, 0.5, 0.95})
      for (const double f : {50.0, 400.0}) {
        OrbitParams p;
        p.restitution = eps;
        p.frequency = f;
        p.gravity = g;
        const OrbitFamily family(p);
        int regular = 0;
        for (int i = 1; i < 200; ++i) {
          const double T1 = p.period() * (double(i) + 0.37) / 200.0;  // never T/2 exactly
          const OrbitFamily::Point pt = family.at(T1);
          if (!pt.regular) continue;
          ++regular;
          const Orbit o = family.orbit(T1);
          const Eigen::Vector3d r = orbit_residuals(p, pt.gamma, o.V, o.phi1, o.T1);
          INFO("g " << g << " eps " << eps << " f " << f << " T1/T " << T1 / p.period() << " Gamma " << pt.gamma);
          CHECK(scaled_residual(p, pt.gamma, r) <= kResidualTol * (1.0 + pt.gamma / p.room));
          // y = Γ(cos φ1, sin φ1)
          CHECK(pt.y.norm() == Approx(pt.gamma).epsilon(1e-15));
        }
        CHECK(regular == 199);  // only T1 = T/2 is singular
      }
}

TEST_CASE("the family's linear structure: M(T1) is independent of H and g, c is affine in them",
          "[orbit_equations]") {
  OrbitParams a;
  a.restitution = 0.6;
  a.frequency = 70.0;
  a.room = 0.4;
  a.gravity = 980.0;
  OrbitParams b = a;
  b.room = 1.3;
  b.gravity = 0.0;
  OrbitParams c0 = a;
  c0.room = 0.4;
  c0.gravity = 0.0;
  for (const double x : {0.1, 0.3, 0.45, 0.55, 0.8}) {
    const double T1 = x * a.period();
    Eigen::Matrix2d Ma, Mb, Mc;
    Eigen::Vector2d ca, cb, cc;
    OrbitFamily(a).system(T1, Ma, ca);
    OrbitFamily(b).system(T1, Mb, cb);
    OrbitFamily(c0).system(T1, Mc, cc);
    CHECK((Ma - Mb).norm() == 0.0);
    // H enters c as H·(1, -1): (ii) has -H, (iii) has +H on the left.
    const Eigen::Vector2d dH = cb - cc;
    CHECK(dH(0) == Approx(1.3 - 0.4).epsilon(1e-13));
    CHECK(dH(1) == Approx(-(1.3 - 0.4)).epsilon(1e-13));
    // M at g = 0 has rank one at T1 = T/2 (the symmetric line), and only there.
    CHECK(std::abs(Ma.determinant()) > 1e-12 * Ma.norm() * Ma.norm());
  }
  Eigen::Matrix2d M;
  Eigen::Vector2d c;
  OrbitFamily(c0).system(0.5 * c0.period(), M, c);
  CHECK(std::abs(M.determinant()) <= 64 * test::kRound * M.row(0).norm() * M.row(1).norm());
  // M is singular there, but at(), in the offset form with row 1 divided by ωδ, is regular:
  // the asymmetric branch's limit, the pitchfork orbit, tan φ1 = -4σ/π² (README §4).
  const OrbitFamily::Point pf = OrbitFamily(c0).at(0.5 * c0.period());
  CHECK(pf.regular);
  const double sigma = 0.5 * std::numbers::pi * (1 + c0.restitution) / (1 - c0.restitution);
  CHECK(std::tan(pf.phi1) == Approx(-4.0 * sigma / (std::numbers::pi * std::numbers::pi)).epsilon(1e-13));
  const double pi2 = std::numbers::pi * std::numbers::pi;
  CHECK(pf.gamma == Approx(c0.room * std::sqrt(16 * sigma * sigma + pi2 * pi2) / (2 * sigma * (pi2 - 4))).epsilon(1e-13));
  // At g = 0 the right-hand side is consistent there: c lies in the range of M.
  const double cross = M(0, 0) * c(1) - M(1, 0) * c(0);
  CHECK(std::abs(cross) <= 1e-12 * M.norm() * c.norm());
}

TEST_CASE("scaled_residual divides by Γω (or √(gH)) and H + Γ", "[orbit_equations]") {
  OrbitParams p;
  p.gravity = 0.0;
  p.room = 0.5;
  const double gamma = 0.2;
  const double vs = gamma * p.omega();
  CHECK(scaled_residual(p, gamma, Eigen::Vector3d(3.0 * vs, 0.0, 0.0)) == Approx(3.0));
  CHECK(scaled_residual(p, gamma, Eigen::Vector3d(0.0, -0.7 * 0.7, 0.0)) == Approx(0.7));
  CHECK(scaled_residual(p, gamma, Eigen::Vector3d(0.1 * vs, 0.0, 2.0 * 0.7)) == Approx(2.0));
  p.gravity = 980.0;  // √(gH) = 22.1 > Γω = 6.28 at Γ = 0.02
  CHECK(scaled_residual(p, 0.02, Eigen::Vector3d(std::sqrt(980.0 * 0.5), 0.0, 0.0)) == Approx(1.0));
}

TEST_CASE("the paper's printed equation (i) fails on an orbit the engine repeats, the derived one holds",
          "[orbit_equations][paper]") {
  // Every input here is measured from core's engine: start a bead on the synthetic orbit
  // of species A, let the engine run, and read V, φ1, φ2, T1, T2 from its impact events.
  const Synthetic s = synthetic_orbit(0.5, 50.0, 0.10, -0.90, 0.53);
  const OrbitParams& p = s.params;
  const core::BounceEngine engine(p.at(s.gamma));
  const auto& plates = engine.plates();
  const core::Instant t0 = core::Instant::from_phase(s.phi1);
  core::BeadState st = engine.flying(plates.contact_height(core::Plate::Bottom, t0.phase()), s.w1, t0);
  std::vector<core::BounceEvent> ev = engine.events(st, 2.5);
  REQUIRE(ev.size() >= 4);
  // ev[0]: top impact, ev[1]: bottom impact (one period after the start), ev[2]: top.
  REQUIRE(ev[0].plate == core::Plate::Top);
  REQUIRE(ev[1].plate == core::Plate::Bottom);
  REQUIRE(ev[2].plate == core::Plate::Top);
  const double T = p.period();
  const double V = ev[1].v_before;
  const double phi1 = ev[1].phase();
  const double T1 = core::periods_between(ev[1].time, ev[2].time) * T;
  const double T2 = T - T1;
  const double phi2 = phi1 + p.omega() * T1;
  // The engine repeats the orbit: its bottom impacts recur with the same V and phase.
  REQUIRE(ev[3].plate == core::Plate::Bottom);
  const double vs = s.gamma * p.omega();
  CHECK(std::abs(ev[3].v_before - V) <= kEngineRepeatTol * vs);
  CHECK(test::circular_distance(ev[3].phase(), phi1) <= kEngineRepeatTol);

  const double eps = p.restitution, g = p.gravity, Gw = s.gamma * p.omega();
  const double C1 = std::cos(phi1), C2 = std::cos(phi2);
  const double lhs = (1 - eps * eps) * V;
  const double derived = (1 + eps) * Gw * (C2 - eps * C1) + eps * g * T1 - g * T2;
  const double printed = (1 - eps) * Gw * C2 - eps * (1 + eps) * Gw * C1 + eps * g * T1 - g * T2;
  INFO("derived residual " << (lhs - derived) / Gw << ", printed residual " << (lhs - printed) / Gw
                           << " (units of Gamma*omega)");
  // Engine times are good to ~1e-15 T: the derived equation holds to that level...
  constexpr double kMeasuredTol = 1e-9;  // engine-measured inputs, propagated through (i)
  CHECK(std::abs(lhs - derived) <= kMeasuredTol * Gw);
  // ...and the printed one misses by exactly the misprinted term, 2εΓωC2 (≈ 0.5 Γω here).
  CHECK(std::abs((lhs - printed) - 2 * eps * Gw * C2) <= kMeasuredTol * Gw);
  CHECK(std::abs(lhs - printed) > 0.1 * Gw);

  // The second printed equation, with (C1 - εC2), fails too; the derived (C2 - εC1) holds.
  auto second = [&](double bracket) {
    return (bracket + eps * eps * V + eps * g * T1) * T2 -
           (0.5 * g * (T1 * T1 + T2 * T2) - ((1 + eps) * Gw * C1 - eps * V) * T1);
  };
  const double length = p.room + s.gamma;
  CHECK(std::abs(second((1 + eps) * Gw * (C2 - eps * C1))) <= kMeasuredTol * length);
  CHECK(std::abs(second((1 + eps) * Gw * (C1 - eps * C2))) > 1e-3 * length);
}

TEST_CASE("Orbit::report prints the orbit", "[orbit_equations]") {
  const Synthetic s = synthetic_orbit(0.5, 50.0, 0.10, -0.90, 0.53);
  const std::string r = complete_orbit(s.params, s.gamma, s.phi1, s.T1).report();
  CHECK(r.find("Gamma=0.1") != std::string::npos);
  CHECK(r.find("phi1=-0.9") != std::string::npos);
}
