#pragma once
// A slow, independent first-contact reference for benchmarks and tests: a dense scan of
// both gaps in long double (64-bit mantissa) that also looks inside every scan step for
// a touching minimum, then bisection to the last representable long double. It uses the
// same double-valued Γ, ω, H, g and start as core's solver, so the difference measures
// the solver's error alone.

#include "syncseg/core/contact.hpp"
#include "syncseg/core/params.hpp"

namespace syncseg::tools {

struct ReferenceContactOptions {
  /// Scan step, in periods; a contact shallower than the gap's change over a step is
  /// still found (the minimum inside each step is examined).
  double step_periods = 1.0 / 256.0;
  /// Give up after this many periods (reported as not found).
  double horizon_periods = 10000.0;
  void validate() const;
};

struct ReferenceContact {
  bool found = false;
  core::Plate plate = core::Plate::Bottom;
  long double time = 0;     ///< s after the flight start: gap > 0 before, <= 0 at it
  long double bracket = 0;  ///< width of the final bracket
};

/// The first contact of a bead starting strictly between the plates.
ReferenceContact reference_first_contact(const core::BeadPlateParams& params, const core::FlightStart& start,
                                         const ReferenceContactOptions& options = {});

}  // namespace syncseg::tools
