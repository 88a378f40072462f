#pragma once
// `syncseg phase-diagram`'s expected cost of a run, which sets only the order in which runs
// are handed out (longest first) and how shards are dealt; no result depends on it.

namespace syncseg::tools {

/// The model's constants, fitted to the events of the 240 runs of
/// data/scenes/fig7_paper.toml (3136 beads to t = 100, f = 10 .. 200, Γ = 0.01 .. 0.35;
/// README, "Sweeps on many machines"). Events rather than wall time: they repeat within 1 %
/// across seeds, while wall times vary 2x with the machine's load.
struct RunCostModel {
  double agitation_exponent = 0.53;  ///< events ∝ (1 + Γω²/g)^this in flight
  /// Chattering just above Γω² = g costs more: a log-normal bump in Γω²/g, up to
  /// exp(chatter_boost) = 4.2x, at chatter_centre, of width chatter_width in ln(Γω²/g).
  double chatter_boost = 1.43, chatter_centre = 1.11, chatter_width = 0.21;
  double resting_factor = 0.32;  ///< below Γω² = g the layer rests on the bottom plate
  /// At g = 0 (no data) the plates' acceleration is set against this g, so that the order
  /// still grows with Γω² (and nothing rests or chatters).
  double reference_gravity = 980.0;
};

/// The expected cost of one run at (f, Γ) with gravity g, for the scene's number of beads
/// (the caller scales it by the beads); positive and finite for f > 0, Γ > 0, g >= 0.
double expected_run_cost(double frequency, double amplitude, double gravity, const RunCostModel& model = {});

}  // namespace syncseg::tools
