// Calls the installed libraries. core: a bead released at rest at mid-gap falls onto the
// bottom plate (Γ = 0, so the answer is sqrt(2 h / g)). ps_analysis (which links GSL
// privately, and needs no NLopt): at g = 0 the closed-form PS window is exact, so halfway
// through it all_orbits finds exactly one stable period-1 orbit.
#include <cmath>
#include <cstdio>

#include "syncseg/core/contact.hpp"
#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/orbit_solver.hpp"

namespace {

bool core_contact_ok() {
  syncseg::core::BeadPlateParams params;
  params.drive.amplitude = 0.0;
  params.room = 0.5;
  const syncseg::core::ContactSolver solver(params);
  const auto contact = solver.first_contact({0.25, 0.0, 0.0});
  const double expected = std::sqrt(2.0 * 0.25 / params.gravity);
  std::printf("%s (expected time %.17g)\n", contact.report().c_str(), expected);
  return contact.found() && contact.plate == syncseg::core::Plate::Bottom &&
         std::abs(contact.time - expected) < 1e-14;
}

bool ps_window_ok() {
  syncseg::ps::OrbitParams params;
  params.gravity = 0.0;
  const auto window = syncseg::ps::closed_form_window(params.restitution, params.room);
  const double gamma = 0.5 * (window.gamma_min + window.gamma_max);
  const auto set = syncseg::ps::all_orbits(params, gamma);
  std::printf("%s", set.report().c_str());
  return set.stable_count() == 1;
}

}  // namespace

int main() {
  const bool core_ok = core_contact_ok();
  const bool ps_ok = ps_window_ok();
  return core_ok && ps_ok ? 0 : 1;
}
