// Regression (issue 16, item 3's sweep): WindowOptions took max_gamma_step down to 1e-9, but
// the refinement's samples grow as 1/max_gamma_step (1e-5: about 8 s a window at the paper's
// parameters), and `window` with 1e-9 had no result after 120 s. Now validate() refuses a
// step below 1e-5 with the reason, and the documented default stays allowed.

#include <catch2/catch.hpp>

#include <string>

#include "syncseg/core/params.hpp"
#include "syncseg/ps_analysis/windows.hpp"

using namespace syncseg;

TEST_CASE("a relative Gamma step whose refinement would not finish is refused with the reason") {
  for (const double step : {1e-9, 1e-6, 0.99e-5}) {
    INFO("max_gamma_step = " << step);
    ps::WindowOptions o;
    o.max_gamma_step = step;
    try {
      o.validate();
      FAIL("validate() accepted it");
    } catch (const core::ParameterError& e) {
      CHECK(e.name() == "window.max_gamma_step");
      CHECK(std::string(e.what()).find("grows as 1/max_gamma_step") != std::string::npos);
    }
  }
  ps::WindowOptions o;  // the documented default, 5e-3
  CHECK_NOTHROW(o.validate());
  o.max_gamma_step = 1e-5;
  CHECK_NOTHROW(o.validate());
}
