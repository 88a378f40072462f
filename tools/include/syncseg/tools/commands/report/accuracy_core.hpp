#pragma once
// The measurements behind `report accuracy`'s core sections (the errors, not the timings),
// apart so that tests can check them: core_contact (first contacts against bench's
// long-double reference) and core_engine (the one-bead engine against a long-double
// one-bead simulation). In accuracy_core.cpp.

#include <cstdint>
#include <vector>

#include "syncseg/core/contact.hpp"
#include "syncseg/core/params.hpp"
#include "syncseg/core/plates.hpp"

namespace syncseg::tools {

// ---- core_contact -------------------------------------------------------------------

/// A sampled first-contact problem with its reference time (long-double scan + bisection,
/// bench/contact_reference.hpp: independent of the solver's code).
struct ContactCase {
  core::BeadPlateParams params;
  core::FlightStart start;
  long double reference_time = 0;
};

/// `count` flights from random starts between the plates at the paper's parameters (A, f = 50,
/// H = 0.5, Γ in the PS window), each with its reference; seeded.
std::vector<ContactCase> sample_contact_cases(int count, std::uint64_t seed);

struct ContactErrors {
  std::vector<double> errors;           ///< |time - reference| / T per case
  std::vector<double> reported;         ///< the solver's time_error / T per case
  int misses = 0;                       ///< cases where the solver found another contact (none expected)
  int unbounded = 0;                    ///< cases where the true error exceeds time_error
};

/// The solver at `tolerance` (periods) on every case, against the reference.
ContactErrors contact_errors(const std::vector<ContactCase>& cases, double tolerance);


// ---- core_engine --------------------------------------------------------------------

/// The one-bead engine's impact times against a long-double one-bead simulation (written
/// from the physics, no shared code), impact by impact from the same start at t = 0.
struct EngineErrors {
  std::vector<double> errors;  ///< |t_k - t_ref,k| in periods, k = 1..impacts
  int impacts = 0;             ///< compared
  bool chattered = false;      ///< stopped: the engine summed a chattering sequence (the reference does not)
  bool diverged = false;       ///< stopped: the two met different plates (chaotic separation)
};
struct ReferenceImpact {
  core::Plate plate = core::Plate::Bottom;
  long double periods = 0;  ///< absolute time, periods
};
/// The first `count` impacts of a bead flying from (z0, v0) at t = 0, in long double (fewer
/// if the reference finds no contact within 64 periods).
std::vector<ReferenceImpact> reference_impacts(const core::BeadPlateParams& params, double z0, double v0, int count);
EngineErrors engine_errors(const core::BeadPlateParams& params, double z0, double v0,
                           const std::vector<ReferenceImpact>& reference, const core::ContactOptions& contact);

}  // namespace syncseg::tools
