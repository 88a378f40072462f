// Portable random draws: pinned known answers (the same on every standard library), the
// edge cases through a scripted engine, and the distributions' statistical properties.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

#include "syncseg/core/random.hpp"

using namespace syncseg::core;

namespace {

// The known answers below were computed in Python 3 by tests/core/random_known_answers.py:
// MT19937-64 written out from the reference algorithm (checked there against the
// standard's 10000th output) and the draws of random.hpp with exact rational rounding.
constexpr std::uint64_t kSeed = 20240614;

// Probability that a correct generator fails one statistical check below with a fresh
// seed (the seeds here are fixed, so each check either always passes or always fails).
constexpr double kFalseAlarm = 1e-6;

// Bound on |sample mean − mean| in standard errors, two-sided at kFalseAlarm (≈ 4.9).
double mean_bound_sigmas() {
  return boost::math::quantile(boost::math::normal(), 1.0 - kFalseAlarm / 2);
}

// Largest χ² a correct generator reaches with `dof` degrees of freedom, but at kFalseAlarm.
double chi_square_bound(int dof) {
  return boost::math::quantile(boost::math::complement(boost::math::chi_squared(dof), kFalseAlarm));
}

// Pearson's χ² of counts against equal expected counts.
double chi_square_uniform(const std::vector<std::int64_t>& counts) {
  const double total = double(std::accumulate(counts.begin(), counts.end(), std::int64_t{0}));
  const double expected = total / double(counts.size());
  double chi2 = 0.0;
  for (const std::int64_t c : counts) chi2 += (double(c) - expected) * (double(c) - expected) / expected;
  return chi2;
}

// An engine that plays back given words, to reach edge cases a real stream hits rarely.
class ScriptedEngine {
 public:
  using result_type = std::uint64_t;
  explicit ScriptedEngine(std::vector<std::uint64_t> words) : words_(std::move(words)) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }
  result_type operator()() { return words_.at(next_++); }
  std::size_t used() const { return next_; }

 private:
  std::vector<std::uint64_t> words_;
  std::size_t next_ = 0;
};

constexpr std::uint64_t kAllOnes = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kHalfWord = std::uint64_t{1} << 63;  // uniform01 = 1/2 exactly

}  // namespace

TEST_CASE("random: the engine is the standard's MT19937-64") {
  std::mt19937_64 reference;  // default seed 5489
  reference.discard(9999);
  CHECK(reference() == 9981545732273789042ull);  // [rand.predef]: the 10000th output
  std::mt19937_64 rng(kSeed);
  CHECK(rng() == 10856302204298771386ull);
  CHECK(rng() == 12552581046958746728ull);
  CHECK(rng() == 6629457170576134030ull);
}

TEST_CASE("random: known answers for a fixed seed") {
  SECTION("uniform01") {
    std::mt19937_64 rng(kSeed);
    CHECK(uniform01(rng) == 0.5885213217529949);
    CHECK(uniform01(rng) == 0.680476782070652);
    CHECK(uniform01(rng) == 0.3593835933369124);
  }
  SECTION("uniform") {
    std::mt19937_64 rng(kSeed);
    CHECK(uniform(rng, -3.0, 5.0) == 1.708170574023959);
    CHECK(uniform(rng, -3.0, 5.0) == 2.443814256565216);
    CHECK(uniform(rng, -3.0, 5.0) == -0.1249312533047009);
  }
  SECTION("uniform_below, small n") {
    std::mt19937_64 rng(kSeed);
    std::vector<std::uint64_t> draws(8);
    for (auto& d : draws) d = uniform_below(rng, 10);
    CHECK(draws == std::vector<std::uint64_t>{6, 8, 0, 6, 9, 5, 4, 1});
  }
  SECTION("uniform_below, n = 2^63 + 1: the 3rd to 5th words are redrawn") {
    std::mt19937_64 rng(kSeed);
    const std::uint64_t n = kHalfWord + 1;
    CHECK(uniform_below(rng, n) == 1632930167443995577ull);
    CHECK(uniform_below(rng, n) == 3329209010103970919ull);
    CHECK(uniform_below(rng, n) == 7456593774305175056ull);
  }
  SECTION("shuffle") {
    std::mt19937_64 rng(kSeed);
    std::vector<int> v(10);
    std::iota(v.begin(), v.end(), 0);
    shuffle(v, rng);
    CHECK(v == std::vector<int>{1, 3, 2, 4, 7, 8, 0, 9, 5, 6});
  }
  SECTION("standard_normal_pair") {
    // std::log may differ by an ulp between math libraries (see random.hpp); carried
    // through the division, the square root and the product that is a few ulps.
    constexpr double kLogUlps = 8 * std::numeric_limits<double>::epsilon();
    const std::array<std::pair<double, double>, 3> expected{{{0.8407287509807602, 1.7140731359013248},
                                                             {-1.1941383611795444, -1.3907195503710257},
                                                             {0.24577871124682546, -0.36717015606005987}}};
    std::mt19937_64 rng(kSeed);
    for (const auto& [a, b] : expected) {
      const auto [x, y] = standard_normal_pair(rng);
      CHECK(x == Approx(a).epsilon(kLogUlps).margin(0.0));
      CHECK(y == Approx(b).epsilon(kLogUlps).margin(0.0));
    }
  }
}

TEST_CASE("random: edge cases through a scripted engine") {
  SECTION("uniform01 spans [0, 1 − 2^-53]") {
    ScriptedEngine rng({0, kAllOnes, kHalfWord});
    CHECK(uniform01(rng) == 0.0);
    CHECK(uniform01(rng) == 1.0 - 0x1p-53);
    CHECK(uniform01(rng) == 0.5);
  }
  SECTION("uniform never returns b, even where a + (b − a)u rounds up to it") {
    ScriptedEngine rng({kAllOnes, 0});
    CHECK(uniform(rng, 1.0, 2.0) == std::nextafter(2.0, 1.0));  // 2 − 2^-53 rounds to 2
    CHECK(uniform(rng, 1.0, 2.0) == 1.0);
  }
  SECTION("uniform_below redraws exactly the words below 2^64 mod n") {
    const std::uint64_t n = 3 * (std::uint64_t{1} << 62);  // 2^64 mod n = 2^62
    const std::uint64_t threshold = std::uint64_t{1} << 62;
    ScriptedEngine rng({0, threshold - 1, threshold, kAllOnes});
    CHECK(uniform_below(rng, n) == threshold);  // the first two words were redrawn
    CHECK(rng.used() == 3);
    CHECK(uniform_below(rng, n) == kAllOnes - n);
    ScriptedEngine one({kAllOnes});
    CHECK(uniform_below(one, 1) == 0);
  }
  SECTION("standard_normal_pair redraws s = 0 and s >= 1") {
    // Words 0 give u = −1 (s = 2); kHalfWord gives u = 0 (s = 0 with v = 0).
    ScriptedEngine rng({0, 0, kHalfWord, kHalfWord, kHalfWord + (kHalfWord >> 1), kHalfWord});
    const auto [x, y] = standard_normal_pair(rng);  // u = 1/2, v = 0: s = 1/4
    CHECK(rng.used() == 6);
    CHECK(x == Approx(0.5 * std::sqrt(-2.0 * std::log(0.25) / 0.25)));
    CHECK(y == 0.0);
  }
}

TEST_CASE("random: uniform01 and uniform have the uniform law's range, mean and variance") {
  constexpr int kDraws = 1'000'000;
  const double z = mean_bound_sigmas();
  std::mt19937_64 rng(kSeed);
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = uniform01(rng);
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    sum += u - 0.5;
    sum_sq += (u - 0.5) * (u - 0.5);
  }
  // Var U = 1/12; Var (U − 1/2)² = 1/80 − 1/144 = 1/180.
  CHECK(std::abs(sum / kDraws) <= z * std::sqrt(1.0 / 12.0 / kDraws));
  CHECK(std::abs(sum_sq / kDraws - 1.0 / 12.0) <= z * std::sqrt(1.0 / 180.0 / kDraws));

  const double a = -3.0, b = 5.0;
  double shifted = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = uniform(rng, a, b);
    REQUIRE(x >= a);
    REQUIRE(x < b);
    shifted += x - 0.5 * (a + b);
  }
  CHECK(std::abs(shifted / kDraws) <= z * (b - a) * std::sqrt(1.0 / 12.0 / kDraws));
}

TEST_CASE("random: uniform_below is unbiased") {
  std::mt19937_64 rng(kSeed);
  SECTION("every value of a small range equally often (chi-square)") {
    constexpr std::uint64_t kValues = 7;
    constexpr int kDraws = 700'000;
    std::vector<std::int64_t> counts(kValues);
    for (int i = 0; i < kDraws; ++i) {
      const std::uint64_t k = uniform_below(rng, kValues);
      REQUIRE(k < kValues);
      ++counts[k];
    }
    CHECK(chi_square_uniform(counts) <= chi_square_bound(int(kValues) - 1));
  }
  SECTION("no modulo bias for n = 3·2^62, where word % n would put half the draws below 2^62") {
    const std::uint64_t n = 3 * (std::uint64_t{1} << 62);
    constexpr int kDraws = 200'000;
    int low = 0;
    for (int i = 0; i < kDraws; ++i) low += uniform_below(rng, n) < (std::uint64_t{1} << 62);
    const double p = 1.0 / 3.0;  // the true chance of a draw below 2^62
    CHECK(std::abs(double(low) / kDraws - p) <= mean_bound_sigmas() * std::sqrt(p * (1 - p) / kDraws));
  }
}

TEST_CASE("random: shuffle gives a permutation, each value equally likely at each position") {
  std::mt19937_64 rng(kSeed);
  SECTION("a permutation, and every value uniform over the positions (chi-square)") {
    constexpr int kSize = 6;
    constexpr int kShuffles = 120'000;
    std::vector<std::vector<std::int64_t>> counts(kSize, std::vector<std::int64_t>(kSize));
    std::array<int, kSize> v{};
    for (int s = 0; s < kShuffles; ++s) {
      std::iota(v.begin(), v.end(), 0);
      shuffle(v, rng);
      std::array<int, kSize> sorted = v;
      std::ranges::sort(sorted);
      std::array<int, kSize> identity{};
      std::iota(identity.begin(), identity.end(), 0);
      REQUIRE(sorted == identity);
      for (int pos = 0; pos < kSize; ++pos) ++counts[pos][v[pos]];
    }
    for (int pos = 0; pos < kSize; ++pos) {
      INFO("position " << pos);
      CHECK(chi_square_uniform(counts[pos]) <= chi_square_bound(kSize - 1));
    }
  }
  SECTION("all 24 orders of 4 values equally often (chi-square)") {
    constexpr int kShuffles = 240'000;
    std::vector<std::int64_t> counts(24);
    for (int s = 0; s < kShuffles; ++s) {
      std::array<int, 4> v{0, 1, 2, 3};
      shuffle(v, rng);
      // The permutation's rank among the 24, by counting smaller values to the right.
      int rank = 0;
      for (int i = 0; i < 4; ++i) {
        int smaller = 0;
        for (int j = i + 1; j < 4; ++j) smaller += v[j] < v[i];
        rank = rank * (4 - i) + smaller;
      }
      ++counts[rank];
    }
    CHECK(chi_square_uniform(counts) <= chi_square_bound(23));
  }
  SECTION("ranges of 0 and 1 elements are left as they are and consume no words") {
    ScriptedEngine none({});
    std::vector<int> empty, single{7};
    shuffle(empty, none);
    shuffle(single, none);
    CHECK(single == std::vector<int>{7});
    CHECK(none.used() == 0);
  }
}

TEST_CASE("random: standard_normal_pair has the normal law's moments, and its two values are uncorrelated") {
  constexpr int kPairs = 500'000;
  constexpr int kValues = 2 * kPairs;
  const double z = mean_bound_sigmas();
  const double below_one = boost::math::cdf(boost::math::normal(), 1.0);  // Φ(1) ≈ 0.841
  std::mt19937_64 rng(kSeed);
  double sum = 0.0, sum_sq = 0.0, product = 0.0;
  int count_below_one = 0;
  for (int i = 0; i < kPairs; ++i) {
    const auto [x, y] = standard_normal_pair(rng);
    sum += x + y;
    sum_sq += x * x + y * y;
    product += x * y;
    count_below_one += (x < 1.0) + (y < 1.0);
  }
  // Var Z = 1, Var Z² = 2, Var XY = 1 for independent X, Y.
  CHECK(std::abs(sum / kValues) <= z * std::sqrt(1.0 / kValues));
  CHECK(std::abs(sum_sq / kValues - 1.0) <= z * std::sqrt(2.0 / kValues));
  CHECK(std::abs(product / kPairs) <= z * std::sqrt(1.0 / kPairs));
  CHECK(std::abs(double(count_below_one) / kValues - below_one) <=
        z * std::sqrt(below_one * (1 - below_one) / kValues));
}
