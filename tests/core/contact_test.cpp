// The first-contact solver against chosen answers and against a certified brute-force
// scan of an independent long-double gap (exact_gap.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>

#include "core/exact_gap.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/contact.hpp"

using namespace syncseg::core;
using syncseg::test::bisect_root;
using syncseg::test::certify_clear;
using syncseg::test::ExactFlight;
using syncseg::test::ld;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Penetration the solver may overlook: 64 ulps of the terms of the gap at the contact
// time (the solver evaluates the gap in double; its guarantee excludes only contacts
// shallower than that rounding).
constexpr double kDepthUlps = 64.0;
// Rate rounding allowed when checking "approaching": 64 ulps of the rate's terms.
constexpr double kRateUlps = 64.0;
// The solver's final bracket: the time tolerance or 2 epsilons of s (a bracket cannot
// be narrower than an ulp of s); the true root may sit up to a bracket outside it.
constexpr double kBracketUlps = 2.0;
// Bound on gap evaluations per solve. Analysis: after the closed-form band skip at most
// ~3 periods of pieces (<= 3 per period) are examined, each costing 8 value/rate
// evaluations plus, for the last one, two TOMS748 solves of ~15 iterations (<= 4
// evaluations each); grazing and inflection cases add a minimum search. 300 is ~3x the
// worst seen, and ~10x below the cost before the ulp-floor fix (>= 400 whenever the
// contact was more than ~2 periods away).
constexpr int kMaxEvaluations = 300;
// The solver's documented time tolerance, in periods (ContactOptions' default).
const double kSolverTol = ContactOptions{}.time_tolerance;
// "Well conditioned" crossings: the gap's rounding over the rate is below this many periods.
constexpr double kWellConditioned = 1e-16;
// Relative rounding of sums/products of a few O(1) doubles (bottom + top gap = H, speeds).
constexpr double kFewRoundings = 1e-12;
// Relative agreement of approach speeds where the time is well conditioned: the speed is
// the rate at the contact, off by curvature x time error (<= 1e-12 relative here).
constexpr double kSpeedRel = 1e-9;

// ---------------------------------------------------------------------------------
// Checking one solve against the certified scan.

struct Tally {
  long configs = 0, found = 0, never = 0, crossings = 0, grazing = 0, immediate = 0;
  long reference_evaluations = 0, unresolved = 0;
  int max_evaluations = 0, max_pieces = 0;
  double max_time_error_periods = 0.0;       // over genuine crossings, grazing ones included
  double max_time_error_ratio = 0.0;         // error / allowed bound, linear regime
  double max_well_conditioned_error = 0.0;   // crossings with depth/(rate T) < kWellConditioned
  double max_depth_ratio = 0.0;              // deepest penetration before the contact / tolerance
  double max_gap_ratio = 0.0;                // |gap at contact| / tolerance
  // The reported time_error against the true error (see check_solve, 3.).
  long bound_checked = 0;
  double max_error_over_reported = 0.0;  // true error / the reported time_error
};

// Returns an empty string when the solve is right, else a description of what is wrong.
std::string check_solve(const BeadPlateParams& params, const FlightStart& st, const Contact& c, Tally& tally) {
  const ExactFlight f = ExactFlight::of(params, st);
  const double T = params.drive.period();
  char buf[512];
  ++tally.configs;
  tally.max_evaluations = std::max(tally.max_evaluations, c.evaluations);
  tally.max_pieces = std::max(tally.max_pieces, c.pieces);
  if (c.evaluations > kMaxEvaluations) {
    std::snprintf(buf, sizeof buf, "%d evaluations > %d", c.evaluations, kMaxEvaluations);
    return buf;
  }
  if (c.status == ContactStatus::Exhausted) return "solver exhausted";
  if (c.status == ContactStatus::Never) {
    ++tally.never;
    // Legitimate only with no gravity, a bead at rest, strictly out of both plates' reach.
    const bool out_of_reach = f.z0 > f.amp && f.z0 < f.room - f.amp;
    if (params.gravity == 0.0 && st.v == 0.0 && out_of_reach) return "";
    if (params.gravity == 0.0 && st.v == 0.0 && f.amp == 0.0) return "";
    return "solver says never, but the bead must meet a plate";
  }
  ++tally.found;
  const ld S = c.time;
  if (!(c.time >= 0.0) || !std::isfinite(c.time)) return "contact time not a finite s >= 0";
  const ld depth = kDepthUlps * kEps * f.term_scale(S);
  // The solver's time is the late end of its final bracket: the allowed bracket width.
  const double promised = std::max(T * kSolverTol, kBracketUlps * kEps * c.time);
  const ld bracket = std::max<ld>(c.bracket, promised);
  if (c.bracket > promised * (1 + 4 * kEps))  // 4 ulps: `promised` is itself rounded
    return "reported bracket wider than the time tolerance";

  // 1. No missed contact: both gaps stay above -depth on [0, S - bracket].
  for (const Plate p : {Plate::Bottom, Plate::Top}) {
    const auto scan = certify_clear(f, p, 0.0L, S - bracket, depth);
    tally.unresolved += scan.unresolved;
    tally.max_depth_ratio = std::max(tally.max_depth_ratio, double(std::max<ld>(0, -scan.deepest) / depth));
    if (!scan.clear) {
      std::snprintf(buf, sizeof buf, "missed contact: %s gap %.3Le at s = %.17Le < solver's %.17Le",
                    to_string(p), f.gap(p, scan.miss_at), scan.miss_at, S);
      return buf;
    }
  }
  // 2. A true contact: the gap is ~0 there and the bead approaches (or grazes).
  const ld d = f.gap(c.plate, S);
  const ld r = f.rate(c.plate, S);
  const ld M = f.curvature_bound(S, S);
  const ld gap_tol = depth + std::abs(r) * bracket;
  tally.max_gap_ratio = std::max(tally.max_gap_ratio, double(std::abs(d) / gap_tol));
  if (std::abs(d) > gap_tol) {
    std::snprintf(buf, sizeof buf, "not at the plate: %s gap %.3Le at s = %.17Le (tolerance %.3Le)",
                  to_string(c.plate), d, S, gap_tol);
    return buf;
  }
  // No penetration deeper than `depth` before S and |d(S)| small imply r(S) <= sqrt(2M(d + depth)).
  const ld rate_tol = std::sqrt(2.0L * M * (std::abs(d) + 2.0L * depth)) + kRateUlps * kEps * f.rate_scale(S);
  if (r > rate_tol) {
    std::snprintf(buf, sizeof buf, "not approaching: %s gap rate %.3Le at s = %.17Le", to_string(c.plate), r, S);
    return buf;
  }
  if (std::abs(ld(c.approach_speed) - std::max<ld>(0, -r)) > rate_tol + M * bracket) {
    std::snprintf(buf, sizeof buf, "approach speed %.17g but the rate is %.17Le", c.approach_speed, r);
    return buf;
  }
  if (c.time == 0.0) ++tally.immediate;

  // 3. Time error where the gap genuinely crosses: bracket [lo, hi] about S with
  //    gap(lo) > depth and gap(hi) < -depth, refined by bisection in long double. Only
  //    windows where the rate keeps its sign (M w < |r|/2) are used, so the root is the
  //    unique one at S (not a later crossing after a grazing touch at S).
  if (r < 0) {
    ld w = std::max<ld>(depth / -r, bracket);
    for (int k = 0; k < 12 && M * w < -r / 2; ++k, w *= 2) {
      const ld lo = std::max<ld>(0, S - w), hi = S + w;
      if (!(f.gap(c.plate, lo) > depth && f.gap(c.plate, hi) < -depth)) continue;
      const ld root = bisect_root(f, c.plate, lo, hi);
      const ld err = std::abs(root - S);
      ++tally.crossings;
      tally.max_time_error_periods = std::max(tally.max_time_error_periods, double(err / T));
      // Linear regime (the curvature moves the gap by < depth/4 over 4 depth/|r|): the
      // error is the bracket plus the gap's rounding over the rate.
      const bool linear = r * r > 32.0L * M * depth;
      if (linear) {
        const ld allowed = bracket + 4.0L * depth / -r;
        tally.max_time_error_ratio = std::max(tally.max_time_error_ratio, double(err / allowed));
        if (depth / -r < ld(kWellConditioned) * T)
          tally.max_well_conditioned_error = std::max(tally.max_well_conditioned_error, double(err / T));
        if (err > allowed) {
          std::snprintf(buf, sizeof buf, "time error %.3Le periods (allowed %.3Le) at s = %.17Le",
                        err / T, allowed / T, S);
          return buf;
        }
        // The reported time_error (the final bracket plus the gap's rounding over the
        // approach speed, computed by the solver) must bound the true error by itself.
        ++tally.bound_checked;
        tally.max_error_over_reported = std::max(tally.max_error_over_reported, double(err / ld(c.time_error)));
        if (err > ld(c.time_error)) {
          std::snprintf(buf, sizeof buf, "true time error %.3Le beyond the reported %.3e at s = %.17Le", err,
                        c.time_error, S);
          return buf;
        }
      } else {
        // Grazing: the root is ill-conditioned; the solver's time must lie where the gap
        // is still indistinguishable from zero, all the way from the root.
        constexpr int kProbes = 32;
        for (int j = 1; j < kProbes; ++j) {
          const ld s_j = root + (S - root) * ld(j) / kProbes;
          if (std::abs(f.gap(c.plate, s_j)) > 4.0L * gap_tol) {
            std::snprintf(buf, sizeof buf, "grazing time error %.3Le periods: gap %.3Le between root and s = %.17Le",
                          err / T, f.gap(c.plate, s_j), S);
            return buf;
          }
        }
      }
      return "";
    }
  }
  ++tally.grazing;
  return "";
}

std::string describe(const BeadPlateParams& p, const FlightStart& st) {
  char buf[512];
  std::snprintf(buf, sizeof buf, "Gamma=%.17g f=%.17g H=%.17g g=%.17g; z0=%.17g v0=%.17g phase=%.17g",
                p.drive.amplitude, p.drive.frequency, p.room, p.gravity, st.z, st.v, st.phase);
  return buf;
}

// ---------------------------------------------------------------------------------
// Random configurations.

struct Generator {
  std::mt19937_64 rng;
  explicit Generator(std::uint64_t seed) : rng(seed) {}

  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  double log_uniform(double a, double b) { return std::exp(uniform(std::log(a), std::log(b))); }
  bool chance(double p) { return uniform(0, 1) < p; }

  BeadPlateParams params() {
    BeadPlateParams p;
    const double u = uniform(0, 1);
    p.drive.amplitude = u < 0.1 ? 0.0 : u < 0.3 ? log_uniform(1e-6, 0.5) : uniform(0.0, 0.5);
    p.drive.frequency = log_uniform(1.0, 1e4);
    p.room = log_uniform(1e-3, 2.0);
    p.gravity = chance(0.3) ? 0.0 : 980.0;
    p.restitution = uniform(0, 1);  // irrelevant to the solver
    if (p.gravity > 0.0 && p.drive.amplitude > 0.0 && chance(0.15)) {
      // Γω² within a factor 1 ± 10^[-12, -1] of g: the inflections nearly merge.
      const double r = 1.0 + log_uniform(1e-12, 1e-1) * (chance(0.5) ? 1.0 : -1.0);
      p.drive.frequency = std::sqrt(p.gravity / (p.drive.amplitude * r)) / (2 * kPi);
    }
    return p;
  }

  static double speed_scale(const BeadPlateParams& p) {
    return p.drive.amplitude * p.drive.omega() + std::sqrt(2.0 * p.gravity * (p.room + 2.0 * p.drive.amplitude)) +
           p.room * p.drive.frequency;
  }

  static bool between(const PlateMotion& m, const FlightStart& st) {
    return st.z >= m.contact_height(Plate::Bottom, st.phase) && st.z <= m.contact_height(Plate::Top, st.phase);
  }

  FlightStart random_start(const BeadPlateParams& p) {
    const PlateMotion m = PlateMotion::of(p);
    FlightStart st;
    st.phase = uniform(0, 2 * kPi);
    st.z = uniform(m.contact_height(Plate::Bottom, st.phase), m.contact_height(Plate::Top, st.phase));
    st.v = speed_scale(p) * uniform(-2, 2);
    return st;
  }

  // At a plate, leaving it with relative speed w >= 0 (sometimes 0, sometimes tiny).
  FlightStart leaving_start(const BeadPlateParams& p) {
    const PlateMotion m = PlateMotion::of(p);
    const Plate plate = chance(0.5) ? Plate::Bottom : Plate::Top;
    FlightStart st;
    st.phase = uniform(0, 2 * kPi);
    const double ratio = p.gravity_ratio();
    if (ratio < 1.0 && chance(0.25)) {
      // Where a riding bead is let go (an inflection of the gap), or just off it.
      const double alpha = std::asin(ratio);
      st.phase = (plate == Plate::Bottom ? alpha : kPi - alpha) +
                 (chance(0.4) ? 0.0 : log_uniform(1e-15, 1e-6) * (chance(0.5) ? 1.0 : -1.0));
    }
    st.z = m.contact_height(plate, st.phase);
    const double u = uniform(0, 1);
    const double w = u < 0.2 ? 0.0 : u < 0.7 ? log_uniform(1e-14, 1e-4) * speed_scale(p) : uniform(0, 1) * speed_scale(p);
    st.v = m.velocity(st.phase) + (plate == Plate::Bottom ? w : -w);
    return st;
  }

  // Tangent to `plate` at s* (phase φ*), then moved by ±δ: +δ away from the plate is a
  // near miss, -δ a shallow grazing crossing. Returns false when the start would not lie
  // between the plates.
  bool tangent_start(const BeadPlateParams& p, Plate plate, double s_star, double phi_star, double offset,
                     FlightStart& st) {
    const PlateMotion m = PlateMotion::of(p);
    const ld g = p.gravity, amp = p.drive.amplitude, om = p.drive.omega();
    const ld zs = (plate == Plate::Top ? ld(p.room) : 0.0L) + amp * std::sin(ld(phi_star));
    const ld vs = amp * om * std::cos(ld(phi_star));
    const ld v0 = vs + g * s_star;
    const ld z0 = zs - v0 * s_star + 0.5L * g * ld(s_star) * s_star;
    st.phase = double(ld(phi_star) - om * s_star);
    st.v = double(v0);
    st.z = double(z0 + (plate == Plate::Bottom ? offset : -offset));
    return between(m, st);
  }

  FlightStart tangent_start(const BeadPlateParams& p, bool at_inflection) {
    const double T = p.drive.period();
    const double ratio = p.gravity_ratio();
    for (int attempt = 0; attempt < 20; ++attempt) {
      const Plate plate = chance(0.5) ? Plate::Bottom : Plate::Top;
      const double s_star = chance(0.2) ? log_uniform(1e-9, 1e-2) * T : uniform(0, 1.5) * T;
      double phi_star = uniform(0, 2 * kPi);
      if (at_inflection && ratio < 1.0) {
        const double alpha = std::asin(ratio);
        // At an inflection, or off it by 1e-15..1e-6 rad: the solver merges pieces
        // shorter than 1e-12 rad, so tangencies that close to a piece end are probed.
        phi_star = (chance(0.5) ? alpha : kPi - alpha) +
                   (chance(0.3) ? 0.0 : log_uniform(1e-15, 1e-6) * (chance(0.5) ? 1.0 : -1.0));
      }
      const double delta = log_uniform(1e-14, 1e-4) * (chance(0.5) ? 1.0 : -1.0);
      FlightStart st;
      if (tangent_start(p, plate, s_star, phi_star, delta, st)) return st;
    }
    return random_start(p);
  }

  FlightStart start(const BeadPlateParams& p) {
    const double u = uniform(0, 1);
    FlightStart st = u < 0.35 ? random_start(p) : u < 0.55 ? leaving_start(p) : tangent_start(p, u > 0.85);
    // Sometimes an unreduced phase: the solver must reduce it itself.
    if (chance(0.1)) st.phase += 2 * kPi * double(std::uniform_int_distribution<int>(-8, 8)(rng));
    return st;
  }
};

}  // namespace

// ---------------------------------------------------------------------------------

TEST_CASE("contact: ContactOptions and the solver validate their arguments") {
  ContactOptions o;
  REQUIRE_NOTHROW(o.validate());
  for (const double bad : {0.0, 1e-18, 0.5, -1e-16, std::nan(""), std::numeric_limits<double>::infinity()}) {
    ContactOptions b;
    b.time_tolerance = bad;
    INFO("time_tolerance = " << bad);
    REQUIRE_THROWS_AS(b.validate(), ParameterError);
    REQUIRE_THROWS_AS(ContactSolver(BeadPlateParams{}, b), ParameterError);
  }
  ContactOptions b;
  b.max_pieces = 0;
  REQUIRE_THROWS_AS(b.validate(), ParameterError);
  b = {};
  b.max_root_iterations = 3;
  REQUIRE_THROWS_AS(b.validate(), ParameterError);
  BeadPlateParams p;
  p.room = -1.0;
  REQUIRE_THROWS_AS(ContactSolver(p), ParameterError);
}

TEST_CASE("contact: FlightGap agrees with the direct closed form") {
  // FlightGap evaluates by increments; the closed form is evaluated directly in long double.
  constexpr double kUlps = 64.0;  // rounding of the increments, in ulps of the gap's terms
  Generator gen(11);
  for (int i = 0; i < 2000; ++i) {
    const BeadPlateParams p = gen.params();
    const FlightStart st = gen.random_start(p);
    const FlightGap gap(PlateMotion::of(p), p.gravity, st);
    const ExactFlight f = ExactFlight::of(p, st);
    const double s = gen.uniform(0, 3) * p.drive.period();
    for (const Plate pl : {Plate::Bottom, Plate::Top}) {
      INFO(describe(p, st) << " s=" << s);
      REQUIRE(std::abs(gap.gap(pl, s) - f.gap(pl, s)) <= kUlps * kEps * f.term_scale(s));
      REQUIRE(std::abs(gap.gap_rate(pl, s) - f.rate(pl, s)) <= kUlps * kEps * f.rate_scale(s));
    }
    REQUIRE(std::abs(gap.height(s) - f.height(s)) <= kUlps * kEps * f.term_scale(s));
    REQUIRE(gap.bottom(0.0) + gap.top(0.0) == Approx(p.room).epsilon(kFewRoundings));
  }
  // A bead exactly at a plate sees a gap of exactly zero at s = 0.
  BeadPlateParams p;
  const PlateMotion m = PlateMotion::of(p);
  for (double phase : {0.0, 0.3, 2.0, 4.5, 6.2}) {
    const FlightGap on_bottom(m, p.gravity, {m.contact_height(Plate::Bottom, phase), m.velocity(phase), phase});
    REQUIRE(on_bottom.bottom(0.0) == 0.0);
    REQUIRE(on_bottom.bottom_rate(0.0) == 0.0);
  }
}

TEST_CASE("contact: known answers with static plates (closed-form roots)") {
  // Γ = 0: the plates are at 0 and H, the flight is a parabola with a closed-form landing.
  constexpr double kRel = 8 * kEps;  // the quadratic roots below, evaluated in long double
  BeadPlateParams p;
  p.drive.amplitude = 0.0;
  p.room = 0.5;
  const ContactSolver solver(p);
  const double T = p.drive.period();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const ld z0 = 0.5L * U(rng);
    const ld v0 = 40.0L * (U(rng) - 0.5L);
    const ld g = 980;
    // Apex above H -> top contact at the smaller root of z0 + v0 s - g s²/2 = H.
    const ld disc_top = v0 * v0 - 2 * g * (0.5L - z0);
    ld s_true;
    Plate plate;
    if (v0 > 0 && disc_top > 0) {
      s_true = (v0 - std::sqrt(disc_top)) / g;
      plate = Plate::Top;
    } else {
      s_true = (v0 + std::sqrt(v0 * v0 + 2 * g * z0)) / g;
      plate = Plate::Bottom;
    }
    const Contact c = solver.first_contact({double(z0), double(v0), U(rng) * 2 * kPi});
    INFO("z0=" << double(z0) << " v0=" << double(v0));
    REQUIRE(c.found());
    REQUIRE(c.plate == plate);
    const ld w = std::abs(v0 - g * s_true);
    // Grazing top contacts are ill-conditioned: allow the rounding of the gap over the rate.
    const ld allowed = std::max<ld>(ld(kSolverTol) * T, kRel * s_true) + kDepthUlps * kEps / std::max<ld>(w, 1e-300L);
    REQUIRE(std::abs(ld(c.time) - s_true) <= allowed);
    REQUIRE(c.approach_speed == Approx(double(w)).margin(kSpeedRel));
  }
  // g = 0, Γ = 0: uniform motion.
  p.gravity = 0.0;
  const ContactSolver free_solver(p);
  for (const double v : {3.0, -0.25, 1e-3}) {
    const Contact c = free_solver.first_contact({0.2, v, 1.0});
    REQUIRE(c.found());
    REQUIRE(c.plate == (v > 0 ? Plate::Top : Plate::Bottom));
    REQUIRE(c.time == Approx((v > 0 ? 0.3 : 0.2) / std::abs(v)).epsilon(kFewRoundings));
  }
  REQUIRE(free_solver.first_contact({0.2, 0.0, 1.0}).status == ContactStatus::Never);
}

TEST_CASE("contact: known answers with moving plates (chosen contact times)") {
  // Build a flight that hits a plate at a chosen s* with a chosen approach speed w, keep
  // only those the certified scan proves free of earlier contacts, and ask for s* back.
  Generator gen(2024);
  Tally tally;
  int tested = 0;
  for (int i = 0; i < 20000 && tested < 3000; ++i) {
    BeadPlateParams p = gen.params();
    const PlateMotion m = PlateMotion::of(p);
    const double T = p.drive.period();
    const Plate plate = gen.chance(0.5) ? Plate::Bottom : Plate::Top;
    const ld s_star = gen.uniform(0.01, 1.2) * T;
    const ld phi_star = gen.uniform(0, 2 * kPi);
    const ld w = gen.log_uniform(1e-3, 1.0) * Generator::speed_scale(p);
    const ld g = p.gravity, amp = m.amplitude, om = m.omega;
    const ld zs = (plate == Plate::Top ? ld(p.room) : 0.0L) + amp * std::sin(phi_star);
    const ld vs = amp * om * std::cos(phi_star) + (plate == Plate::Bottom ? -w : w);
    const ld v0 = vs + g * s_star;
    FlightStart st;
    st.phase = double(phi_star - om * s_star);
    st.v = double(v0);
    st.z = double(zs - v0 * s_star + 0.5L * g * s_star * s_star);
    if (!Generator::between(m, st)) continue;
    // The rounded start moves the contact by at most its rounding over w.
    ExactFlight f = ExactFlight::of(p, st);
    const ld depth = kDepthUlps * kEps * f.term_scale(s_star);
    const ld before = s_star - 1e3L * depth / w;
    // Require a strictly clear flight until just before s*, and the other plate clear.
    const Plate other = plate == Plate::Bottom ? Plate::Top : Plate::Bottom;
    if (!certify_clear(f, plate, 0, before, -depth).clear) continue;
    if (!certify_clear(f, other, 0, s_star + T * 1e-9L, -depth).clear) continue;
    ++tested;
    const Contact c = ContactSolver(p).first_contact(st);
    INFO(describe(p, st) << " chosen s*=" << double(s_star));
    REQUIRE(c.found());
    REQUIRE(c.plate == plate);
    // The chosen time, within the bracket plus the rounding of the start over w.
    const ld allowed = std::max<ld>(ld(kSolverTol) * T, kBracketUlps * kEps * s_star) + 4.0L * depth / w;
    REQUIRE(std::abs(ld(c.time) - s_star) <= allowed);
    REQUIRE(c.approach_speed == Approx(double(w)).epsilon(kSpeedRel));
    REQUIRE(check_solve(p, st, c, tally) == "");
  }
  INFO("tested " << tested);
  REQUIRE(tested >= 1000);
}

TEST_CASE("contact: beads at a plate, leaving or pressed") {
  BeadPlateParams p;  // Γ = 0.1, f = 50, H = 0.5, g = 980: Γω² ≈ 10 g
  const PlateMotion m = PlateMotion::of(p);
  const ContactSolver solver(p);
  const double ratio = p.gravity_ratio();
  for (const Plate plate : {Plate::Bottom, Plate::Top}) {
    const double sign = plate == Plate::Bottom ? 1.0 : -1.0;
    // Pressed (the plate's acceleration relative to the bead pushes it) and at rest
    // relative to the plate: collides at once, s = 0.
    const double pressed_phase = plate == Plate::Bottom ? 1.5 * kPi : 0.5 * kPi;
    FlightStart st{m.contact_height(plate, pressed_phase), m.velocity(pressed_phase), pressed_phase};
    Contact c = solver.first_contact(st);
    REQUIRE(c.found());
    REQUIRE(c.plate == plate);
    REQUIRE(c.time == 0.0);
    // Approaching it: s = 0 as well.
    st.v -= sign * 1e-3;
    c = solver.first_contact(st);
    REQUIRE(c.found());
    REQUIRE(c.time == 0.0);
    REQUIRE(c.approach_speed == Approx(1e-3).epsilon(kSpeedRel));
    // Leaving with a tiny speed while pressed: comes back after 2w/|a| (a the relative
    // acceleration, constant to O(ω·2w/|a|) over so short a flight), never at s = 0.
    constexpr double kShortFlightRel = 1e-3;  // >> ω·2w/|a| <= 1e-8 for the w below
    const double relative_accel = std::abs(-p.gravity + p.drive.peak_acceleration() * std::sin(pressed_phase));
    for (const double w : {1e-12, 1e-9, 1e-6}) {
      st.v = m.velocity(pressed_phase) + sign * w;
      c = solver.first_contact(st);
      INFO(to_string(plate) << " w=" << w);
      REQUIRE(c.found());
      REQUIRE(c.plate == plate);
      REQUIRE(c.time > 0.0);
      REQUIRE(c.time == Approx(2 * w / relative_accel).epsilon(kShortFlightRel));
    }
    // Released exactly where the plate lets go (sin φ = g/(Γω²), rising for the bottom,
    // falling for the top) at zero relative speed: no contact at s = 0.
    const double alpha = std::asin(ratio);
    const double release = plate == Plate::Bottom ? alpha + 1e-9 : kPi - alpha + 1e-9;
    st = {m.contact_height(plate, release), m.velocity(release), release};
    c = solver.first_contact(st);
    REQUIRE(c.found());
    REQUIRE(c.time > 0.01 * p.drive.period());
  }
}

TEST_CASE("contact: g = 0, a bead drifting off the top of the plate's stroke") {
  // The bottom plate's crest is z = Γ at φ = π/2: a bead left there with a small upward
  // speed w never meets it again and reaches the top plate's reach H - Γ at (H - 2Γ)/w.
  BeadPlateParams p;
  p.gravity = 0.0;
  const ContactSolver solver(p);
  const PlateMotion m = PlateMotion::of(p);
  for (const double w : {1e-3, 1e-6, 1e-9}) {
    const double phase = kPi / 2;
    const double v = m.velocity(phase) + w;  // the plate's speed there is ~1e-15, not 0
    const Contact c = solver.first_contact({m.contact_height(Plate::Bottom, phase), v, phase});
    INFO(c.report());
    REQUIRE(c.found());
    REQUIRE(c.plate == Plate::Top);
    const double reach = (p.room - 2 * p.drive.amplitude) / v;
    // Far ahead (up to 3e8 s) the double phase ωs is good to ~ωs·eps: allow that much
    // relative slack, and two periods for the plate's lowest point to come round.
    constexpr double kFarRel = 1e-9;
    REQUIRE(c.time >= reach * (1 - kFarRel));
    REQUIRE(c.time <= reach + 2 * p.drive.period() + reach * kFarRel);
    REQUIRE(c.evaluations <= kMaxEvaluations);
  }
}

TEST_CASE("contact: random configurations against the certified brute-force scan") {
  // 10^5 seeded configurations over Γ in [0, 0.5], f in [1, 1e4], H in [1e-3, 2],
  // g in {0, 980}: random starts, beads just leaving a plate, trajectories tangent to a
  // plate moved by ±δ (δ in [1e-14, 1e-4]), tangents at the inflection phases.
  constexpr int kConfigs = 100000;
  const char* seed_env = std::getenv("SYNCSEG_CONTACT_SEED");  // for off-line soak runs only
  Generator gen(seed_env ? std::strtoull(seed_env, nullptr, 0) : 0x5eed5eedULL);
  Tally tally;
  long ratio_below_one = 0, ratio_above_one = 0, no_gravity = 0;
  for (int i = 0; i < kConfigs; ++i) {
    const BeadPlateParams p = gen.params();
    const FlightStart st = gen.start(p);
    (p.gravity == 0.0 ? no_gravity : p.drive.peak_acceleration() < p.gravity ? ratio_below_one : ratio_above_one)++;
    const Contact c = ContactSolver(p).first_contact(st);
    const std::string problem = check_solve(p, st, c, tally);
    if (!problem.empty()) {
      INFO("config " << i << ": " << describe(p, st) << "\n  " << c.report() << "\n  " << problem);
      REQUIRE(problem.empty());
    }
  }
  std::printf(
      "contact scan: %ld configs (%ld with Γω² < g, %ld with Γω² > g, %ld with g = 0): %ld found, %ld never,\n"
      "  %ld genuine crossings, %ld grazing, %ld at s = 0; max time error %.3g periods (ill-conditioned grazing included),\n"
      "  %.3g of the allowed bound in the linear regime, %.3g periods where well conditioned; deepest pre-contact gap %.3g of the depth tolerance,\n"
      "  max |gap at contact| %.3g of its tolerance; max %d evaluations and %d pieces per solve;\n"
      "  %ld crossings with the reported error checked, max true/bound %.3g; %ld scan intervals unresolved\n",
      tally.configs, ratio_below_one, ratio_above_one, no_gravity, tally.found, tally.never, tally.crossings,
      tally.grazing, tally.immediate, tally.max_time_error_periods, tally.max_time_error_ratio,
      tally.max_well_conditioned_error, tally.max_depth_ratio, tally.max_gap_ratio, tally.max_evaluations,
      tally.max_pieces, tally.bound_checked, tally.max_error_over_reported, tally.unresolved);
  REQUIRE(tally.configs == kConfigs);
  // The reported error bounds the true one on many crossings, not one.
  REQUIRE(tally.bound_checked > kConfigs / 4);
  REQUIRE(tally.max_error_over_reported <= 1.0);
  // Every scan proved its interval clear: none left unresolved at the depth limit (an
  // unresolved interval is one where a missed contact could hide).
  REQUIRE(tally.unresolved == 0);
  // Where the root is well conditioned the error is the bracket's: within twice the
  // default tolerance (measured 2.4e-16 periods).
  REQUIRE(tally.max_well_conditioned_error <= 2.0 * kSolverTol);
  REQUIRE(tally.crossings > kConfigs / 2);
  REQUIRE(ratio_below_one > 1000);
  REQUIRE(ratio_above_one > 1000);
  REQUIRE(tally.max_evaluations <= kMaxEvaluations);
}
