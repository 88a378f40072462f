#pragma once
// Random draws that come out the same with every standard library and compiler.
//
// The engine is std::mt19937_64, whose output the standard specifies to the bit; its
// distributions (std::uniform_real_distribution, std::normal_distribution,
// std::uniform_int_distribution, std::shuffle) are implementation-defined, so a seed would
// give other runs under libc++ or MSVC. Everything here is integer arithmetic or IEEE 754
// operations with one rounding each (std::fma where a compiler could otherwise contract
// a * b + c into an FMA on some targets and not on others). Only standard_normal_pair
// calls a transcendental function (std::log), which IEEE 754 does not require to be
// correctly rounded: its values may differ in the last bit between math libraries, but
// never the number of engine words it consumes, so the stream stays in step.

#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <random>
#include <ranges>
#include <utility>

namespace syncseg::core {

/// An engine whose every output is a uniform 64-bit word: std::mt19937_64, or a test's
/// scripted engine.
template <class G>
concept Uniform64Engine = std::uniform_random_bit_generator<G> && (G::min() == 0) &&
                          (G::max() == std::numeric_limits<std::uint64_t>::max());

/// Uniform on [0, 1) on the grid k·2^-53: the top 53 bits of one word, exactly.
template <Uniform64Engine G>
double uniform01(G& rng) {
  return double(rng() >> 11) * 0x1p-53;
}

/// Uniform on [a, b), a < b finite: a + (b − a)u in one rounding. Rounding can carry the
/// largest u up to b itself; that draw returns the double just below b instead.
template <Uniform64Engine G>
double uniform(G& rng, double a, double b) {
  const double x = std::fma(b - a, uniform01(rng), a);
  return x < b ? x : std::nextafter(b, a);
}

/// Uniform on {0, ..., n − 1}, n > 0, without modulo bias: words below 2^64 mod n are
/// drawn again, so the words kept cover every residue equally often (fewer than half are
/// ever redrawn, on average far fewer for small n).
template <Uniform64Engine G>
std::uint64_t uniform_below(G& rng, std::uint64_t n) {
  const std::uint64_t threshold = (0 - n) % n;  // (2^64 − n) mod n = 2^64 mod n
  std::uint64_t word = rng();
  while (word < threshold) word = rng();
  return word % n;
}

/// Fisher–Yates: every permutation of `range` equally likely, from n − 1 bounded draws.
template <std::ranges::random_access_range R, Uniform64Engine G>
  requires std::ranges::sized_range<R> && std::permutable<std::ranges::iterator_t<R>>
void shuffle(R&& range, G& rng) {
  const auto first = std::ranges::begin(range);
  for (auto i = std::uint64_t(std::ranges::size(range)); i > 1; --i) {
    const std::uint64_t j = uniform_below(rng, i);
    std::ranges::iter_swap(first + std::ranges::range_difference_t<R>(i - 1),
                           first + std::ranges::range_difference_t<R>(j));
  }
}

/// Two independent standard normal deviates, by Marsaglia's polar method: (u, v) uniform
/// in the unit disc (pairs outside it drawn again, 21% of them), then (u, v)·√(−2 ln s / s)
/// with s = u² + v². The transform is exact in distribution, not an approximation; what
/// departs from N(0, 1) is the 2^-52 grid of u and v, a few roundings (relative 1e-16),
/// and a tail cut at |z| ≈ 12 (the smallest s, 2^-104), all far below anything a sample
/// could detect. Chosen over Box–Muller because it needs no sin and cos: one call to
/// std::log is the only place a math library can make a difference.
template <Uniform64Engine G>
std::pair<double, double> standard_normal_pair(G& rng) {
  for (;;) {
    const double u = 2.0 * uniform01(rng) - 1.0;  // exact: the grid is 2^-52 wide
    const double v = 2.0 * uniform01(rng) - 1.0;
    const double s = std::fma(u, u, v * v);
    if (s > 0.0 && s < 1.0) {
      const double factor = std::sqrt(-2.0 * std::log(s) / s);
      return {u * factor, v * factor};
    }
  }
}

}  // namespace syncseg::core
