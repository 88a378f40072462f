#pragma once
// Numeric constants and the Boost.Math root-finder policy shared by core, ps_analysis and
// edmd, written once so that every library means the same thing by them.

#include <boost/math/policies/policy.hpp>
#include <limits>
#include <numbers>

namespace syncseg::core {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;  ///< one drive period in phase
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// Policy for the Boost.Math root finders (toms748_solve): no exceptions on the hot paths.
/// A bracket out of order or without a sign change (domain_error) comes back as a NaN
/// pair instead of a throw, as does a failure to bracket (evaluation_error); an exhausted
/// iteration budget comes back through the iteration count. Every caller passes a proper
/// bracket and checks what it needs.
using QuietPolicy = boost::math::policies::policy<
    boost::math::policies::evaluation_error<boost::math::policies::ignore_error>,
    boost::math::policies::domain_error<boost::math::policies::ignore_error>>;

}  // namespace syncseg::core
