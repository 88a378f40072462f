#pragma once
// Small helpers shared by the edmd tests: parameter sets, bead-state comparison, and
// observers that record or police the event stream. Nothing here calls edmd's own
// predictors: these are the independent checks the tests compare against.

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/params.hpp"
#include "syncseg/edmd/simulation.hpp"

namespace syncseg::edmd::test {

using core::kTwoPi;
inline constexpr double kRound = std::numeric_limits<double>::epsilon();

/// Bytes before the first array of Simulation::save's layout (magic, version, parameters'
/// fingerprint, bead count, epoch, clock, counters), for tests that edit checkpoints.
inline constexpr std::size_t kCheckpointHeader = 4 + 4 + 8 + 8 + 8 + 8 + sizeof(Counters);

/// One species with the same ε against the plates and against itself.
inline core::RestitutionTable single_species(double eps) {
  core::RestitutionTable t;
  t.species = {"A"};
  t.plate = {eps};
  t.pair = {{eps}};
  return t;
}

/// The paper's bilayer on a smaller box: L = 30, 784 beads (half A, half B), the same
/// area fraction 3136/60² ≈ 0.87 beads per unit area.
inline SystemParams small_paper_bilayer(double box = 30.0, std::int64_t beads = 784, std::uint64_t seed = 1) {
  SystemParams p = paper_bilayer();
  p.box = box;
  p.counts = {beads / 2, beads - beads / 2};
  p.seed = seed;
  return p;
}

/// Every field of every bead, compared exactly (bit for bit, as doubles compare equal).
/// Returns an empty string when equal, else a description of the first difference.
inline std::string compare_states(const Simulation& a, const Simulation& b) {
  if (a.size() != b.size()) return "sizes differ";
  if (a.time() != b.time()) return "times differ";
  for (std::uint32_t i = 0; i < a.size(); ++i) {
    const auto x = a.bead(i), y = b.bead(i);
    if (x.x != y.x || x.y != y.y || x.z != y.z || x.vx != y.vx || x.vy != y.vy || x.vz != y.vz || x.id != y.id ||
        x.species != y.species || x.motion != y.motion) {
      std::ostringstream out;
      out.precision(17);
      out << "bead " << i << " (ids " << x.id << ", " << y.id << ") differs: z " << x.z << " vs " << y.z << ", vz "
          << x.vz << " vs " << y.vz;
      return out.str();
    }
  }
  return {};
}

/// Records the time of every pair collision and plate impact and checks that it never
/// decreases; throws once more than `budget` collisions were seen (a run that spins on
/// collisions fails instead of hanging).
class EventLog : public Observer {
 public:
  explicit EventLog(std::int64_t budget = std::numeric_limits<std::int64_t>::max()) : budget_(budget) {}
  bool wants_pairs() const override { return true; }
  bool wants_plates() const override { return true; }
  void on_pair(const PairCollision& c) override {
    note(c.time);
    if (!std::isfinite(c.normal[0] + c.normal[1] + c.normal[2])) ++non_finite;
    const double len = std::sqrt(c.normal[0] * c.normal[0] + c.normal[1] * c.normal[1] + c.normal[2] * c.normal[2]);
    max_normal_error = std::max(max_normal_error, std::abs(len - 1.0));
    ++pairs;
  }
  void on_plate(const PlateImpact& p) override {
    note(p.time);
    if (!std::isfinite(p.v_after) || !std::isfinite(p.v_before)) ++non_finite;
    if (p.phase < 0.0 || p.phase >= kTwoPi) ++bad_phase;
    ++plates;
  }

  std::int64_t pairs = 0, plates = 0;
  std::int64_t backwards = 0;     ///< events earlier than the previous one
  double worst_backwards = 0.0;   ///< by how much
  std::int64_t non_finite = 0, bad_phase = 0;
  double max_normal_error = 0.0;
  double first = core::kNaN, last = -core::kInf;

 private:
  void note(double t) {
    if (std::isnan(first)) first = t;
    if (t < last) {
      ++backwards;
      worst_backwards = std::max(worst_backwards, last - t);
    }
    last = std::max(last, t);
    if (pairs + plates >= budget_) throw std::runtime_error("event budget exhausted: the run spins");
  }
  std::int64_t budget_;
};

}  // namespace syncseg::edmd::test
