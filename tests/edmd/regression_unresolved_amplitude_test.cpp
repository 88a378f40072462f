// Regression: `simulate --gamma 1e30` was accepted and never advanced ("0.0% (0/0
// periods)"): at such an amplitude a bead's place in the gap is lost in the rounding of the
// plates' positions. An amplitude beyond kMaxAmplitudeOverRoom x H is refused up front,
// naming the key and the bound, by core (bounce, fig3) and by edmd (simulate, phase-diagram).
#include <catch2/catch.hpp>

#include <string>

#include "syncseg/core/params.hpp"
#include "syncseg/edmd/params.hpp"

using namespace syncseg;

namespace {

template <class Params>
std::string refusal(const Params& p) {
  try {
    p.validate();
  } catch (const core::ParameterError& e) {
    return e.name() + ": " + e.allowed();
  }
  return "";
}

}  // namespace

TEST_CASE("regression: an amplitude double precision cannot resolve against the gap is refused", "[regression]") {
  edmd::SystemParams bilayer = edmd::paper_bilayer();
  core::BeadPlateParams bead;
  for (const double gamma : {1e30, 1e300, 2.0 * core::kMaxAmplitudeOverRoom}) {
    INFO("amplitude " << gamma);
    bilayer.drive.amplitude = gamma;
    bilayer.drive.frequency = 1e-3;  // keeps Γω² finite, so the amplitude is what is refused
    bead.drive = bilayer.drive;
    CHECK(refusal(bilayer).rfind("drive.amplitude: <= 2^32 x gap.H", 0) == 0);
    CHECK(refusal(bead).rfind("drive.amplitude: <= 2^32 x gap.H", 0) == 0);
  }
  // At the bound itself both accept.
  bilayer.drive.amplitude = core::kMaxAmplitudeOverRoom * bilayer.room;
  bead.drive = bilayer.drive;
  bead.room = bilayer.room;
  CHECK(refusal(bilayer).empty());
  CHECK(refusal(bead).empty());
}
