#pragma once
// The paper's closed-form PS window, Γ_min = H/(2√(1+σ²)) and
// Γ_max = H√(16σ² + π⁴)/(2σ(π² - 4)) with 2σ = π(1+ε)/(1-ε).
//
// What they are exactly (ps_analysis/README.md): the window of the g = 0 model, whose
// orbits are symmetric (T1 = T2 = T/2). Γ_min is the fold where the symmetric orbit is
// born (tan φ1 = 1/σ); Γ_max is the symmetry-breaking pitchfork where one multiplier of
// the half-period map reaches -1, so D's reaches +1 (tan φ1 = -4σ/π²). With g > 0 they
// are the limit of the exact windows as g/(Γω²) -> 0.

namespace syncseg::ps {

struct ClosedFormWindow {
  double sigma = 0.0;      ///< σ = π(1+ε)/(2(1-ε))
  double gamma_min = 0.0;  ///< fold
  double gamma_max = 0.0;  ///< symmetry-breaking pitchfork
};

/// Throws ParameterError for ε outside [0, 1) or H <= 0.
ClosedFormWindow closed_form_window(double restitution, double room);

}  // namespace syncseg::ps
