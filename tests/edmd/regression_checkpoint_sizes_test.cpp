// Regression: Simulation::load checked the bead count in the header and the size of the
// event table, but not the sizes of the other per-bead arrays, nor the species labels: a
// corrupt checkpoint with a short bead array (or a species beyond the scene's) loaded
// "successfully" and the run then read past the arrays' ends. Fixed: load() checks
// every array against the bead count (and the cell grid), and every species and cell
// coordinate against the scene, and throws std::runtime_error otherwise.
#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include "edmd/support.hpp"
#include "syncseg/edmd/simulation.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

// Offsets in Simulation::save's layout: the header, then size-prefixed arrays.
constexpr std::size_t kHeader = edmd::test::kCheckpointHeader;

std::string checkpoint_of(Simulation& sim) {
  std::stringstream out;
  sim.save(out);
  return out.str();
}

void require_refused(const SystemParams& p, const std::string& bytes) {
  Simulation fresh(p);
  std::stringstream in(bytes);
  CHECK_THROWS_AS(fresh.load(in), std::runtime_error);
}

}  // namespace

TEST_CASE("regression: a checkpoint with a short bead array is refused", "[regression][checkpoint]") {
  const SystemParams p = edmd::test::small_paper_bilayer(10.0, 40);
  Simulation sim(p);
  sim.run_until(0.05);
  std::string bytes = checkpoint_of(sim);
  std::uint64_t n = 0;
  std::memcpy(&n, bytes.data() + kHeader, 8);
  REQUIRE(n == 40);  // the layout this test relies on
  // Drop the last bead from the bead array (and say so in its size prefix).
  const std::uint64_t fewer = n - 1;
  std::memcpy(bytes.data() + kHeader, &fewer, 8);
  bytes.erase(kHeader + 8 + fewer * sizeof(Bead), sizeof(Bead));
  require_refused(p, bytes);
}

TEST_CASE("regression: a checkpoint with a species the scene does not have is refused", "[regression][checkpoint]") {
  const SystemParams p = edmd::test::small_paper_bilayer(10.0, 40);
  Simulation sim(p);
  sim.run_until(0.05);
  std::string bytes = checkpoint_of(sim);
  const std::size_t species_at = kHeader + (8 + 40 * sizeof(Bead)) + 2 * (8 + 40 * sizeof(std::uint32_t));
  std::uint64_t size = 0;
  std::memcpy(&size, bytes.data() + species_at, 8);
  REQUIRE(size == 40);
  bytes[species_at + 8 + 7] = char(5);  // bead 7 becomes species 5 of 2
  require_refused(p, bytes);
}
