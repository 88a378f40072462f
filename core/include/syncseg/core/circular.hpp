#pragma once
// Circular statistics of impact phases: how tightly a set of beads agrees on the plate
// phase at which it hits the bottom plate. Synchronized beads (phase synchronization,
// PS) give a spread that decays to zero.

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace syncseg::core {

/// Running sums of e^{i(φ - φ₀)}, φ₀ the first phase added. Measuring from a phase of
/// the set keeps the spread accurate when it is tiny: with plain Σ cos φ the resultant
/// length rounds to 1 and spreads below ~1e-8 rad read as 0.
class CircularSum {
 public:
  void add(double phase) noexcept {
    if (count_ == 0) reference_ = phase;
    const double d = phase - reference_;
    const double h = std::sin(0.5 * d);
    sin_sum_ += std::sin(d);
    versine_sum_ += 2.0 * h * h;  // 1 - cos d, without cancellation
    ++count_;
  }

  std::int64_t count() const noexcept { return count_; }

  /// Mean resultant length R = |Σ e^{iφ}| / n, in [0, 1] (1: all phases equal). NaN if empty.
  double resultant() const noexcept {
    if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
    const double n = double(count_);
    return std::hypot(n - versine_sum_, sin_sum_) / n;
  }
  /// Mean direction in [0, 2π). NaN if empty.
  double mean_phase() const noexcept {
    if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
    double a = std::remainder(reference_ + std::atan2(sin_sum_, double(count_) - versine_sum_),
                              2.0 * std::numbers::pi);
    if (a < 0.0) a += 2.0 * std::numbers::pi;
    return a;
  }
  /// Circular standard deviation sqrt(-2 ln R), radians: 0 for identical phases, the
  /// ordinary standard deviation for a narrow spread, infinite when R = 0. NaN if empty.
  double spread() const noexcept {
    if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
    const double n = double(count_);
    // 1 - R² = (2nV - V² - S²)/n², V = Σ(1 - cos d), S = Σ sin d: small terms only.
    const double q = (2.0 * n * versine_sum_ - versine_sum_ * versine_sum_ - sin_sum_ * sin_sum_) / (n * n);
    if (q <= 0.0) return 0.0;
    if (q >= 1.0) return std::numeric_limits<double>::infinity();
    return std::sqrt(-std::log1p(-q));  // -2 ln R = -ln R²
  }

 private:
  double reference_ = 0.0;
  double sin_sum_ = 0.0;
  double versine_sum_ = 0.0;
  std::int64_t count_ = 0;
};

}  // namespace syncseg::core
