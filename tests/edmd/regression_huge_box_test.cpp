// Regression: a huge box (system.box = 1e9, found by a review of phase-diagram's inputs)
// was accepted by validate() and then failed inside the cell grid's allocation, as
// "internal error: cannot create std::vector larger than max_size()" (exit 1, no key
// named). The grid's size is now bounded (kMaxCells): such boxes are refused up front,
// naming the key and the bound, for the bilayer and the cube.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "syncseg/edmd/params.hpp"

using namespace syncseg;
using namespace syncseg::edmd;

namespace {

std::string refusal(const SystemParams& p) {
  try {
    p.validate();
  } catch (const core::ParameterError& e) {
    return e.name() + ": " + e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("regression: a box whose cell grid would exceed 2^28 cells is refused, naming the key and the bound",
          "[regression]") {
  SystemParams bilayer = paper_bilayer();
  for (const double box : {16385.0, 1e9, 1e300}) {
    bilayer.box = box;
    INFO("bilayer box " << box);
    const std::string why = refusal(bilayer);
    CHECK(why.rfind("box: ", 0) == 0);
    CHECK(why.find("< 16385") != std::string::npos);
  }
  bilayer.box = 16384.9;  // floor(L)^2 = 2^28 exactly: the largest grid allowed
  CHECK(refusal(bilayer).empty());
  CHECK(std::floor(bilayer.box) * std::floor(bilayer.box) == kMaxCells);

  SystemParams cube = elastic_cube(1000, 0.2618, 1);
  cube.box = 646.0;
  CHECK(refusal(cube).find("< 646") != std::string::npos);
  cube.box = 645.5;
  CHECK(refusal(cube).empty());
}
