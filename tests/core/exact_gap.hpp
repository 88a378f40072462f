#pragma once
// An independent reference for the bead-plate gap, used to check the first-contact
// solver: the closed form z0 + v0 s - g s²/2 - Γ sin(φ0 + ωs) evaluated directly in
// long double (no increments, no shared code with core::FlightGap), and a certified
// brute-force scan built on it.
//
// The scan proves, interval by interval, that a gap stays above -depth on [a, b]:
//   * envelope bound: z(s) is concave (g >= 0), so over [a, b] the bead is never lower
//     than min(z(a), z(b)) nor higher than the parabola's maximum there, while the bottom
//     plate never rises above Γ and the top plate never sinks below H - Γ;
//   * Taylor bound about the midpoint m (h = b - a): d(s) >= d(m) - |d'(m)| h/2 - M h²/8,
//     with M >= |d''| on [a, b]: |d''(m)| + Γω² min(2, ωh/2) (sin is 1-Lipschitz).
// An interval proved by neither is split; a midpoint deeper than -depth is a miss.
// Near a contact the splitting is adaptive, so a scan costs a few hundred evaluations
// instead of the ~10^6 per period a uniform grid at that resolution would need.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "syncseg/core/contact.hpp"
#include "syncseg/core/params.hpp"
#include "syncseg/core/plates.hpp"

namespace syncseg::test {

using ld = long double;

struct ExactFlight {
  ld z0 = 0, v0 = 0, g = 0, amp = 0, omega = 0, phi0 = 0, room = 0;
  mutable std::int64_t evaluations = 0;

  static ExactFlight of(const core::BeadPlateParams& p, const core::FlightStart& st) {
    ExactFlight f;
    f.z0 = st.z;
    f.v0 = st.v;
    f.g = p.gravity;
    f.amp = p.drive.amplitude;
    f.omega = p.drive.omega();  // the model's ω is the double the engine uses
    f.phi0 = st.phase;          // not reduced: the solver reduces it, the reference need not
    f.room = p.room;
    return f;
  }

  ld height(ld s) const { return z0 + v0 * s - 0.5L * g * s * s; }
  ld velocity(ld s) const { return v0 - g * s; }
  ld plate_offset(ld s) const { return amp * std::sin(phi0 + omega * s); }
  ld plate_velocity(ld s) const { return amp * omega * std::cos(phi0 + omega * s); }

  ld gap(core::Plate p, ld s) const {
    ++evaluations;
    const ld d = height(s) - plate_offset(s);
    return p == core::Plate::Bottom ? d : room - d;
  }
  ld rate(core::Plate p, ld s) const {
    ++evaluations;
    const ld r = velocity(s) - plate_velocity(s);
    return p == core::Plate::Bottom ? r : -r;
  }
  /// |d''| at s (the same for both plates).
  ld curvature(ld s) const { return std::abs(-g + amp * omega * omega * std::sin(phi0 + omega * s)); }
  /// A bound on |d''| over [a, b].
  ld curvature_bound(ld a, ld b) const {
    const ld h = b - a;
    return curvature(0.5L * (a + b)) + amp * omega * omega * std::min<ld>(2.0L, omega * h / 2.0L);
  }
  /// Largest height over [a, b].
  ld max_height(ld a, ld b) const {
    ld m = std::max(height(a), height(b));
    if (g > 0) {
      const ld apex = v0 / g;
      if (apex > a && apex < b) m = std::max(m, height(apex));
    }
    return m;
  }
  /// Size of the terms that make up the gap at time s: the rounding of any double
  /// evaluation of the gap is a few ulps of this.
  ld term_scale(ld s) const {
    return std::abs(z0) + room + amp + std::abs(v0) * s + 0.5L * g * s * s + amp * omega * s;
  }
  ld rate_scale(ld s) const { return std::abs(v0) + g * s + amp * omega * (1.0L + omega * s); }
};

struct ScanResult {
  bool clear = true;   ///< no point deeper than -depth
  ld miss_at = 0;      ///< where a deeper point was found (when !clear)
  ld deepest = std::numeric_limits<ld>::infinity();  ///< smallest gap value evaluated
  int unresolved = 0;  ///< intervals left unproved at the depth limit (their midpoints were fine)
};

namespace detail {

inline void certify(const ExactFlight& f, core::Plate p, ld a, ld b, ld depth, int level, ScanResult& out) {
  if (!out.clear || !(b > a)) return;
  // Envelope bound.
  const ld envelope = p == core::Plate::Bottom ? std::min(f.height(a), f.height(b)) - f.amp
                                               : f.room - f.amp - f.max_height(a, b);
  if (envelope >= -depth) return;
  // Taylor bound about the midpoint.
  const ld m = 0.5L * (a + b);
  const ld h = b - a;
  const ld dm = f.gap(p, m);
  out.deepest = std::min(out.deepest, dm);
  if (dm < -depth) {
    out.clear = false;
    out.miss_at = m;
    return;
  }
  const ld rm = f.rate(p, m);
  const ld lower = dm - std::abs(rm) * h / 2.0L - f.curvature_bound(a, b) * h * h / 8.0L;
  if (lower >= -depth) return;
  if (level >= 200 || !(m > a && m < b)) {
    ++out.unresolved;
    return;
  }
  certify(f, p, a, m, depth, level + 1, out);
  certify(f, p, m, b, depth, level + 1, out);
}

}  // namespace detail

/// Proves gap(p, s) >= -depth for every s in [a, b], or finds a point where it is not.
inline ScanResult certify_clear(const ExactFlight& f, core::Plate p, ld a, ld b, ld depth) {
  ScanResult out;
  if (b > a) {
    // Coarse first cut at a quarter period, so the recursion stays shallow.
    const ld quarter = (2.0L * 3.14159265358979323846L / f.omega) / 4.0L;
    const ld n = std::ceil((b - a) / quarter);
    if (n > 1 && n < 1e6L) {
      const auto pieces = static_cast<std::int64_t>(n);
      for (std::int64_t i = 0; i < pieces && out.clear; ++i)
        detail::certify(f, p, a + (b - a) * ld(i) / n, i + 1 == pieces ? b : a + (b - a) * ld(i + 1) / n,
                        depth, 0, out);
    } else {
      detail::certify(f, p, a, b, depth, 0, out);
    }
  }
  out.deepest = std::min(out.deepest, f.gap(p, b));
  return out;
}

/// A root of gap(p, ·) in [lo, hi] with gap(lo) > 0 > gap(hi), by bisection in long double.
inline ld bisect_root(const ExactFlight& f, core::Plate p, ld lo, ld hi) {
  for (int i = 0; i < 200; ++i) {
    const ld mid = 0.5L * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (f.gap(p, mid) > 0 ? lo : hi) = mid;
  }
  return 0.5L * (lo + hi);
}

}  // namespace syncseg::test
