#include "syncseg/ps_analysis/orbit_solver.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multiroots.h>

#include <Eigen/LU>
#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <memory>
#include <sstream>

#include "syncseg/core/constants.hpp"
#include "syncseg/core/contact.hpp"

namespace syncseg::ps {
namespace {

using core::kInf;
using core::kPi;
using core::kTwoPi;
using core::QuietPolicy;

// core's first-contact solver must place each impact where the orbit equations do, to
// within this many periods: the two agree to ~1e-15 T for a real orbit, and any other
// first contact (a plate crossed mid-flight) differs by a sizeable fraction of T.
constexpr double kSolverAgreement = 1e-9;

// Critical points of a gap closer than this (in periods) to a flight's ends are the
// impacts themselves, not interior minima.
constexpr double kEndExclusion = 1e-12;

// In the pole zone of Γ(T1) at g > 0 (kPoleZone, shared with find_windows) the fold sits
// at δ/T ≈ 1.3(1-ε)g/(ω²H) from the pole (3e-11 at ε = 1 - 1e-9, f = 50; down to the
// 2e-15 OrbitParams::validate admits), a few ulps of T1 at worst. There the family is sampled evenly in ln|δ| (a fold is O(1) wide in it; 4 per octave keeps the
// two roots of a fold apart from its extremum) down to 2^-kPoleDeepest T, and roots are
// bracketed in ln|δ|.
constexpr int kPoleSamplesPerOctave = 4;
constexpr int kPoleDeepest = 56;

template <class F>
double bracketed_root(F f, double a, double b, double fa, double fb, double tol) {
  if (fa == 0.0) return a;
  if (fb == 0.0) return b;
  boost::uintmax_t iters = 200;
  auto close = [tol](double x, double y) { return std::abs(y - x) <= tol; };
  const auto r = boost::math::tools::toms748_solve(f, a, b, fa, fb, close, iters, QuietPolicy());
  return 0.5 * (r.first + r.second);
}

// The minimum of a unimodal function on [a, b], by repeated sampling: the true minimum
// lies within one sample spacing of the least sample, so each round shrinks the interval
// by kZoomSamples/2. Stops at width `tol` or as soon as a negative value is found.
constexpr int kZoomSamples = 16;
constexpr int kMaxZoomRounds = 40;

template <class F>
std::pair<double, double> zoom_minimum(F objective, double a, double b, double tol) {
  double best_x = 0.5 * (a + b), best = objective(best_x);
  for (int round = 0; round < kMaxZoomRounds && b - a > tol && !(best < 0.0); ++round) {
    const double h = (b - a) / kZoomSamples;
    for (int j = 0; j <= kZoomSamples; ++j) {
      const double x = a + h * j;
      const double v = objective(x);
      if (v < best) {
        best = v;
        best_x = x;
      }
    }
    a = std::max(a, best_x - h);
    b = std::min(b, best_x + h);
  }
  return {best_x, best};
}

}  // namespace

std::string Admissibility::report() const {
  std::ostringstream out;
  out.precision(6);
  out << (admissible() ? "admissible" : "NOT admissible") << " (approach bottom " << approach_bottom << ", top "
      << approach_top << ", clearance " << clearance << (solver_agrees ? ", solver agrees)" : ", solver disagrees)");
  return out.str();
}

namespace {

// The least interior local minimum of either gap over (0, tau), given the gaps, the bottom
// gap's rate and curvature as functions of the time s since the start at plate phase
// phase0 (the top gap's rate is the bottom's negated, as the plates move together).
// Critical points within start_exclusion of the start, or kEndExclusion·T of the end, are
// the impacts themselves.
template <class Bottom, class Top, class Rate>
double least_interior_minimum(Bottom bottom, Top top, Rate rate, double bottom_curvature0, double omega,
                              double amplitude, double gravity, double phase0, double tau, double start_exclusion) {
  const double accel = amplitude * omega * omega;
  const double ratio = accel > 0.0 ? gravity / accel : kInf;
  const double period = kTwoPi / omega;
  const double end_gap = kEndExclusion * period;

  // A departure with zero relative speed: the gap grows only if the curvature lets it.
  double least = kInf;
  if (bottom(0.0) <= 0.0 && rate(0.0) == 0.0 && bottom_curvature0 < 0.0) least = 0.0;
  if (top(0.0) <= 0.0 && rate(0.0) == 0.0 && bottom_curvature0 > 0.0) least = 0.0;

  // Piece ends: inflections of the gaps (sin φ = g/(Γω²)) inside (0, tau).
  std::vector<double> cuts{0.0};
  if (ratio < 1.0) {
    const double alpha = std::asin(ratio);
    const double turns_end = (phase0 + omega * tau) / kTwoPi + 1.0;
    for (double k = 0.0; k <= turns_end; k += 1.0)
      for (const double theta : {alpha, kPi - alpha}) {
        const double s = (theta + kTwoPi * k - phase0) / omega;
        if (s > 0.0 && s < tau) cuts.push_back(s);
      }
  }
  cuts.push_back(tau);
  std::sort(cuts.begin(), cuts.end());

  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double p = cuts[i], q = cuts[i + 1];
    if (q <= p) continue;
    const double rp = rate(p), rq = rate(q);
    if ((rp < 0.0) == (rq < 0.0) || rp == 0.0 || rq == 0.0) continue;
    const double c = bracketed_root(rate, p, q, rp, rq, 1e-16 * period);
    if (c <= start_exclusion || c >= tau - end_gap) continue;
    // Bottom rate - -> +: a minimum of the bottom gap; + -> -: a minimum of the top gap.
    least = std::min(least, rp < 0.0 ? bottom(c) : top(c));
  }
  return least;
}

// sin x - x for |x| < 0.5 by its series (the difference loses ~log10(6/x²) digits): terms
// down to x^17/17! < 1e-17 |x³/6| at |x| = 0.5.
double sin_minus_x(double x) {
  const double x2 = x * x;
  double sum = 0.0, term = x;
  for (int k = 1; k <= 8; ++k) {
    term *= -x2 / double((2 * k) * (2 * k + 1));
    sum += term;
  }
  return sum;
}

// The clearance of an orbit's flight that starts with an impact on `from` at phase phi0:
// the gap to that plate is exactly 0 at s = 0 and its rate exactly ε times the impact's
// approach speed (w - u = ε(u - v) by the impact law), where core's FlightGap recomputes
// both from rounded heights and velocities (~1e-17 in the gap, ~1e-16 Γω in the rate). At
// ε -> 0 the flight's minimum next to the departure is only ~Γ(φ1 - φ_c)³ deep (φ_c: where
// the plate's deceleration reaches g), so that rounding moved the grazing end by ~1e-6 in
// φ1 and made it depend on the sampling.
double orbit_flight_clearance(const OrbitParams& params, double gamma, core::Plate from, double departure_rate,
                              double phi0, double tau) {
  const double omega = params.omega(), g = params.gravity, H = params.room;
  const double s0 = std::sin(phi0), c0 = std::cos(phi0);
  // Bottom-gap rate at the start: +ε a from the bottom plate; from the top the top gap
  // grows at ε a, so the bottom gap's rate is its negative.
  const double r0 = from == core::Plate::Bottom ? departure_rate : -departure_rate;
  auto increment = [&](double s) {
    const double x = omega * s;
    const double h = std::sin(0.5 * x);
    const double sin_mx = std::abs(x) < 0.5 ? sin_minus_x(x) : std::sin(x) - x;
    return r0 * s - 0.5 * g * s * s - gamma * (s0 * (-2.0 * h * h) + c0 * sin_mx);
  };
  auto rate = [&](double s) {
    const double x = omega * s;
    const double h = std::sin(0.5 * x), c = std::cos(0.5 * x);
    return r0 - g * s - gamma * omega * (c0 * (-2.0 * h * h) - s0 * (2.0 * h * c));
  };
  const double bottom0 = from == core::Plate::Bottom ? 0.0 : H, top0 = H - bottom0;
  auto bottom = [&](double s) { return bottom0 + increment(s); };
  auto top = [&](double s) { return top0 - increment(s); };
  const double curvature0 = -g + gamma * omega * omega * s0;
  const double phase0 = phi0 - kTwoPi * std::floor(phi0 / kTwoPi);  // in [0, 2π), for the cuts
  // With the start exact, a minimum next to it is real, however close: at ε = 0 one at
  // s ~ 2|κ0|/(Γω³) (κ0 the departure's relative curvature) marks a bead that cannot leave.
  return least_interior_minimum(bottom, top, rate, curvature0, omega, gamma, g, phase0, tau, 0.0);
}

}  // namespace

double flight_clearance(const core::FlightGap& gap, double tau) {
  const auto& plates = gap.plates();
  return least_interior_minimum([&](double s) { return gap.bottom(s); }, [&](double s) { return gap.top(s); },
                                [&](double s) { return gap.bottom_rate(s); }, gap.bottom_curvature(0.0), plates.omega,
                                plates.amplitude, gap.gravity(), gap.start_phase(), tau,
                                kEndExclusion * kTwoPi / plates.omega);
}

Admissibility check_admissibility(const OrbitParams& params, const Orbit& o) {
  Admissibility a;
  const double omega = params.omega();
  const double u1 = o.gamma * omega * std::cos(o.phi1);
  const double u2 = o.gamma * omega * std::cos(o.phi2);
  a.approach_bottom = u1 - o.V;
  a.approach_top = o.V_top - u2;
  const core::BeadPlateParams bp = params.at(o.gamma);
  const core::PlateMotion plates = core::PlateMotion::of(bp);
  const core::FlightStart up{plates.contact_height(core::Plate::Bottom, o.phi1), o.w1, o.phi1};
  const core::FlightStart down{plates.contact_height(core::Plate::Top, o.phi2), o.w2, o.phi2};
  const double eps = params.restitution;
  a.clearance = std::min(orbit_flight_clearance(params, o.gamma, core::Plate::Bottom, eps * a.approach_bottom, o.phi1, o.T1),
                         orbit_flight_clearance(params, o.gamma, core::Plate::Top, eps * a.approach_top, o.phi2, o.T2));

  const core::ContactSolver solver(bp);
  const double tol = kSolverAgreement * params.period();
  const core::Contact c_up = solver.first_contact(up);
  const core::Contact c_down = solver.first_contact(down);
  a.solver_agrees = c_up.found() && c_up.plate == core::Plate::Top && std::abs(c_up.time - o.T1) <= tol &&
                    c_down.found() && c_down.plate == core::Plate::Bottom && std::abs(c_down.time - o.T2) <= tol;
  return a;
}

void OrbitSolverOptions::validate() const {
  if (grid < 16) throw core::ParameterError("orbit_solver.grid", grid, ">= 16");
  core::require_in_closed("orbit_solver.time_tolerance", time_tolerance, 1e-17, 1e-6);
  core::require_in_closed("orbit_solver.edge", edge, 1e-15, 1e-2);
}

std::size_t OrbitSet::admissible_count() const {
  return std::size_t(std::count_if(orbits.begin(), orbits.end(), [](const auto& o) { return o.admissible(); }));
}

std::size_t OrbitSet::stable_count() const {
  return std::size_t(
      std::count_if(orbits.begin(), orbits.end(), [](const auto& o) { return o.admissible() && o.stable(); }));
}

std::string OrbitSet::report() const {
  std::ostringstream out;
  out.precision(10);
  out << "Gamma = " << gamma << ": " << orbits.size() << " solutions, " << admissible_count() << " admissible, "
      << stable_count() << " stable; max scaled residual " << max_residual << "\n";
  for (const auto& o : orbits) {
    out << "  " << o.orbit.report() << "\n    " << o.multipliers.report() << "; " << o.admissibility.report()
        << "; residual " << o.residual << "\n";
  }
  return out.str();
}

OrbitInfo analyse_orbit(const OrbitParams& params, const Orbit& orbit) {
  OrbitInfo info;
  info.orbit = orbit;
  info.D = orbit_jacobian(params, orbit);
  info.multipliers = multipliers(info.D);
  info.admissibility = check_admissibility(params, orbit);
  info.residual =
      scaled_residual(params, orbit.gamma, orbit_residuals(params, orbit.gamma, orbit.V, orbit.phi1, orbit.T1));
  info.recovery_time = recovery_time(info.multipliers, params.period());
  return info;
}

namespace {

struct PolishData {
  const OrbitParams* params;
  double gamma;
};

int polish_residuals(const gsl_vector* x, void* data, gsl_vector* f) {
  const auto* d = static_cast<const PolishData*>(data);
  const Eigen::Vector3d r =
      orbit_residuals(*d->params, d->gamma, gsl_vector_get(x, 0), gsl_vector_get(x, 1), gsl_vector_get(x, 2));
  const double v_scale = d->gamma * d->params->omega() + 1.0;
  const double z_scale = d->params->room + d->gamma;
  gsl_vector_set(f, 0, r(0) / v_scale);
  gsl_vector_set(f, 1, r(1) / z_scale);
  gsl_vector_set(f, 2, r(2) / z_scale);
  return GSL_SUCCESS;
}

// GSL's hybrid multiroot solver on (V, φ1, T1), started at the orbit: the second route.
void polish(const OrbitParams& params, OrbitInfo& info) {
  gsl_set_error_handler_off();
  PolishData data{&params, info.orbit.gamma};
  gsl_multiroot_function fn{&polish_residuals, 3, &data};
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> x(gsl_vector_alloc(3), &gsl_vector_free);
  gsl_vector_set(x.get(), 0, info.orbit.V);
  gsl_vector_set(x.get(), 1, info.orbit.phi1);
  gsl_vector_set(x.get(), 2, info.orbit.T1);
  std::unique_ptr<gsl_multiroot_fsolver, decltype(&gsl_multiroot_fsolver_free)> s(
      gsl_multiroot_fsolver_alloc(gsl_multiroot_fsolver_hybrids, 3), &gsl_multiroot_fsolver_free);
  gsl_multiroot_fsolver_set(s.get(), &fn, x.get());
  for (int iter = 0; iter < 50; ++iter) {
    if (gsl_multiroot_test_residual(s->f, 1e-15) == GSL_SUCCESS) break;
    if (gsl_multiroot_fsolver_iterate(s.get()) != GSL_SUCCESS) break;
  }
  const double V = gsl_vector_get(s->x, 0), phi1 = gsl_vector_get(s->x, 1), T1 = gsl_vector_get(s->x, 2);
  info.polish_residual = scaled_residual(params, info.orbit.gamma, orbit_residuals(params, info.orbit.gamma, V, phi1, T1));
  info.polish_shift = std::max(std::abs(phi1 - info.orbit.phi1), std::abs(T1 - info.orbit.T1) * params.omega());
  // Keep the better of the two routes (the 1D root is exact in T1 up to the family's own
  // rounding, which grows near its pole at T1 = T/2).
  if (info.polish_residual < info.residual && std::isfinite(phi1) && T1 > 0.0 && T1 < params.period()) {
    const double polish_residual = info.polish_residual, polish_shift = info.polish_shift;
    const bool line = info.symmetric_line;
    info = analyse_orbit(params, complete_orbit(params, info.orbit.gamma, phi1, T1));
    info.polish_residual = polish_residual;
    info.polish_shift = polish_shift;
    info.symmetric_line = line;
  }
}

}  // namespace

OrbitSet all_orbits(const OrbitParams& params, double gamma, const OrbitSolverOptions& options) {
  options.validate();
  core::require_non_negative("drive.amplitude", gamma);
  const OrbitFamily family(params);
  OrbitSet set;
  set.gamma = gamma;
  const double T = params.period();

  // Every sample and root is named by δ = T1 - T/2, exact: near the pole of Γ(T1) at g > 0
  // the fold sits within ~1.3(1-ε)g/(ω²H)·T of T/2, a few ulps of T1 at worst.
  auto excess = [&](double delta) {
    ++set.family_evaluations;
    const auto p = family.at_offset(delta);
    return p.regular ? p.gamma - gamma : core::kNaN;
  };
  const bool pole = params.gravity > 0.0;
  const double zone = kPoleZone * T;
  std::vector<double> t;  // δ of the samples
  for (int i = 0; i < options.grid; ++i) {
    const double delta = T * (options.edge + (1.0 - 2.0 * options.edge) * double(i) / double(options.grid - 1)) - 0.5 * T;
    if (!pole || std::abs(delta) > zone) t.push_back(delta);
  }
  if (pole) {
    // The pole zone, sampled evenly in ln|δ| on both sides, from its edge down past the
    // closest fold validate() admits (2e-15 T).
    for (int j = 0;; ++j) {
      const double d = zone * std::exp2(-double(j) / kPoleSamplesPerOctave);
      if (d < std::ldexp(T, -kPoleDeepest)) break;
      t.push_back(-d);
      t.push_back(d);
    }
  }
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  const int n = int(t.size());
  std::vector<double> f(t.size());
  for (int i = 0; i < n; ++i) f[i] = excess(t[i]);

  // Each cell (or triple of samples) is searched in one coordinate x: u = ln|δ/T| when all
  // its samples lie in the pole zone on one side (a fold ~1e-14 T from the pole is then
  // O(1) wide, and the bracket tolerance is relative to δ), else δ/T.
  struct Coord {
    double side = 0.0;  // 0: x = δ/T; ±1: x = ln|δ/T| on that side of the pole
    double T = 1.0;
    double x(double delta) const { return side == 0.0 ? delta / T : std::log(std::abs(delta) / T); }
    double delta(double x) const { return side == 0.0 ? x * T : side * T * std::exp(x); }
  };
  auto coord_for = [&](std::initializer_list<int> idx) {
    Coord c;
    c.T = T;
    if (!pole) return c;
    const double side = t[*idx.begin()] > 0.0 ? 1.0 : -1.0;
    for (const int k : idx)
      if (!(std::abs(t[k]) <= zone) || t[k] * side <= 0.0) return c;
    c.side = side;
    return c;
  };
  const double xtol = options.time_tolerance;  // in periods (linear) or relative in δ (log)
  // A root at δ_a..δ_b within x in [xa, xb] (either order).
  auto root_in = [&](const Coord& c, double xa, double xb, double fa, double fb) {
    auto g = [&](double x) { return excess(c.delta(x)); };
    if (xa > xb) {
      std::swap(xa, xb);
      std::swap(fa, fb);
    }
    return c.delta(bracketed_root(g, xa, xb, fa, fb, xtol));
  };

  std::vector<double> roots;  // δ
  for (int i = 0; i < n; ++i) {
    if (f[i] == 0.0) roots.push_back(t[i]);
    if (i + 1 < n && std::isfinite(f[i]) && std::isfinite(f[i + 1]) && f[i] != 0.0 && f[i + 1] != 0.0 &&
        (f[i] < 0.0) != (f[i + 1] < 0.0)) {
      const Coord c = coord_for({i, i + 1});
      roots.push_back(root_in(c, c.x(t[i]), c.x(t[i + 1]), f[i], f[i + 1]));
    }
    // Two roots hidden in the cells around a discrete extremum of Γ(T1).
    if (i > 0 && i + 1 < n && std::isfinite(f[i - 1]) && std::isfinite(f[i]) && std::isfinite(f[i + 1])) {
      const bool is_min = f[i] <= f[i - 1] && f[i] <= f[i + 1] && f[i] > 0.0 && f[i - 1] > 0.0 && f[i + 1] > 0.0;
      const bool is_max = f[i] >= f[i - 1] && f[i] >= f[i + 1] && f[i] < 0.0 && f[i - 1] < 0.0 && f[i + 1] < 0.0;
      if (is_min || is_max) {
        const Coord c = coord_for({i - 1, i, i + 1});
        const double sign = is_min ? 1.0 : -1.0;
        auto objective = [&](double x) {
          const double e = excess(c.delta(x));
          return std::isfinite(e) ? sign * e : kInf;
        };
        double xa = c.x(t[i - 1]), xb = c.x(t[i + 1]), fa = f[i - 1], fb = f[i + 1];
        if (xa > xb) {
          std::swap(xa, xb);
          std::swap(fa, fb);
        }
        boost::uintmax_t iters = 200;
        auto m = boost::math::tools::brent_find_minima(objective, xa, xb, 52, iters);
        if (!(m.second < 0.0)) {
          // Brent's method can stop short of a sharp extremum: confirm by zooming on
          // sampled minima.
          const auto z = zoom_minimum(objective, xa, xb, xtol);
          if (z.second < m.second) m = z;
        }
        const double fm = sign * m.second;
        if (std::isfinite(fm) && (fm < 0.0) != (f[i] < 0.0)) {
          roots.push_back(root_in(c, xa, m.first, fa, fm));
          roots.push_back(root_in(c, m.first, xb, fm, fb));
        } else if (std::abs(fm) <= 1e-14 * std::max(gamma, 1e-300)) {
          roots.push_back(c.delta(m.first));  // a double root: Γ sits exactly on a fold
        }
      }
    }
  }
  // The same root found twice (from a sample and a bracket, or both sides of an extremum)
  // differs by about the bracket tolerance: in T1 away from the pole, relative in δ in it.
  auto root_tol = [&](double d) { return xtol * (pole && std::abs(d) <= zone ? std::abs(d) : T); };
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end(),
                          [&](double a, double b) { return std::abs(a - b) <= 4.0 * std::max(root_tol(a), root_tol(b)); }),
              roots.end());

  for (const double delta : roots) {
    // At g = 0 the family's point at T1 = T/2 is the pitchfork orbit, which the symmetric
    // line below lists.
    if (!pole && std::abs(delta) <= 4.0 * root_tol(delta)) continue;
    const auto p = family.at_offset(delta);
    if (!p.regular) continue;
    OrbitInfo info = analyse_orbit(params, complete_orbit(params, gamma, p.phi1, 0.5 * T + delta));
    if (options.polish) polish(params, info);
    set.orbits.push_back(info);
  }

  // g = 0: the symmetric orbits fill the line m·y = h at T1 = T/2 (M(T/2) has rank one).
  if (params.gravity == 0.0) {
    Eigen::Matrix2d M;
    Eigen::Vector2d c;
    family.system(0.5 * T, M, c);
    const Eigen::Vector2d m = M.row(0).transpose();
    const double h = c(0);
    const Eigen::Vector2d y0 = (h / m.squaredNorm()) * m;
    const Eigen::Vector2d along(-m(1) / m.norm(), m(0) / m.norm());
    const double d2 = gamma * gamma - y0.squaredNorm();
    if (d2 >= 0.0) {
      const double d = std::sqrt(d2);
      for (const double s : d > 0.0 ? std::vector<double>{-d, d} : std::vector<double>{0.0}) {
        const Eigen::Vector2d y = y0 + s * along;
        OrbitInfo info = analyse_orbit(params, complete_orbit(params, gamma, std::atan2(y(1), y(0)), 0.5 * T));
        info.symmetric_line = true;
        if (options.polish) polish(params, info);
        set.orbits.push_back(info);
      }
    }
  }
  std::sort(set.orbits.begin(), set.orbits.end(), [](const auto& a, const auto& b) { return a.orbit.T1 < b.orbit.T1; });
  for (const auto& o : set.orbits) set.max_residual = std::max(set.max_residual, o.residual);
  return set;
}

}  // namespace syncseg::ps
