#include "syncseg/ps_analysis/closed_forms.hpp"

#include <cmath>
#include <numbers>

#include "syncseg/core/params.hpp"

namespace syncseg::ps {

ClosedFormWindow closed_form_window(double restitution, double room) {
  core::require_in_half_open("restitution", restitution, 0.0, 1.0);
  core::require_positive("gap.H", room);
  constexpr double pi = std::numbers::pi;
  ClosedFormWindow w;
  w.sigma = 0.5 * pi * (1.0 + restitution) / (1.0 - restitution);
  w.gamma_min = room / (2.0 * std::sqrt(1.0 + w.sigma * w.sigma));
  w.gamma_max = room * std::sqrt(16.0 * w.sigma * w.sigma + pi * pi * pi * pi) / (2.0 * w.sigma * (pi * pi - 4.0));
  return w;
}

}  // namespace syncseg::ps
