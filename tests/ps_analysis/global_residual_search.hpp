#pragma once
// An independent route to the period-1 orbits for the ps_analysis tests: NLopt global
// minimisation of the orbit equations' residual, with no use of all_orbits's family
// Γ(T1). Test support only, so that NLopt is needed to build the tests and not by the
// library or its users.

#include <vector>

#include "syncseg/ps_analysis/orbit_equations.hpp"

namespace syncseg::ps::test {

/// NLopt BOBYQA minimisation of the residual of equations (ii), (iii) (V from (i)) over
/// (φ1, T1), restarted from a grid of about `starts` points; returns the distinct zeros
/// found (residual below `tolerance`), by T1. Throws core::ParameterError for bad params.
std::vector<Orbit> global_residual_search(const OrbitParams& params, double gamma, int starts = 400,
                                          double tolerance = 1e-9);

}  // namespace syncseg::ps::test
