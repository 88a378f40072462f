#include "syncseg/tools/commands/bench/contact_reference.hpp"

#include <cmath>

namespace syncseg::tools {
namespace {

// d_bottom(s) = z(s) - Γ sin(φ0 + ωs) and its rate; d_top = H - d_bottom.
struct LongGap {
  long double z0, v0, g, amp, omega, phase0, room;
  long double bottom(long double s) const { return z0 + v0 * s - 0.5L * g * s * s - amp * std::sin(phase0 + omega * s); }
  long double bottom_rate(long double s) const { return v0 - g * s - amp * omega * std::cos(phase0 + omega * s); }
  long double gap(core::Plate p, long double s) const { return p == core::Plate::Bottom ? bottom(s) : room - bottom(s); }
  long double rate(core::Plate p, long double s) const {
    return p == core::Plate::Bottom ? bottom_rate(s) : -bottom_rate(s);
  }
};

// Bisection of f on [lo, hi] (f(lo) > 0 >= f(hi)) down to adjacent long doubles.
template <class F>
void bisect(const F& f, long double& lo, long double& hi) {
  for (int i = 0; i < 20000; ++i) {
    const long double mid = 0.5L * (lo + hi);
    if (mid <= lo || mid >= hi) return;
    (f(mid) > 0 ? lo : hi) = mid;
  }
}

// The first contact with `plate` inside the scan step [a, b], given the gap is > 0 at a.
bool contact_in_step(const LongGap& gap, core::Plate plate, long double a, long double b, long double& lo,
                     long double& hi) {
  auto d = [&](long double s) { return gap.gap(plate, s); };
  if (d(b) <= 0) {
    lo = a;
    hi = b;
  } else {
    // Both ends clear: a contact needs an interior minimum (rate from < 0 to > 0) that touches.
    auto r = [&](long double s) { return gap.rate(plate, s); };
    if (!(r(a) < 0 && r(b) > 0)) return false;
    long double m_lo = a, m_hi = b;
    bisect([&](long double s) { return -r(s); }, m_lo, m_hi);  // -rate > 0 before the minimum
    if (d(m_hi) > 0) return false;
    lo = a;
    hi = m_hi;
  }
  bisect(d, lo, hi);
  return true;
}

}  // namespace

void ReferenceContactOptions::validate() const {
  core::require_in_closed("reference.step_periods", step_periods, 1e-9, 0.25);
  core::require_positive("reference.horizon_periods", horizon_periods);
}

ReferenceContact reference_first_contact(const core::BeadPlateParams& params, const core::FlightStart& start,
                                         const ReferenceContactOptions& options) {
  options.validate();
  const core::PlateMotion plates = core::PlateMotion::of(params);
  const LongGap gap{start.z, start.v, params.gravity, plates.amplitude, plates.omega, start.phase, plates.room};
  const long double period = params.drive.period();
  const long double h = options.step_periods * period;
  const long double horizon = options.horizon_periods * period;
  ReferenceContact best;
  for (long double a = 0; a < horizon; a += h) {
    const long double b = a + h;
    for (const core::Plate plate : {core::Plate::Bottom, core::Plate::Top}) {
      long double lo = 0, hi = 0;
      if (gap.gap(plate, a) > 0 && contact_in_step(gap, plate, a, b, lo, hi) && (!best.found || hi < best.time)) {
        best.found = true;
        best.plate = plate;
        best.time = hi;
        best.bracket = hi - lo;
      }
    }
    if (best.found) return best;
  }
  return best;
}

}  // namespace syncseg::tools
