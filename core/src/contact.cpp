#include "syncseg/core/contact.hpp"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "syncseg/core/constants.hpp"

namespace syncseg::core {
namespace {

// Pieces shorter than this (radians of phase) are merged with the next: the curvature
// sign can be wrong only on such a sliver, where a gap can move by ~Γω²(1e-12/ω)², far
// below the rounding of the gap itself.
constexpr double kMinPiecePhase = 1e-12;

// Margin (relative to H + Γ) short of the edge of the contact-free middle band at which a
// band crossing is aimed, so that rounding in the exit time can only make the solver look
// too early, never too late. A bead already within the margin is aimed at the edge itself
// (a slow bead must not crawl through the margin piece by piece: with g = 0 it may take
// for ever).
constexpr double kBandMargin = 1e-9;

// Root brackets are refined to the time tolerance or to this many relative epsilons of
// the time, whichever is wider: a bracket cannot shrink below an ulp of s (for s beyond
// ~2 periods the default tolerance is below one), and TOMS748 would otherwise spend its
// whole iteration budget on a bracket it cannot narrow.
constexpr double kUlpFloor = 2.0 * std::numeric_limits<double>::epsilon();

// Tangent lower bounds this close to zero (relative to H + Γ) are not trusted to prove
// "no contact": the minimum is then located exactly instead.
constexpr double kLowerBoundTrust = 64.0 * std::numeric_limits<double>::epsilon();

// Rounding of a double gap value (FlightGap's increments), in ulps of the size of its terms
// |z0| + H + Γ(1 + |φ0|) + |v0| s + g s²/2 + Γωs: a dozen roundings of terms of that size,
// including sin and cos (≤ 1 ulp each) and the reduction of φ0 by a rounded 2π. Checked
// against a long-double gap in tests/core/contact_test.cpp.
constexpr double kGapRoundingUlps = 16.0;

// sin x - x without cancellation for small |x| (Taylor series to x^15, relative error
// < 1e-17 for |x| < 0.5).
double sin_minus_x(double x) noexcept {
  if (std::abs(x) >= 0.5) return std::sin(x) - x;
  const double x2 = x * x;
  // Horner form of -x^3/3! + x^5/5! - ... - x^15/15!
  double p = -1.0 / 1307674368000.0;  // -1/15!
  p = p * x2 + 1.0 / 6227020800.0;    // +1/13!
  p = p * x2 - 1.0 / 39916800.0;      // -1/11!
  p = p * x2 + 1.0 / 362880.0;        // +1/9!
  p = p * x2 - 1.0 / 5040.0;          // -1/7!
  p = p * x2 + 1.0 / 120.0;           // +1/5!
  p = p * x2 - 1.0 / 6.0;             // -1/3!
  return p * x2 * x;
}

double reduce_phase(double phase) noexcept {
  double r = std::fmod(phase, kTwoPi);
  if (r < 0.0) r += kTwoPi;
  if (r >= kTwoPi) r = 0.0;
  return r;
}

// Smallest u > 0 with z + v u - g u²/2 = z + up (up > 0): reaching a level above while rising.
double time_to_rise(double up, double v, double g) noexcept {
  if (v <= 0.0) return kInf;
  if (g == 0.0) return up / v;
  const double disc = v * v - 2.0 * g * up;
  if (disc < 0.0) return kInf;
  return 2.0 * up / (v + std::sqrt(disc));
}

// Smallest u > 0 with z + v u - g u²/2 = z - down (down > 0): reaching a level below.
double time_to_fall(double down, double v, double g) noexcept {
  if (g == 0.0) return v < 0.0 ? down / -v : kInf;
  const double root = std::sqrt(v * v + 2.0 * g * down);
  return v < 0.0 ? 2.0 * down / (root - v) : (v + root) / g;
}

// The descending crossing of a level below the start, when the start may be below it too
// (used only for the guarantee time): kInf when the parabola never comes down through it.
double time_to_descend_through(double z, double level, double v, double g) noexcept {
  if (z > level) return time_to_fall(z - level, v, g);
  if (g == 0.0) return kInf;
  const double disc = v * v + 2.0 * g * (z - level);
  if (disc < 0.0 || v <= 0.0) return kInf;
  return (v + std::sqrt(disc)) / g;
}

// The solver's private state for one solve: gap evaluator with an evaluation counter.
class Probe {
 public:
  Probe(const FlightGap& gap, int& evaluations) : gap_(gap), evals_(evaluations) {}
  double value(Plate p, double s) const {
    ++evals_;
    return gap_.gap(p, s);
  }
  double rate(Plate p, double s) const {
    ++evals_;
    return gap_.gap_rate(p, s);
  }
  // Both gaps and their rates at s from one evaluation.
  struct Ends {
    double bottom, bottom_rate, top, top_rate;
  };
  Ends ends(double s) const {
    ++evals_;
    const FlightGap::Sample e = gap_.evaluate(s);
    return {gap_.bottom_at_start() + e.increment, e.rate, gap_.top_at_start() - e.increment, -e.rate};
  }
  const FlightGap& gap() const { return gap_; }

 private:
  const FlightGap& gap_;
  int& evals_;
};

// Safeguarded Newton (rtsafe, Numerical Recipes §9.4) for f on [a, b], f(a) and f(b) of
// opposite signs, starting at x0: a Newton step that would leave the bracket, or that is
// not at least halving the step before last, becomes a bisection, so the bracket always
// shrinks; near a simple root each step squares the error. fdf(x, f, df) evaluates f and
// f'. Stops when narrow(a, b) or f = 0; returns the final bracket (a, b) in order, or
// (x, x) at an exact zero.
template <class FdF, class Narrow>
std::pair<double, double> safeguarded_newton(FdF fdf, double a, double b, double fa, double x0, int max_iter,
                                             Narrow narrow, double tiny_floor, int& evaluations) {
  const bool a_positive = fa > 0.0;
  double x = (x0 > a && x0 < b) ? x0 : 0.5 * (a + b);
  double dx_old = b - a, dx = dx_old;
  double f, df;
  fdf(x, f, df);
  ++evaluations;
  for (int it = 0; it < max_iter; ++it) {
    if (f == 0.0) return {x, x};
    if ((f > 0.0) == a_positive) a = x;
    else b = x;
    if (narrow(a, b)) break;
    const bool leaves = ((x - b) * df - f) * ((x - a) * df - f) > 0.0;
    const bool slow = std::abs(2.0 * f) > std::abs(dx_old * df);
    dx_old = dx;
    if (df == 0.0 || leaves || slow) {
      dx = 0.5 * (b - a);
      x = a + dx;
    } else {
      dx = f / df;
      x -= dx;
      // Converged to rounding: step just across the root to close the bracket.
      const double tiny = 0.5 * std::max(tiny_floor, kUlpFloor * std::abs(x));
      if (std::abs(dx) < tiny) x += ((f > 0.0) == (df < 0.0)) ? tiny : -tiny;
      if (!(x > a && x < b)) x = 0.5 * (a + b);
    }
    fdf(x, f, df);
    ++evaluations;
  }
  return {a, b};
}

struct Bracket {
  double lo, hi;   // gap > 0 at lo (or lo == hi), gap <= 0 at hi
  bool exact;      // the contact is exactly at hi (a zero found, or a resting contact)
};

class PieceSearch {
 public:
  PieceSearch(const Probe& probe, double tolerance, int max_iterations)
      : probe_(probe), tol_(tolerance), max_iter_(max_iterations) {}

  // A down-crossing of the gap of `plate` in [p, q], where the gap's curvature has one
  // sign (`convex` true when it is >= 0). `scale` is the length scale for margins.
  // dp, rp, dq, rq: the gap and its rate at p and q.
  std::optional<Bracket> down_crossing(Plate plate, double p, double q, double dp, double rp, double dq,
                                       double rq, bool convex, double scale) const {

    if (dp <= 0.0) {
      // At (or, by rounding, just past) the plate at the start of the piece.
      if (rp < 0.0 || (rp == 0.0 && !convex)) return Bracket{p, p, true};
      // Leaving it: only a concave gap can turn back within the piece.
      if (convex || rq >= 0.0 || dq > 0.0) return std::nullopt;
      const double c = rate_root(plate, p, q);
      const double dc = probe_.value(plate, c);
      if (dc <= 0.0) return Bracket{c, c, true};  // never got clear of the plate
      return Bracket{c, q, false};
    }

    if (!convex) {
      // Concave (or straight): the minimum over the piece is at an end.
      if (dq <= 0.0) return Bracket{p, q, false};
      return std::nullopt;
    }
    // Convex: decreasing, increasing, or an interior minimum.
    if (rq <= 0.0) return dq <= 0.0 ? std::optional<Bracket>(Bracket{p, q, false}) : std::nullopt;
    if (rp >= 0.0) return std::nullopt;
    if (dq <= 0.0) return Bracket{p, q, false};
    // Interior minimum with both ends clear: first the tangents' lower bound, then exactly.
    const double s_star = (dq - dp + rp * p - rq * q) / (rp - rq);
    const double lower = dp + rp * (std::clamp(s_star, p, q) - p);
    if (lower > kLowerBoundTrust * scale) return std::nullopt;
    const double c = rate_root(plate, p, q);
    const double dc = probe_.value(plate, c);
    if (dc <= 0.0) return Bracket{p, c, false};
    return std::nullopt;
  }

  // Refine a bracket on the gap of `plate` to the tolerance; returns (lo, hi) with
  // gap(lo) > 0 >= gap(hi). Safeguarded Newton on (gap, rate) from one evaluation each:
  // a step that leaves the bracket, or does not shrink it fast enough, is a bisection, so
  // the bracket always shrinks; near a transversal root each step squares the error.
  Bracket refine(Plate plate, Bracket b) const {
    if (b.exact || narrow_enough(b.lo, b.hi)) return b;
    const double sign = plate == Plate::Bottom ? 1.0 : -1.0;
    auto eval = [&](double s, double& f, double& r) {
      const Probe::Ends e = probe_.ends(s);
      f = plate == Plate::Bottom ? e.bottom : e.top;
      r = sign * e.bottom_rate;
    };
    const double lo = b.lo, hi = b.hi;
    double f_lo, r_lo, f_hi, r_hi;
    eval(lo, f_lo, r_lo);
    eval(hi, f_hi, r_hi);
    if (f_hi == 0.0) return {hi, hi, true};
    if (!(f_lo > 0.0 && f_hi < 0.0)) return b;  // cannot happen; keep the safe end
    // The start: the root of the gap's quadratic model at lo (its curvature is nearly
    // constant over short flights, where a Newton start far away would only halve its
    // distance per step); the secant point if the model has no root in the bracket.
    double x = lo + f_lo * (hi - lo) / (f_lo - f_hi);
    {
      const double k = sign * probe_.gap().bottom_curvature(lo);
      const double disc = r_lo * r_lo - 2.0 * k * f_lo;
      const double den = disc >= 0.0 ? -r_lo + std::sqrt(disc) : 0.0;
      if (den > 0.0) {
        const double guess = lo + 2.0 * f_lo / den;
        if (guess > lo && guess < hi) x = guess;
      }
    }
    int evals = 0;
    const auto r = safeguarded_newton(
        [&](double t, double& f, double& df) { eval(t, f, df); }, lo, hi, f_lo, x, max_iter_,
        [this](double u, double v) { return narrow_enough(u, v); }, tol_, evals);
    if (r.first == r.second) return {r.first, r.first, true};
    return {r.first, r.second, false};
  }

 private:
  // Root of the gap rate in (p, q), where it changes sign; Newton on the rate with its
  // closed-form derivative, the curvature.
  double rate_root(Plate plate, double p, double q) const {
    const double sign = plate == Plate::Bottom ? 1.0 : -1.0;
    auto fdf = [&](double s, double& f, double& df) {
      f = probe_.rate(plate, s);
      df = sign * probe_.gap().bottom_curvature(s);
    };
    double fp, dp, fq, dq;
    fdf(p, fp, dp);
    fdf(q, fq, dq);
    if (fp == 0.0) return p;
    if (fq == 0.0) return q;
    if ((fp < 0.0) == (fq < 0.0)) return std::abs(fp) < std::abs(fq) ? p : q;
    int evals = 0;
    const double x0 = dp != 0.0 ? p - fp / dp : 0.5 * (p + q);
    const auto r = safeguarded_newton(fdf, p, q, fp, x0, max_iter_,
                                      [this](double u, double v) { return narrow_enough(u, v); }, tol_, evals);
    return 0.5 * (r.first + r.second);
  }

  // A bracket [a, c] is final at the tolerance or a few ulps of the time, whichever is wider.
  bool narrow_enough(double a, double c) const {
    return std::abs(c - a) <= std::max(tol_, kUlpFloor * std::max(std::abs(a), std::abs(c)));
  }

  const Probe& probe_;
  double tol_;
  int max_iter_;
};

}  // namespace

void ContactOptions::validate() const {
  require_in_closed("contact.time_tolerance", time_tolerance, 1e-17, 1e-2);
  if (max_pieces < 1) throw ParameterError("contact.max_pieces", max_pieces, ">= 1");
  if (max_root_iterations < 8)
    throw ParameterError("contact.max_root_iterations", max_root_iterations, ">= 8");
}

std::string Contact::report() const {
  std::ostringstream out;
  out.precision(17);
  switch (status) {
    case ContactStatus::Found:
      out << "contact with the " << to_string(plate) << " plate after " << time << " (error <= "
          << time_error << "), approach speed " << approach_speed;
      break;
    case ContactStatus::Never: out << "no contact ever"; break;
    case ContactStatus::Exhausted: out << "gave up after " << pieces << " pieces"; break;
  }
  out << "; " << evaluations << " evaluations, " << pieces << " pieces";
  return out.str();
}

FlightGap::FlightGap(const PlateMotion& plates, double gravity, const FlightStart& start) noexcept
    : plates_(plates), gravity_(gravity), start_(start), phase0_(reduce_phase(start.phase)) {
  sin0_ = std::sin(phase0_);
  cos0_ = std::cos(phase0_);
  bottom0_ = start.z - plates.amplitude * sin0_;
  top0_ = plates.room + plates.amplitude * sin0_ - start.z;
  rate0_ = start.v - plates.amplitude * plates.omega * cos0_;
}

FlightGap::Sample FlightGap::evaluate(double s) const noexcept {
  // One sincos of ωs/2 gives sin ωs = 2 sin cos, cos ωs - 1 = -2 sin², and (for
  // |ωs| >= 0.5) sin ωs - ωs; below that the series avoids the cancellation.
  const double x = plates_.omega * s;
  const double h = std::sin(0.5 * x), c = std::cos(0.5 * x);
  const double sin_x = 2.0 * h * c, cos_m1 = -2.0 * h * h;
  const double sin_mx = std::abs(x) < 0.5 ? sin_minus_x(x) : sin_x - x;
  Sample out;
  out.increment = rate0_ * s - 0.5 * gravity_ * s * s - plates_.amplitude * (sin0_ * cos_m1 + cos0_ * sin_mx);
  out.rate = rate0_ - gravity_ * s - plates_.amplitude * plates_.omega * (cos0_ * cos_m1 - sin0_ * sin_x);
  return out;
}

double FlightGap::increment(double s) const noexcept { return evaluate(s).increment; }

double FlightGap::bottom_rate(double s) const noexcept { return evaluate(s).rate; }

double FlightGap::bottom_curvature(double s) const noexcept {
  return -gravity_ + plates_.amplitude * plates_.omega * plates_.omega * std::sin(phase0_ + plates_.omega * s);
}

double FlightGap::height(double s) const noexcept {
  return start_.z + start_.v * s - 0.5 * gravity_ * s * s;
}

ContactSolver::ContactSolver(const BeadPlateParams& params, ContactOptions options)
    : params_(params), options_(options), plates_(PlateMotion::of(params)) {
  params_.validate();
  options_.validate();
}

Contact ContactSolver::first_contact(const FlightStart& start) const {
  Contact result;
  const FlightGap gap(plates_, params_.gravity, start);
  const Probe probe(gap, result.evaluations);
  const double period = params_.drive.period();
  const double omega = plates_.omega;
  const double amp = plates_.amplitude;
  const double room = plates_.room;
  const double g = params_.gravity;
  const double tol = options_.time_tolerance * period;
  const double scale = room + amp;
  const PieceSearch search(probe, tol, options_.max_root_iterations);

  // The time the gap's rounding can move a contact: ρ bounds the rounding of a double gap
  // at s (kGapRoundingUlps ulps of its terms); the true gap, within ρ of it and with
  // |d''| <= M, crosses zero within δ of s where w δ - M δ²/2 = ρ.
  const double curvature_bound = g + amp * omega * omega;
  auto rounding_time = [&](double s, double speed) {
    const double terms = std::abs(start.z) + room + amp + amp * std::abs(start.phase) + std::abs(start.v) * s +
                         0.5 * g * s * s + amp * omega * s;
    const double rho = kGapRoundingUlps * std::numeric_limits<double>::epsilon() * terms;
    const double disc = speed * speed - 2.0 * curvature_bound * rho;
    if (disc >= 0.0 && speed > 0.0) return 2.0 * rho / (speed + std::sqrt(disc));
    return curvature_bound > 0.0 ? std::sqrt(2.0 * rho / curvature_bound) : kInf;
  };

  auto found = [&](Plate plate, const Bracket& b) {
    result.status = ContactStatus::Found;
    result.plate = plate;
    result.time = b.hi;
    result.bracket = b.hi - b.lo;
    result.approach_speed = std::max(0.0, -probe.rate(plate, b.hi));
    result.time_error = result.bracket + rounding_time(b.hi, result.approach_speed);
    return result;
  };

  // A bead touching or overlapping a plate and approaching it collides at once.
  for (const Plate plate : {Plate::Bottom, Plate::Top}) {
    const double d0 = probe.value(plate, 0.0);
    const double r0 = probe.rate(plate, 0.0);
    const double curvature = (plate == Plate::Bottom ? 1.0 : -1.0) * gap.bottom_curvature(0.0);
    if (d0 <= 0.0 && (r0 < 0.0 || (r0 == 0.0 && curvature < 0.0)))
      return found(plate, Bracket{0.0, 0.0, true});
  }

  // Inflection phases of the gaps: sin φ = g/(Γω²).
  const double accel = amp * omega * omega;
  const double ratio = accel > 0.0 ? g / accel : kInf;
  const bool has_inflections = ratio < 1.0;
  const double alpha = has_inflections ? std::asin(ratio) : 0.0;
  const double phase0 = gap.start_phase();
  auto next_inflection = [&](double s) {
    if (!has_inflections) return kInf;
    const double psi = phase0 + omega * s + kMinPiecePhase;
    const double base = kTwoPi * std::floor(psi / kTwoPi);
    for (const double theta : {base + alpha, base + kPi - alpha, base + kTwoPi + alpha,
                               base + kTwoPi + kPi - alpha}) {
      if (theta > psi) {
        const double t = (theta - phase0) / omega;
        if (t > s) return t;
      }
    }
    return s + period;  // unreachable: the four candidates span more than a period
  };

  // A time by which a contact is certain: the bead falls through the lowest point the
  // bottom plate reaches, or rises through the highest point the top plate reaches.
  double guarantee = std::min(time_to_descend_through(start.z, -amp, start.v, g),
                              start.z < room + amp ? time_to_rise(room + amp - start.z, start.v, g) : kInf);
  if (!std::isfinite(guarantee) && start.v == 0.0 && g == 0.0) {
    // A bead at rest with no gravity: met within a period iff a plate can reach it.
    const bool reachable = start.z <= amp || start.z >= room - amp;
    if (!reachable || amp == 0.0) {
      result.status = ContactStatus::Never;
      return result;
    }
    guarantee = period;
  }

  // The middle band amp < z < room - amp, out of both plates' reach.
  const bool has_middle = room > 2.0 * amp;
  const double middle_lo = amp;
  const double middle_hi = room - amp;
  const double margin = kBandMargin * scale;

  double s = 0.0;
  Probe::Ends start_ends{};
  double start_at = 0.0;
  bool have_start = false;
  while (result.pieces < options_.max_pieces) {
    // No plate can reach a bead in the middle band: jump to where it leaves it, aiming a
    // margin short of the edge (or, within the margin, at the edge itself).
    if (has_middle) {
      const double z = gap.height(s);
      if (z > middle_lo && z < middle_hi) {
        const double v = start.v - g * s;
        const double up_to = z < middle_hi - margin ? middle_hi - margin : middle_hi;
        const double down_to = z > middle_lo + margin ? middle_lo + margin : middle_lo;
        const double exit = std::min(time_to_rise(up_to - z, v, g), time_to_fall(z - down_to, v, g));
        if (!std::isfinite(exit)) {
          result.status = ContactStatus::Never;
          return result;
        }
        s += exit;
      }
    }
    double q = std::min(next_inflection(s), guarantee);
    if (q <= s) q = std::max(guarantee, s + period);  // past the guarantee: keep scanning (rounding only)
    if (!std::isfinite(q)) {
      result.status = ContactStatus::Never;
      return result;
    }
    ++result.pieces;

    // The bottom gap's curvature sign on the piece; the top gap has the opposite sign.
    const bool bottom_convex = gap.bottom_curvature(0.5 * (s + q)) > 0.0;
    // The end values: a piece starts where the last one ended unless the band skip moved it.
    if (!(have_start && start_at == s)) start_ends = probe.ends(s);
    const Probe::Ends end_ends = probe.ends(q);
    std::optional<Bracket> best;
    Plate best_plate = Plate::Bottom;
    for (const Plate plate : {Plate::Bottom, Plate::Top}) {
      const bool convex = (plate == Plate::Bottom) == bottom_convex;
      const bool bottom = plate == Plate::Bottom;
      const auto b = search.down_crossing(plate, s, q, bottom ? start_ends.bottom : start_ends.top,
                                          bottom ? start_ends.bottom_rate : start_ends.top_rate,
                                          bottom ? end_ends.bottom : end_ends.top,
                                          bottom ? end_ends.bottom_rate : end_ends.top_rate, convex, scale);
      if (!b) continue;
      const Bracket refined = search.refine(plate, *b);
      if (!best || refined.hi < best->hi) {
        best = refined;
        best_plate = plate;
      }
    }
    if (best) return found(best_plate, *best);
    s = q;
    start_ends = end_ends;
    start_at = q;
    have_start = true;
  }
  result.status = ContactStatus::Exhausted;
  return result;
}

}  // namespace syncseg::core
