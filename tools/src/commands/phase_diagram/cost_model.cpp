#include "syncseg/tools/commands/phase_diagram/cost_model.hpp"

#include <cmath>
#include <numbers>

namespace syncseg::tools {

double expected_run_cost(double frequency, double amplitude, double gravity, const RunCostModel& model) {
  const double omega = 2.0 * std::numbers::pi * frequency;
  const bool falls = gravity > 0.0;
  const double agitation = amplitude * omega * omega / (falls ? gravity : model.reference_gravity);
  double cost = std::pow(1.0 + agitation, model.agitation_exponent);
  if (falls && agitation > 0.0) {
    const double distance = std::log(agitation / model.chatter_centre) / model.chatter_width;
    cost *= std::exp(model.chatter_boost * std::exp(-0.5 * distance * distance));
    if (agitation < 1.0) cost *= model.resting_factor;
  }
  return cost;
}

}  // namespace syncseg::tools
