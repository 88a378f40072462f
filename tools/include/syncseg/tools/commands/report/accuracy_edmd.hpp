#pragma once
// The measurements behind `report accuracy`'s edmd sections (the errors, not the timings),
// apart so that tests can check them:
//  - the energy balance of the elastic limit: E(t) - E(0) against the plates' work;
//  - one bead in edmd against core's one-bead engine, impact by impact;
//  - the spread over seeds of the segregation verdict's ratio and of the L(t) exponent.

#include <cstdint>
#include <vector>

#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/params.hpp"

namespace syncseg::tools {

/// ε = 1 everywhere (plates and pairs), one species, `beads` beads in an L = `box` bilayer
/// at the paper's f = 50, H = 0.5 and drive amplitude Γ = `amplitude` (0: plates standing).
edmd::SystemParams elastic_bilayer(std::int64_t beads, double box, double amplitude, double tc, std::uint64_t seed);

struct EnergyBalance {
  double initial = 0.0, final = 0.0;  ///< Σ (|v|²/2 + g z) at t = 0 and at t_end
  double plate_work = 0.0;            ///< Σ over plate impacts of (v_after² - v_before²)/2
  /// |E(t_end) - E(0) - W| / max(E(0), E(t_end)): zero for exact arithmetic while no bead
  /// rides (a riding bead takes work from its plate that no impact records).
  double relative_error = 0.0;
  std::int64_t events = 0, plate_impacts = 0, ride_starts = 0;
};

/// Runs `params` from t = 0 to t_end and closes the energy balance. Pair collisions must
/// conserve energy for the balance to close: with ε < 1 between beads it shows their loss.
EnergyBalance energy_balance(const edmd::SystemParams& params, double t_end);

/// One bead of restitution ε in an L = 10 bilayer at the paper's f = 50, H = 0.5.
edmd::SystemParams one_bead_params(double amplitude, double eps, double tc, std::uint64_t seed);

struct OneBeadComparison {
  std::int64_t impacts = 0;            ///< edmd's plate impacts
  std::int64_t reference_impacts = 0;  ///< core's
  /// Over edmd's impacts: |Δφ| (rad, wrapped to [0, π]) to core's nearest impact in time
  /// on the same plate (π where core has none on that plate).
  double median_phase_error = 0.0, max_phase_error = 0.0;
  std::int64_t events = 0;             ///< edmd's events
};

/// Runs one bead (params.counts = {1}) for `periods` in edmd and, from edmd's initial
/// state, in core's BounceEngine, and compares the impact phases. Matching by nearest time
/// (not by index) keeps the comparison meaningful where edmd rides (TC) and core resolves
/// the chattering sequence's micro-bounces instead.
OneBeadComparison one_bead_phase_error(const edmd::SystemParams& params, double periods);

/// One seed's run, observed at increasing ends: per end, the wall seconds from the start,
/// S / mean(S_relabelled) at that end's sample, and the L(t) power-law exponent fitted over
/// the samples with fit_from <= t <= end.
struct SeedRun {
  std::vector<double> ends, seconds, ratio, exponent;
};
SeedRun run_seed(const edmd::SystemParams& params, const edmd::SegregationOptions& segregation,
                 const std::vector<double>& ends, double fit_from);

/// The mean of the values and its standard error sd/√n (sd with n - 1); NaN error for n < 2.
struct SpreadOverSeeds {
  double mean = 0.0, standard_error = 0.0;
  std::int64_t seeds = 0;
};
SpreadOverSeeds spread_over_seeds(const std::vector<double>& values);

}  // namespace syncseg::tools
