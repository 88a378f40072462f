// report accuracy, section core_contact: the first-contact solver's time error against
// time per solve, over its tolerance. Reference: bench's long-double scan and bisection
// (contact_reference.hpp), which shares no code with the solver.

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include <fmt/format.h>

#include "syncseg/core/bounce_engine.hpp"
#include "syncseg/core/constants.hpp"
#include "syncseg/core/random.hpp"
#include "syncseg/tools/commands/bench/contact_reference.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/commands/report/accuracy_core.hpp"

namespace syncseg::tools {
namespace {

constexpr const char* kReference = "long-double scan (1/256 period) + bisection to adjacent long doubles (bench/contact_reference)";

// The swept tolerances, periods: the solver's range down to its default.
const std::vector<double> kTolerances = {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 4e-16};

// ---- core_engine's reference: the one-bead motion in long double, written from the physics
// (parabolic flights, the contact as a sign change of the gap found by a scan of 1/256 period
// and bisection to adjacent long doubles, the impact rule v' = (1+ε)u - εv), sharing no code
// with core's engine or solver. No chattering: a case that chatters is reported as such.

using ld = long double;

struct LongBead {
  std::int64_t cycle = 0;
  ld fraction = 0;  // of the period, in [0, 1)
  ld z = 0, v = 0;
};

struct LongImpact {
  core::Plate plate;
  ld periods;  // absolute time in periods
};

class LongDoubleBead {
 public:
  explicit LongDoubleBead(const core::BeadPlateParams& p)
      : amp_(p.drive.amplitude), period_(ld(1) / ld(p.drive.frequency)), g_(p.gravity), room_(p.room),
        eps_(p.restitution) {}

  // The next impact of `bead` (advanced to just after it); false when none within 64 periods.
  bool next_impact(LongBead& bead, core::Plate last_plate, bool after_impact, LongImpact& out) const {
    const ld h = period_ / 256;
    for (int k = 0; k < 256 * 64; ++k) {
      const ld a = h * k, b = a + h;
      for (const core::Plate plate : {core::Plate::Bottom, core::Plate::Top}) {
        // The plate just left has gap 0 at s = 0 and moves away: look from a hair later.
        const ld from = (k == 0 && after_impact && plate == last_plate) ? h * 1e-9L : a;
        ld lo, hi;
        if (!contact_in(bead, plate, from, b, lo, hi)) continue;
        // The earlier plate's contact wins (both in one step: compare).
        const core::Plate other = plate == core::Plate::Bottom ? core::Plate::Top : core::Plate::Bottom;
        ld lo2, hi2;
        const ld from2 = (k == 0 && after_impact && other == last_plate) ? h * 1e-9L : a;
        core::Plate hit = plate;
        if (plate == core::Plate::Bottom && contact_in(bead, other, from2, b, lo2, hi2) && hi2 < hi) {
          hi = hi2;
          hit = other;
        }
        apply(bead, hit, hi, out);
        return true;
      }
    }
    return false;
  }

 private:
  ld phase(const LongBead& b, ld s) const { return 2 * std::numbers::pi_v<ld> * (b.fraction + s / period_); }
  ld bottom_gap(const LongBead& b, ld s) const { return b.z + b.v * s - g_ * s * s / 2 - amp_ * std::sin(phase(b, s)); }
  ld gap(const LongBead& b, core::Plate p, ld s) const {
    return p == core::Plate::Bottom ? bottom_gap(b, s) : room_ - bottom_gap(b, s);
  }
  ld rate(const LongBead& b, core::Plate p, ld s) const {
    const ld r = b.v - g_ * s - amp_ * (2 * std::numbers::pi_v<ld> / period_) * std::cos(phase(b, s));
    return p == core::Plate::Bottom ? r : -r;
  }
  template <class F>
  static void bisect(const F& f, ld& lo, ld& hi) {
    for (int i = 0; i < 400; ++i) {
      const ld mid = (lo + hi) / 2;
      if (mid <= lo || mid >= hi) return;
      (f(mid) > 0 ? lo : hi) = mid;
    }
  }
  // A first contact with `p` in [a, b], the gap positive at a: a sign change, or an interior
  // minimum (rate from < 0 to > 0) that reaches the plate.
  bool contact_in(const LongBead& bd, core::Plate p, ld a, ld b, ld& lo, ld& hi) const {
    auto d = [&](ld s) { return gap(bd, p, s); };
    if (!(d(a) > 0)) return false;
    if (d(b) <= 0) {
      lo = a;
      hi = b;
    } else {
      auto r = [&](ld s) { return rate(bd, p, s); };
      if (!(r(a) < 0 && r(b) > 0)) return false;
      ld m_lo = a, m_hi = b;
      bisect([&](ld s) { return -r(s); }, m_lo, m_hi);
      if (d(m_hi) > 0) return false;
      lo = a;
      hi = m_hi;
    }
    bisect(d, lo, hi);
    return true;
  }
  void apply(LongBead& b, core::Plate p, ld s, LongImpact& out) const {
    const ld v_before = b.v - g_ * s;
    const ld ph = phase(b, s);
    const ld u = amp_ * (2 * std::numbers::pi_v<ld> / period_) * std::cos(ph);
    ld frac = b.fraction + s / period_;
    const ld whole = std::floor(frac);
    b.cycle += std::int64_t(whole);
    b.fraction = frac - whole;
    b.z = (p == core::Plate::Bottom ? 0 : room_) + amp_ * std::sin(ph);
    b.v = (1 + eps_) * u - eps_ * v_before;
    out.plate = p;
    out.periods = ld(b.cycle) + b.fraction;
  }

  ld amp_, period_, g_, room_, eps_;
};

}  // namespace

std::vector<ReferenceImpact> reference_impacts(const core::BeadPlateParams& params, double z0, double v0, int count) {
  std::vector<ReferenceImpact> out;
  const LongDoubleBead reference(params);
  LongBead bead;
  bead.z = z0;
  bead.v = v0;
  core::Plate last = core::Plate::Bottom;
  for (int k = 0; k < count; ++k) {
    LongImpact impact;
    if (!reference.next_impact(bead, last, k > 0, impact)) break;
    last = impact.plate;
    out.push_back({impact.plate, impact.periods});
  }
  return out;
}

EngineErrors engine_errors(const core::BeadPlateParams& params, double z0, double v0,
                           const std::vector<ReferenceImpact>& reference, const core::ContactOptions& contact) {
  EngineErrors out;
  core::BounceOptions options;
  options.contact = contact;
  const core::BounceEngine engine(params, options);
  core::BeadState state = engine.flying(z0, v0);
  core::RunSummary summary;
  const core::Instant far = core::Instant{std::int64_t(1) << 40, 0.0};
  struct Last : core::BounceObserver {
    bool got = false;
    core::BounceEvent ev;
    void on_event(const core::BounceEvent& e) override {
      got = true;
      ev = e;
    }
  } watch;
  for (const auto& ref : reference) {
    watch.got = false;
    if (engine.step(state, far, &watch, summary) != core::RunStatus::Completed || !watch.got) break;
    if (watch.ev.kind != core::EventKind::Impact) {
      out.chattered = true;  // the reference does not chatter: stop comparing here
      break;
    }
    if (ref.plate != watch.ev.plate) {
      out.diverged = true;
      break;
    }
    const long double engine_periods = static_cast<long double>(watch.ev.time.cycle) + watch.ev.time.fraction;
    out.errors.push_back(double(std::abs(engine_periods - ref.periods)));
    ++out.impacts;
  }
  return out;
}

std::vector<ContactCase> sample_contact_cases(int count, std::uint64_t seed) {
  core::BeadPlateParams params;  // species A at the paper's f = 50, H = 0.5, g = 980
  params.drive.amplitude = 0.1;  // inside A's PS window (0.052-0.25)
  params.drive.frequency = 50.0;
  params.room = 0.5;
  params.restitution = 0.5;
  const core::PlateMotion plates = core::PlateMotion::of(params);
  std::mt19937_64 rng(seed);
  std::vector<ContactCase> out;
  while (int(out.size()) < count) {
    ContactCase c;
    c.params = params;
    const double phase = core::kTwoPi * core::uniform01(rng);
    const double lo = plates.contact_height(core::Plate::Bottom, phase);
    const double hi = plates.contact_height(core::Plate::Top, phase);
    // Strictly between the plates (the reference needs a positive gap at the start).
    c.start.z = lo + (hi - lo) * (0.001 + 0.998 * core::uniform01(rng));
    c.start.v = (6.0 * core::uniform01(rng) - 3.0) * plates.amplitude * plates.omega;
    c.start.phase = phase;
    const ReferenceContact ref = reference_first_contact(params, c.start);
    if (!ref.found) continue;  // never expected: a bead always lands
    c.reference_time = ref.time;
    out.push_back(c);
  }
  return out;
}

ContactErrors contact_errors(const std::vector<ContactCase>& cases, double tolerance) {
  ContactErrors out;
  for (const auto& c : cases) {
    core::ContactOptions options;
    options.time_tolerance = tolerance;
    const core::ContactSolver solver(c.params, options);
    const core::Contact got = solver.first_contact(c.start);
    if (!got.found()) {
      ++out.misses;
      continue;
    }
    const double period = c.params.drive.period();
    const double error = double(std::abs(static_cast<long double>(got.time) - c.reference_time)) / period;
    // A contact a whole flight away from the reference is another contact, not an error.
    if (error > 0.25) {
      ++out.misses;
      continue;
    }
    out.errors.push_back(error);
    out.reported.push_back(got.time_error / period);
    if (error > got.time_error / period) ++out.unbounded;
  }
  return out;
}

SectionSummary run_core_engine(const AccuracyOptions& options, OutputBatch& batch) {
  const auto section_start = std::chrono::steady_clock::now();
  SectionSummary summary;
  summary.section = "core_engine";
  const int scale = options.full ? 10 : 1;
  struct Case {
    const char* name;
    double restitution, gamma, z0, v0;
    int impacts;
  };
  // A on its period-1 orbit's basin (it locks within a few periods), and B beyond its period
  // doubling (0.2227) where the motion is not period-1 and errors can grow.
  const Case cases[] = {{"A (eps 0.5), Gamma 0.1: period-1", 0.5, 0.1, 0.25, 10.0, 10000 * scale},
                        {"B (eps 0.8), Gamma 0.24: beyond the period doubling", 0.8, 0.24, 0.25, 10.0, 2000 * scale}};
  const std::vector<double> tolerances = {1e-6, 1e-9, 1e-12, 4e-16};
  std::vector<WorkPrecisionRow> rows;
  for (const auto& c : cases) {
    core::BeadPlateParams params;
    params.drive.amplitude = c.gamma;
    params.drive.frequency = 50.0;
    params.room = 0.5;
    params.restitution = c.restitution;
    const auto reference = reference_impacts(params, c.z0, c.v0, c.impacts);  // once: it has no tolerance
    for (const double tol : tolerances) {
      core::ContactOptions contact;
      contact.time_tolerance = tol;
      const EngineErrors e = engine_errors(params, c.z0, c.v0, reference, contact);
      core::BounceOptions bounce;
      bounce.contact = contact;
      const core::BounceEngine engine(params, bounce);
      const double periods = 100.0;
      std::int64_t counted = 0;
      const double per_run = median_seconds_per_call([&] {
        core::BeadState st = engine.flying(c.z0, c.v0);
        counted = engine.run(st, periods).impacts;
      });
      const double per_impact = per_run / double(std::max<std::int64_t>(1, counted));
      rows.push_back(error_row(c.name, tol, kTimingRepeats, per_impact, median_of(e.errors), max_of(e.errors),
                               "long-double one-bead simulation (scan 1/256 period + bisection), no shared code"));
      summary.lines.push_back(fmt::format("{}, tolerance {:.0e}: {:.3g} us/impact; over {} impacts max |t - t_ref| "
                                          "{:.2e} periods{}{}",
                                          c.name, tol, per_impact * 1e6, e.impacts, max_of(e.errors),
                                          e.chattered ? " (stopped: the engine chattered)" : "",
                                          e.diverged ? " (stopped: the trajectories parted)" : ""));
    }
  }
  const std::string error_label = "max |t_impact - t_ref| / T over the run";
  write_timed_work_precision(batch, options, summary.section, rows, error_label, "wall seconds per impact (median)");
  finish_summary(summary, options, section_start, 10.0);
  return summary;
}

SectionSummary run_core_contact(const AccuracyOptions& options, OutputBatch& batch) {
  const auto section_start = std::chrono::steady_clock::now();
  SectionSummary summary;
  summary.section = "core_contact";
  const int count = options.full ? 1000 : 100;
  const auto cases = sample_contact_cases(count, options.seed);
  std::vector<WorkPrecisionRow> rows;
  int unbounded = 0, misses = 0;
  for (const double tol : kTolerances) {
    const ContactErrors e = contact_errors(cases, tol);
    unbounded += e.unbounded;
    misses += e.misses;
    core::ContactOptions contact;
    contact.time_tolerance = tol;
    const core::ContactSolver solver(cases.front().params, contact);
    double sink = 0.0;
    const double per_pass = median_seconds_per_call([&] {
      for (const auto& c : cases) sink += solver.first_contact(c.start).time;
    });
    if (sink == 0.125) fmt::print("");  // keeps the solves from being optimized away
    const double per_solve = per_pass / double(cases.size());
    rows.push_back(error_row("ContactSolver: true error", tol, kTimingRepeats, per_solve, median_of(e.errors),
                             max_of(e.errors), kReference));
    rows.push_back(error_row("ContactSolver: reported time_error", tol, kTimingRepeats, per_solve,
                             median_of(e.reported), max_of(e.reported),
                             "the solver's own bound (bracket + gap rounding / approach speed)"));
    summary.lines.push_back(fmt::format("tolerance {:.0e}: {:.3g} us/solve, error median {:.2e} max {:.2e} periods; "
                                        "reported median {:.2e}",
                                        tol, per_solve * 1e6, median_of(e.errors), max_of(e.errors), median_of(e.reported)));
  }
  summary.lines.push_back(fmt::format("{} flights (A, f = 50, H = 0.5, Gamma = 0.1); true error beyond the reported "
                                      "time_error: {} of {} solves; other contact than the reference: {}",
                                      cases.size(), unbounded, cases.size() * kTolerances.size(), misses));
  const std::string error_label = "|t - t_ref| / T";
  write_timed_work_precision(batch, options, summary.section, rows, error_label, "wall seconds per solve (median)");
  finish_summary(summary, options, section_start, 10.0);  // 1000 flights instead of 100
  return summary;
}

}  // namespace syncseg::tools
