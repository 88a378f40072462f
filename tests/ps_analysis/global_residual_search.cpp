#include "ps_analysis/global_residual_search.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <nlopt.hpp>

#include "syncseg/core/constants.hpp"

namespace syncseg::ps::test {

using core::kInf;
using core::kPi;
using core::kTwoPi;

std::vector<Orbit> global_residual_search(const OrbitParams& params, double gamma, int starts, double tolerance) {
  params.validate();
  const double T = params.period();
  // Objective: squared scaled residuals of (ii), (iii) with V from (i), over x = (φ1, T1/T).
  auto objective = [&](const std::vector<double>& x) {
    const Orbit o = complete_orbit(params, gamma, x[0], x[1] * T);
    const Eigen::Vector3d r = orbit_residuals(params, gamma, o.V, o.phi1, o.T1);
    const double z = params.room + gamma;
    return (r(1) / z) * (r(1) / z) + (r(2) / z) * (r(2) / z);
  };
  struct Ctx {
    decltype(objective)* f;
  } ctx{&objective};
  auto trampoline = [](const std::vector<double>& x, std::vector<double>&, void* data) {
    return (*static_cast<Ctx*>(data)->f)(x);
  };
  std::vector<Orbit> found;
  const int side = std::max(2, int(std::sqrt(double(starts))));
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      nlopt::opt opt(nlopt::LN_BOBYQA, 2);
      opt.set_lower_bounds({-kTwoPi, 1e-9});
      opt.set_upper_bounds({kTwoPi, 1.0 - 1e-9});
      opt.set_min_objective(trampoline, &ctx);
      opt.set_ftol_abs(1e-30);
      opt.set_xtol_rel(1e-15);
      opt.set_maxeval(2000);
      std::vector<double> x{-kPi + kTwoPi * (i + 0.5) / side, (j + 0.5) / side};
      double value = kInf;
      try {
        opt.optimize(x, value);
      } catch (const std::exception&) {
        // Roundoff-limited stops are fine; the value is checked below.
        value = objective(x);
      }
      if (!(std::sqrt(value) < tolerance)) continue;
      const Orbit o = complete_orbit(params, gamma, std::remainder(x[0], kTwoPi), x[1] * T);
      const bool seen = std::any_of(found.begin(), found.end(), [&](const Orbit& f) {
        return std::abs(std::remainder(f.phi1 - o.phi1, kTwoPi)) < 1e-6 && std::abs(f.T1 - o.T1) < 1e-6 * T;
      });
      if (!seen) found.push_back(o);
    }
  std::sort(found.begin(), found.end(), [](const Orbit& a, const Orbit& b) { return a.T1 < b.T1; });
  return found;
}

}  // namespace syncseg::ps::test
