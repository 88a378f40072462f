// The paper's results on a smaller box (L = 30, 784 beads: the paper's density), over
// several seeds: a chaotic run can flip with a compiler's rounding, so each claim is held
// as a mean over seeds against a threshold, by a number of standard errors. Slow (~5 s a
// run in Release): tagged [long], to be left out under the sanitizers.
//  * Fig. 4: once the beads have synchronised with the plates, A-B collisions (beads out
//    of phase) happen at larger angles θ to the horizontal than A-A and B-B ones; the
//    mean angles themselves are the README's within their error.
//  * Fig. 6: at Γ = 0.1 (f = 50) the mixture segregates; at Γ = 0.25 it stays mixed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <tuple>
#include <vector>

#include "edmd/support.hpp"
#include "syncseg/edmd/observers/collision_angles.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

constexpr int kSeeds = 5;              // seeds 1..5: ~25 s per case
constexpr double kAnglesFrom = 5.0;    // Fig. 4's angles once the beads have synchronised (as data/scenes/fig4.toml)
constexpr double kSegregateBy = 20.0;  // Fig. 6's two cases are told apart by then (and fig4.toml's end)
// Standard errors a mean must clear its threshold by: 3 (one-sided, ~0.1 % of false
// alarms for normal means; with 5 seeds the t distribution's tail makes it ~1 %).
constexpr double kSigmas = 3.0;
// The README's Fig. 4 angles (degrees; L = 60, seed 1, 5 <= t <= 20) may differ from
// this box's mean by its standard error and by the one run's own scatter, which is the
// seeds' standard deviation (sqrt(kSeeds) standard errors): 3 of the combined.
constexpr double kReadmeSigmas = 3.0;
constexpr double kReadmeAA = 0.18, kReadmeBB = 0.26, kReadmeAB = 5.76;

SegregationOptions segregation_options() {
  SegregationOptions o;  // tiles of 3, M = 199 relabellings, threshold S/S_relabelled > 2
  o.interval = 5.0;
  return o;
}

struct MeanError {
  double mean = 0.0, error = 0.0, sd = 0.0;  // mean, its standard error, the standard deviation
};

MeanError over_seeds(const std::vector<double>& x) {
  MeanError m;
  for (const double v : x) m.mean += v;
  m.mean /= double(x.size());
  double ss = 0.0;
  for (const double v : x) ss += (v - m.mean) * (v - m.mean);
  m.sd = std::sqrt(ss / double(x.size() - 1));
  m.error = m.sd / std::sqrt(double(x.size()));
  return m;
}

// One seed's run to kSegregateBy: the mean angles (degrees) and the verdict.
struct SeedRun {
  double aa = 0, bb = 0, ab = 0;
  Verdict verdict;
};

SeedRun run_seed(SystemParams p, std::uint64_t seed, bool angles_too) {
  p.seed = seed;
  Simulation sim(p);
  CollisionAngleOptions ao;
  ao.start = kAnglesFrom;
  CollisionAngleObserver angles(2, ao);
  SegregationObserver seg(p, segregation_options());
  if (angles_too) sim.add_observer(&angles);
  sim.add_observer(&seg);
  REQUIRE(sim.run_until(kSegregateBy) == RunStatus::Completed);
  INFO("seed " << seed << ": " << sim.report());
  CHECK(sim.counters().contact_failures == 0);
  CHECK(sim.check_invariants().ok());
  SeedRun r;
  r.verdict = seg.verdict();
  if (angles_too) {
    const double deg = 180.0 / std::numbers::pi;
    CHECK(angles.total(0) > 1000);
    CHECK(angles.total(1) > 1000);
    CHECK(angles.total(2) > 1000);
    r.aa = angles.mean_angle(angles.pair_index(0, 0)) * deg;
    r.bb = angles.mean_angle(angles.pair_index(1, 1)) * deg;
    r.ab = angles.mean_angle(angles.pair_index(0, 1)) * deg;
  }
  WARN("seed " << seed << ": " << r.verdict.report()
               << (angles_too ? "; mean θ A-A " + std::to_string(r.aa) + "°, B-B " + std::to_string(r.bb) +
                                    "°, A-B " + std::to_string(r.ab) + "°"
                              : std::string()));
  return r;
}

}  // namespace

TEST_CASE("statistical: at Γ = 0.1, A-B collisions are steeper (Fig. 4) and the mixture segregates (Fig. 6)",
          "[statistical][long]") {
  const SystemParams p = edmd::test::small_paper_bilayer();
  REQUIRE(p.drive.amplitude == 0.1);
  std::vector<double> aa, bb, ab, steeper, ratio;
  int segregated = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const SeedRun r = run_seed(p, seed, true);
    aa.push_back(r.aa), bb.push_back(r.bb), ab.push_back(r.ab);
    steeper.push_back(r.ab - std::max(r.aa, r.bb));
    ratio.push_back(r.verdict.ratio);
    segregated += r.verdict.segregated ? 1 : 0;
  }
  const MeanError maa = over_seeds(aa), mbb = over_seeds(bb), mab = over_seeds(ab), ms = over_seeds(steeper),
                  mr = over_seeds(ratio);
  WARN("Fig. 4 over " << kSeeds << " seeds (t = " << kAnglesFrom << " to " << kSegregateBy << "): mean θ A-A "
                      << maa.mean << " ± " << maa.error << "°, B-B " << mbb.mean << " ± " << mbb.error << "°, A-B "
                      << mab.mean << " ± " << mab.error << "°; Fig. 6: S/S_relabelled " << mr.mean << " ± "
                      << mr.error << ", " << segregated << " of " << kSeeds << " segregated");
  // Fig. 4: A-B steeper than the steeper of A-A and B-B, by kSigmas standard errors.
  CHECK(ms.mean > kSigmas * ms.error);
  // The angles as numbers: the README's within their error.
  for (const auto& [name, m, readme] : {std::tuple{"A-A", maa, kReadmeAA}, std::tuple{"B-B", mbb, kReadmeBB},
                                        std::tuple{"A-B", mab, kReadmeAB}}) {
    INFO(name << ": " << m.mean << " ± " << m.error << "° (sd " << m.sd << "), README " << readme << "°");
    CHECK(std::abs(m.mean - readme) <= kReadmeSigmas * std::hypot(m.error, m.sd));
  }
  // Fig. 6: the ratio above the verdict's threshold by kSigmas standard errors.
  CHECK(mr.mean - segregation_options().threshold > kSigmas * mr.error);
}

TEST_CASE("statistical: at Γ = 0.25 the mixture stays mixed (Fig. 6)", "[statistical][long]") {
  SystemParams p = edmd::test::small_paper_bilayer();
  p.drive.amplitude = 0.25;
  std::vector<double> ratio;
  int segregated = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const SeedRun r = run_seed(p, seed, false);
    ratio.push_back(r.verdict.ratio);
    segregated += r.verdict.segregated ? 1 : 0;
  }
  const MeanError mr = over_seeds(ratio);
  WARN("Fig. 6, Γ = 0.25 over " << kSeeds << " seeds at t = " << kSegregateBy << ": S/S_relabelled " << mr.mean
                                 << " ± " << mr.error << ", " << segregated << " of " << kSeeds << " segregated");
  // Mixed: the ratio below the verdict's threshold by kSigmas standard errors, and near a
  // random mixture's (1; the segregated case reaches ~3 by then): below 1.5 likewise.
  CHECK(segregation_options().threshold - mr.mean > kSigmas * mr.error);
  CHECK(1.5 - mr.mean > kSigmas * mr.error);
}
