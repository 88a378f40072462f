// report accuracy, section core_contact: the first-contact solver's time error against
// time per solve, over its tolerance. Reference: bench's long-double scan and bisection
// (contact_reference.hpp), which shares no code with the solver.

#include <cmath>
#include <random>

#include <fmt/format.h>

#include "syncseg/core/constants.hpp"
#include "syncseg/core/random.hpp"
#include "syncseg/tools/commands/bench/contact_reference.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"

namespace syncseg::tools {
namespace {

constexpr const char* kReference = "long-double scan (1/256 period) + bisection to adjacent long doubles (bench/contact_reference)";

// The swept tolerances, periods: the solver's range down to its default.
const std::vector<double> kTolerances = {1e-2, 1e-4, 1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 4e-16};

}  // namespace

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

SectionSummary run_core_contact(const AccuracyOptions& options, OutputBatch& batch) {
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
    const double per_pass = seconds_per_call(options, [&] {
      for (const auto& c : cases) sink += solver.first_contact(c.start).time;
    });
    if (sink == 0.125) fmt::print("");  // keeps the solves from being optimized away
    const double per_solve = per_pass / double(cases.size());
    auto max_of = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
    rows.push_back({"ContactSolver: true error", tol, options.repeats, per_solve, median_of(e.errors), max_of(e.errors),
                    kReference});
    rows.push_back({"ContactSolver: reported time_error", tol, options.repeats, per_solve, median_of(e.reported),
                    max_of(e.reported), "the solver's own bound (bracket + gap rounding / approach speed)"});
    summary.lines.push_back(fmt::format("tolerance {:.0e}: {:.3g} us/solve, error median {:.2e} max {:.2e} periods; "
                                        "reported median {:.2e}",
                                        tol, per_solve * 1e6, median_of(e.errors), max_of(e.errors), median_of(e.reported)));
  }
  summary.lines.push_back(fmt::format("{} flights (A, f = 50, H = 0.5, Gamma = 0.1); true error beyond the reported "
                                      "time_error: {} of {} solves; other contact than the reference: {}",
                                      cases.size(), unbounded, cases.size() * kTolerances.size(), misses));
  write_work_precision(batch, summary.section, "|t - t_ref| / T", rows, options);
  summary.full_work_ratio = options.full ? 1.0 : 10.0;  // 1000 flights instead of 100
  return summary;
}

}  // namespace syncseg::tools
