#pragma once
// The measurement behind `report accuracy`'s attractor section: a census of initial
// conditions at one Γ, apart so that tests can check it. In accuracy_attractor.cpp.

#include <cstdint>

namespace syncseg::tools {

// ---- attractor ----------------------------------------------------------------------

/// Which starts a census draws.
enum class StartDistribution : std::uint8_t {
  Impacts,  ///< bottom impacts, V uniform in [-2 v_scale, 0), φ uniform (ps::sample_basin's range)
  Gap       ///< heights uniform in (0, H), speeds uniform in [-30, 30] (`syncseg bounce`'s)
};
const char* to_string(StartDistribution d) noexcept;

/// At one Γ: how many of `count` starts of `distribution` do not end on the primary orbit,
/// classified by ps::classify_motion after `transient` periods (run in one piece).
struct CensusPoint {
  double gamma = 0.0;
  StartDistribution distribution = StartDistribution::Impacts;
  int starts = 0;
  int off_primary = 0;          ///< ending elsewhere (riding, other orbit, undetermined)
  int fragile = 0;              ///< of those, ending on the primary after a rounding-size nudge
  bool unique_period_one = true;  ///< the primary is the only stable admissible period-1 orbit
};

/// ε = 0.5, H = 0.5, f = 50, g = 980 (species A of the paper).
CensusPoint census_point(double gamma, StartDistribution distribution, int count, std::uint64_t seed,
                         bool test_fragility);

}  // namespace syncseg::tools
