#include "syncseg/core/riding.hpp"

#include <cmath>

#include "syncseg/core/constants.hpp"

namespace syncseg::core {

bool liftoff_advance(const PlateMotion& plates, double gravity, Plate plate, double phase,
                     double& advance) noexcept {
  advance = 0.0;
  if (separating_acceleration(plates, gravity, plate, phase) >= 0.0) return true;
  const double accel = plates.amplitude * plates.omega * plates.omega;
  if (!(accel > gravity)) return false;  // the plate never out-accelerates gravity
  const double alpha = std::asin(gravity / accel);
  const double target = plate == Plate::Bottom ? alpha : kPi - alpha;
  double ahead = std::fmod(target - phase, kTwoPi);
  if (ahead < 0.0) ahead += kTwoPi;
  // Just past the target the plate no longer presses (the free window after it is
  // π - 2α wide): a "pressing" verdict there is rounding, so let go now.
  if (ahead > kTwoPi - 0.5 * (kPi - 2.0 * alpha)) ahead = 0.0;
  advance = ahead;
  return true;
}

double accumulation_time(double leave_speed, double separating_accel, double eps) noexcept {
  if (!(eps < 1.0) || !(separating_accel < 0.0)) return kInf;
  return 2.0 * leave_speed / (-separating_accel * (1.0 - eps));
}

}  // namespace syncseg::core
