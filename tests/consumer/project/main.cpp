// Calls the installed first-contact solver: a bead released at rest at mid-gap falls
// onto the bottom plate (Γ = 0, so the answer is sqrt(2 h / g)).
#include <cmath>
#include <cstdio>

#include "syncseg/core/contact.hpp"

int main() {
  syncseg::core::BeadPlateParams params;
  params.drive.amplitude = 0.0;
  params.room = 0.5;
  const syncseg::core::ContactSolver solver(params);
  const auto contact = solver.first_contact({0.25, 0.0, 0.0});
  const double expected = std::sqrt(2.0 * 0.25 / params.gravity);
  std::printf("%s (expected time %.17g)\n", contact.report().c_str(), expected);
  const bool ok = contact.found() && contact.plate == syncseg::core::Plate::Bottom &&
                  std::abs(contact.time - expected) < 1e-14;
  return ok ? 0 : 1;
}
