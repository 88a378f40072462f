#include "syncseg/ps_analysis/precise_reference.hpp"

#include <algorithm>
#include <array>
#include <boost/math/constants/constants.hpp>
#include <boost/multiprecision/cpp_bin_float.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "syncseg/core/params.hpp"

namespace syncseg::ps {
namespace {

namespace mp = boost::multiprecision;
// 50 significant digits; expression templates off so that `auto` holds values.
using Real = mp::number<mp::cpp_bin_float<50>, mp::et_off>;

// Newton's method stops when its step is below this, relative to each unknown's scale:
// six digits above the working precision (1e-50), so that rounding cannot stall it.
const Real kConvergedStep("1e-44");
// Forward-difference step of the Newton Jacobian, relative to each unknown's scale: the
// Jacobian is then good to ~1e-22 (truncation) and 1e-28 (rounding), so each Newton step
// gains at least 22 digits; the root does not depend on it.
const Real kJacobianStep("1e-22");
// A flight's Newton iteration stops at this step, in periods.
const Real kFlightStep("1e-46");
constexpr int kMaxNewtonSteps = 40;
constexpr int kMaxFlightSteps = 100;
constexpr int kOutputDigits = 40;
// Samples per flight when the grazing end's touching point is looked for, besides the
// geometric ones towards both ends, every octave from τ/2 down to τ·2^-60: a
// departure-plate graze at small ε sits right after the impact, at s ≈ sqrt(6εa/(Γω³ cos φ))
// (7e-4 τ at ε = 1e-6, f = 3e4, inside the first uniform cell: with octaves only below
// τ·2^-12 its minimum was missed and Newton diverged).
constexpr int kGrazeScanSamples = 500;
constexpr int kGrazeScanOctaves = 60;

Real pi() { return boost::math::constants::pi<Real>(); }

// Forward-mode dual number: a value and its derivatives along (V, φ) of the impact the
// return map starts from.
struct Dual {
  Real v, dV, dphi;
  Dual() = default;
  Dual(const Real& value) : v(value) {}  // NOLINT: a constant
  Dual(const Real& value, const Real& d0, const Real& d1) : v(value), dV(d0), dphi(d1) {}
};
Dual operator+(const Dual& a, const Dual& b) { return {a.v + b.v, a.dV + b.dV, a.dphi + b.dphi}; }
Dual operator-(const Dual& a, const Dual& b) { return {a.v - b.v, a.dV - b.dV, a.dphi - b.dphi}; }
Dual operator*(const Dual& a, const Dual& b) { return {a.v * b.v, a.dV * b.v + a.v * b.dV, a.dphi * b.v + a.v * b.dphi}; }
Dual operator/(const Dual& a, const Dual& b) {
  const Real q = a.v / b.v;
  return {q, (a.dV - q * b.dV) / b.v, (a.dphi - q * b.dphi) / b.v};
}
Dual sine(const Dual& a) {
  const Real c = cos(a.v);
  return {sin(a.v), c * a.dV, c * a.dphi};
}
Dual cosine(const Dual& a) {
  const Real s = -sin(a.v);
  return {cos(a.v), s * a.dV, s * a.dphi};
}
Real sine(const Real& a) { return sin(a); }
Real cosine(const Real& a) { return cos(a); }
const Real& value(const Dual& a) { return a.v; }

// The physics at one amplitude, in 50 digits: bottom plate at Γ sin(ωt), top at
// H + Γ sin(ωt), impact v -> (1+ε)u − εv, free fall under g.
struct Model {
  Real eps, H, g, omega, T, gamma;
  Model(const OrbitParams& p, const Real& amplitude)
      : eps(p.restitution), H(p.room), g(p.gravity), omega(2 * pi() * Real(p.frequency)), T(1 / Real(p.frequency)),
        gamma(amplitude) {}
  Real length_scale() const { return H + gamma; }
  Real velocity_scale() const { return gamma * omega + g * T; }

  template <class S>
  S takeoff(const S& phase, const S& v_in) const {
    return (1 + eps) * gamma * omega * cosine(phase) - eps * v_in;
  }
  // The gap to the plate a flight arrives at, s after it left the other plate at `phase`
  // with velocity w: (departure plate's height + w s − g s²/2) − arrival plate's height.
  // Upward flights leave the bottom plate (the arrival plate is H higher).
  template <class S>
  S arrival_gap(bool upward, const S& phase, const S& w, const S& s) const {
    const Real base = upward ? Real(-H) : H;
    return base + gamma * sine(phase) + w * s - Real(g / 2) * s * s - gamma * sine(phase + omega * s);
  }
  template <class S>
  S arrival_gap_rate(const S& phase, const S& w, const S& s) const {
    return w - g * s - gamma * omega * cosine(phase + omega * s);
  }
};

template <class S>
struct Flight {
  S tau, v_arrive, phase_arrive;
  bool ok = false;
};

// The flight from an impact at `phase` with incoming velocity v_in to the other plate: its
// duration is the root of the arrival gap nearest tau_seed. One Newton step more after
// convergence makes the derivatives those of the root (the Newton map is stationary there).
template <class S>
Flight<S> fly(const Model& m, bool upward, const S& phase, const S& v_in, const Real& tau_seed) {
  Flight<S> f;
  const S w = m.takeoff(phase, v_in);
  S s(tau_seed);
  for (int i = 0; i < kMaxFlightSteps && !f.ok; ++i) {
    const S step = m.arrival_gap(upward, phase, w, s) / m.arrival_gap_rate(phase, w, s);
    s = s - step;
    if (!isfinite(value(s))) break;
    if (abs(value(step)) <= kFlightStep * m.T) {
      s = s - m.arrival_gap(upward, phase, w, s) / m.arrival_gap_rate(phase, w, s);
      f.ok = true;
    }
  }
  f.tau = s;
  f.v_arrive = w - m.g * s;
  f.phase_arrive = phase + m.omega * s;
  return f;
}

// The one-period map from a bottom impact (V, φ), with its derivatives: D.
struct ReturnMap {
  Eigen::Matrix<Real, 2, 2> D;
  bool ok = false;
};
ReturnMap return_map(const Model& m, const Real& V, const Real& phi, const Real& T1_seed) {
  const Dual v0(V, 1, 0), phi0(phi, 0, 1);
  const Flight<Dual> up = fly(m, true, phi0, v0, T1_seed);
  const Flight<Dual> down = fly(m, false, up.phase_arrive, up.v_arrive, m.T - T1_seed);
  ReturnMap r;
  r.ok = up.ok && down.ok;
  r.D << down.v_arrive.dV, down.v_arrive.dphi, down.phase_arrive.dV, down.phase_arrive.dphi;
  return r;
}

// The half-period map at g = 0 composed with the mirror z -> H − z: (V, φ) -> (−V_top,
// φ2 − π). Its fixed points are the symmetric orbits; its Jacobian K has D = K².
Eigen::Matrix<Real, 2, 2> mirrored_half_map(const Model& m, const Real& V, const Real& phi) {
  const Dual v0(V, 1, 0), phi0(phi, 0, 1);
  const Flight<Dual> up = fly(m, true, phi0, v0, m.T / 2);
  Eigen::Matrix<Real, 2, 2> K;
  K << -up.v_arrive.dV, -up.v_arrive.dphi, up.phase_arrive.dV, up.phase_arrive.dphi;
  if (!up.ok) K.setConstant(std::numeric_limits<Real>::quiet_NaN());
  return K;
}

// Equations (ii), (iii), (i) of the orbit, from the physics: the ascent that leaves the
// bottom plate at φ1 lands on the top plate after T1, the descent lands on the bottom
// plate one period after the start, and arrives with V again. Scaled by H + Γ and Γω + gT.
std::array<Real, 3> orbit_conditions(const Model& m, const Real& V, const Real& phi1, const Real& T1) {
  const Real w1 = m.takeoff(phi1, V);
  const Real V_top = w1 - m.g * T1;
  const Real phi2 = phi1 + m.omega * T1;
  const Real w2 = m.takeoff(phi2, V_top);
  const Real T2 = m.T - T1;
  return {m.arrival_gap(true, phi1, w1, T1) / m.length_scale(),
          m.arrival_gap(false, phi2, w2, T2) / m.length_scale(), (w2 - m.g * T2 - V) / m.velocity_scale()};
}

Real det_shifted(const Eigen::Matrix<Real, 2, 2>& A, int shift) {
  return (A(0, 0) - shift) * (A(1, 1) - shift) - A(0, 1) * A(1, 0);
}

using Vector = std::vector<Real>;
using System = std::function<Vector(const Vector&)>;

struct NewtonOutcome {
  Vector x;
  Real step = std::numeric_limits<Real>::infinity();  // last step, relative to the scales
  Vector last_step;                                   // its components, absolute
  int iterations = 0;
  bool converged = false;
};

bool all_finite(const Vector& v) {
  return std::all_of(v.begin(), v.end(), [](const Real& x) { return static_cast<bool>(isfinite(x)); });
}

// Solves A d = b by Gaussian elimination with partial pivoting; false when A is singular.
bool solve_linear(std::vector<Vector> A, Vector b, Vector& d) {
  const std::size_t n = b.size();
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t pivot = k;
    for (std::size_t i = k + 1; i < n; ++i)
      if (abs(A[i][k]) > abs(A[pivot][k])) pivot = i;
    if (A[pivot][k] == 0) return false;
    std::swap(A[k], A[pivot]);
    std::swap(b[k], b[pivot]);
    for (std::size_t i = k + 1; i < n; ++i) {
      const Real factor = A[i][k] / A[k][k];
      for (std::size_t j = k; j < n; ++j) A[i][j] -= factor * A[k][j];
      b[i] -= factor * b[k];
    }
  }
  d.assign(n, Real(0));
  for (std::size_t k = n; k-- > 0;) {
    Real sum = b[k];
    for (std::size_t j = k + 1; j < n; ++j) sum -= A[k][j] * d[j];
    d[k] = sum / A[k][k];
  }
  return true;
}

NewtonOutcome newton(const System& F, Vector x, const Vector& scale) {
  NewtonOutcome out;
  const std::size_t n = x.size();
  for (int it = 1; it <= kMaxNewtonSteps; ++it) {
    const Vector r = F(x);
    if (!all_finite(r)) break;
    std::vector<Vector> J(n, Vector(n));
    for (std::size_t j = 0; j < n; ++j) {
      Vector xp = x;
      const Real h = kJacobianStep * scale[j];
      xp[j] += h;
      const Vector rp = F(xp);
      if (!all_finite(rp)) return out;
      for (std::size_t i = 0; i < n; ++i) J[i][j] = (rp[i] - r[i]) / h;
    }
    Vector d;
    if (!solve_linear(J, r, d)) break;
    Real step = 0;
    for (std::size_t j = 0; j < n; ++j) {
      x[j] -= d[j];
      step = std::max(step, Real(abs(d[j]) / scale[j]));
    }
    out.x = x;
    out.step = step;
    out.last_step = d;
    out.iterations = it;
    if (step <= kConvergedStep) {
      out.converged = true;
      break;
    }
  }
  if (out.x.empty()) out.x = x;
  return out;
}

double to_double(const Real& x) { return static_cast<double>(x); }
std::string digits(const Real& x) { return x.str(kOutputDigits, std::ios_base::scientific); }

// Everything about the orbit through (Γ, V, φ1, T1), computed in 50 digits.
PreciseOrbit describe_orbit(const Model& m, const Real& V, const Real& phi1, const Real& T1,
                            const NewtonOutcome& solve) {
  PreciseOrbit o;
  const Real w1 = m.takeoff(phi1, V);
  const Real V_top = w1 - m.g * T1;
  const Real phi2 = phi1 + m.omega * T1;
  o.gamma = to_double(m.gamma);
  o.phi1 = to_double(phi1);
  o.phi2 = to_double(phi2);
  o.T1 = to_double(T1);
  o.T2 = to_double(m.T - T1);
  o.V = to_double(V);
  o.V_top = to_double(V_top);
  Real residual = 0;
  for (const Real& r : orbit_conditions(m, V, phi1, T1)) residual = std::max(residual, Real(abs(r)));
  o.residual = to_double(residual);
  const ReturnMap map = return_map(m, V, phi1, T1);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) o.D(i, j) = to_double(map.D(i, j));
  const Real trace = map.D.trace();
  const Real det = map.D(0, 0) * map.D(1, 1) - map.D(0, 1) * map.D(1, 0);
  const Real disc = trace * trace - 4 * det;
  if (disc >= 0) {
    const Real root = sqrt(disc);
    o.multipliers.lambda[0] = to_double((trace + root) / 2);
    o.multipliers.lambda[1] = to_double((trace - root) / 2);
  } else {
    const Real root = sqrt(-disc);
    o.multipliers.lambda[0] = {to_double(trace / 2), to_double(root / 2)};
    o.multipliers.lambda[1] = {to_double(trace / 2), to_double(-root / 2)};
  }
  o.multipliers.trace = to_double(trace);
  o.multipliers.det = to_double(det);
  o.multipliers.max_modulus = std::max(std::abs(o.multipliers.lambda[0]), std::abs(o.multipliers.lambda[1]));
  o.multipliers.margin = to_double(1 + det - abs(trace));
  o.det_minus_eps4 = to_double(det - pow(m.eps, 4));
  o.error = to_double(solve.step);
  o.iterations = solve.iterations;
  o.converged = solve.converged && map.ok;
  o.phi1_digits = digits(phi1);
  o.V_digits = digits(V);
  o.T1_digits = digits(T1);
  o.trace_digits = digits(trace);
  return o;
}

// Where a grazing end's flight touches a plate: which flight, which plate, and when.
struct Touch {
  bool ascent = true;
  bool bottom_plate = true;
  Real s;
};

// The gap from a flight to one plate, s after the flight's impact, and its rate.
struct FlightGap {
  const Model& m;
  Real start_height, w, phase;
  bool bottom_plate;
  Real gap(const Real& s) const {
    const Real z = start_height + w * s - m.g * s * s / 2;
    const Real plate = m.gamma * sin(phase + m.omega * s) + (bottom_plate ? Real(0) : m.H);
    return bottom_plate ? z - plate : plate - z;
  }
  Real rate(const Real& s) const {
    const Real dz = w - m.g * s, dplate = m.gamma * m.omega * cos(phase + m.omega * s);
    return bottom_plate ? dz - dplate : dplate - dz;
  }
  Real curvature(const Real& s) const {
    const Real d2plate = -m.gamma * m.omega * m.omega * sin(phase + m.omega * s);
    return bottom_plate ? -m.g - d2plate : d2plate + m.g;
  }
};

FlightGap flight_gap(const Model& m, const Real& V, const Real& phi1, const Real& T1, bool ascent, bool bottom) {
  const Real w1 = m.takeoff(phi1, V);
  if (ascent) return {m, m.gamma * sin(phi1), w1, phi1, bottom};
  const Real phi2 = phi1 + m.omega * T1;
  const Real w2 = m.takeoff(phi2, Real(w1 - m.g * T1));
  return {m, m.H + m.gamma * sin(phi2), w2, phi2, bottom};
}

// The interior local minimum of a gap closest to zero over both flights and both plates
// (at a grazing end it is zero), refined by Newton on its rate.
Touch find_touch(const Model& m, const Real& V, const Real& phi1, const Real& T1) {
  Touch best;
  Real best_value = std::numeric_limits<Real>::infinity();
  for (const bool ascent : {true, false}) {
    const Real tau = ascent ? T1 : m.T - T1;
    std::vector<Real> s;
    for (int i = 1; i < kGrazeScanSamples; ++i) s.push_back(tau * i / kGrazeScanSamples);
    for (int k = 1; k <= kGrazeScanOctaves; ++k) {
      s.push_back(ldexp(tau, -k));
      s.push_back(tau - ldexp(tau, -k));
    }
    std::sort(s.begin(), s.end());
    for (const bool bottom : {true, false}) {
      const FlightGap gap = flight_gap(m, V, phi1, T1, ascent, bottom);
      std::vector<Real> g;
      for (const Real& x : s) g.push_back(gap.gap(x));
      for (std::size_t i = 1; i + 1 < s.size(); ++i) {
        if (!(g[i] <= g[i - 1] && g[i] <= g[i + 1])) continue;
        Real t = s[i];
        for (int it = 0; it < kMaxFlightSteps; ++it) {
          const Real step = gap.rate(t) / gap.curvature(t);
          t -= step;
          if (abs(step) <= kFlightStep * m.T) break;
        }
        if (!(t > 0 && t < tau)) continue;
        const Real value_there = abs(gap.gap(t));
        if (value_there < best_value) {
          best_value = value_there;
          best = {ascent, bottom, t};
        }
      }
    }
  }
  return best;
}

}  // namespace

PreciseOrbit precise_orbit(const OrbitParams& params, double gamma, const Orbit& seed) {
  params.validate();
  core::require_positive("gamma", gamma);
  const Model at(params, gamma);
  const System F = [&](const Vector& x) {
    const auto r = orbit_conditions(at, x[0], x[1], x[2]);
    return Vector(r.begin(), r.end());
  };
  const NewtonOutcome n = newton(F, {seed.V, seed.phi1, seed.T1}, {at.velocity_scale(), 1, at.T});
  return describe_orbit(at, n.x[0], n.x[1], n.x[2], n);
}

PreciseWindowEnd precise_window_end(const OrbitParams& params, BoundaryKind kind, const Orbit& seed) {
  params.validate();
  core::require_positive("seed.gamma", seed.gamma);
  const Model seed_model(params, seed.gamma);
  const Real v_scale = seed_model.velocity_scale(), T = seed_model.T;
  const bool symmetric_pitchfork = kind == BoundaryKind::Pitchfork && params.gravity == 0.0;

  PreciseWindowEnd end;
  end.kind = kind;
  System F;
  Vector x{seed.V, seed.phi1, seed.T1, seed.gamma};
  Vector scale{v_scale, 1, T, Real(seed.gamma)};
  switch (kind) {
    case BoundaryKind::Fold:
    case BoundaryKind::OtherBranchFold:
    case BoundaryKind::Pitchfork:
    case BoundaryKind::PeriodDoubling: {
      const int shift = kind == BoundaryKind::PeriodDoubling ? -1 : +1;
      if (symmetric_pitchfork) {
        // On the symmetric line (T1 = T/2, V_top = −V) the pitchfork is where the mirrored
        // half-period map K has μ = −1: det(K + I) = 0. (On D it is a degenerate root.)
        x = {seed.V, seed.phi1, seed.gamma};
        scale = {v_scale, 1, Real(seed.gamma)};
        F = [&params](const Vector& y) {
          const Model m(params, y[2]);
          const Real w1 = m.takeoff(y[1], y[0]);
          return Vector{m.arrival_gap(true, y[1], w1, Real(m.T / 2)) / m.length_scale(),
                        (w1 - m.g * m.T / 2 + y[0]) / m.velocity_scale(),
                        det_shifted(mirrored_half_map(m, y[0], y[1]), -1)};
        };
      } else {
        F = [&params, shift](const Vector& y) {
          const Model m(params, y[3]);
          const auto r = orbit_conditions(m, y[0], y[1], y[2]);
          const ReturnMap map = return_map(m, y[0], y[1], y[2]);
          const Real condition = map.ok ? det_shifted(map.D, shift) : std::numeric_limits<Real>::quiet_NaN();
          return Vector{r[0], r[1], r[2], condition};
        };
      }
      break;
    }
    case BoundaryKind::GrazingImpact: {
      // The approach speed that is nearer zero at the seed: u1 − V, or V_top − u2.
      const Real phi1(seed.phi1), V(seed.V), T1(seed.T1);
      const Real w1 = seed_model.takeoff(phi1, V);
      const Real u1 = seed_model.gamma * seed_model.omega * cos(phi1);
      const Real u2 = seed_model.gamma * seed_model.omega * cos(phi1 + seed_model.omega * T1);
      const bool bottom = abs(u1 - V) <= abs(w1 - seed_model.g * T1 - u2);
      F = [&params, bottom](const Vector& y) {
        const Model m(params, y[3]);
        const auto r = orbit_conditions(m, y[0], y[1], y[2]);
        const Real V_top = m.takeoff(y[1], y[0]) - m.g * y[2];
        const Real u1 = m.gamma * m.omega * cos(y[1]), u2 = m.gamma * m.omega * cos(y[1] + m.omega * y[2]);
        const Real approach = bottom ? u1 - y[0] : V_top - u2;
        return Vector{r[0], r[1], r[2], approach / m.velocity_scale()};
      };
      break;
    }
    case BoundaryKind::Grazing: {
      // A gap and its rate both vanish at an interior time s of one flight: one more unknown.
      const Touch touch = find_touch(seed_model, Real(seed.V), Real(seed.phi1), Real(seed.T1));
      x.push_back(touch.s);
      scale.push_back(T);
      F = [&params, touch](const Vector& y) {
        const Model m(params, y[3]);
        const auto r = orbit_conditions(m, y[0], y[1], y[2]);
        const FlightGap gap = flight_gap(m, y[0], y[1], y[2], touch.ascent, touch.bottom_plate);
        return Vector{r[0], r[1], r[2], gap.gap(y[4]) / m.length_scale(), gap.rate(y[4]) / m.velocity_scale()};
      };
      break;
    }
    default:
      throw core::ParameterError("kind", static_cast<double>(kind),
                                 "a boundary condition: fold, other branch's fold, pitchfork, period doubling, "
                                 "grazing or grazing impact (a range end is not one)");
  }

  const NewtonOutcome n = newton(F, x, scale);
  const std::size_t g_index = symmetric_pitchfork ? 2 : 3;
  const Real gamma = n.x[g_index];
  const Model at(params, gamma);
  const Real T1 = symmetric_pitchfork ? Real(at.T / 2) : n.x[2];
  end.orbit = describe_orbit(at, n.x[0], n.x[1], T1, n);
  end.gamma = to_double(gamma);
  end.gamma_tail = to_double(gamma - Real(end.gamma));
  end.gamma_digits = digits(gamma);
  end.gamma_error = n.last_step.empty() ? std::numeric_limits<double>::infinity() : to_double(abs(n.last_step[g_index]));
  Real condition = 0;
  const Vector r = F(n.x);
  for (std::size_t i = 3; i < r.size(); ++i) condition = std::max(condition, Real(abs(r[i])));
  if (symmetric_pitchfork) condition = abs(r[2]);
  end.condition = to_double(condition);
  end.iterations = n.iterations;
  end.converged = n.converged && end.orbit.converged;
  return end;
}

}  // namespace syncseg::ps
