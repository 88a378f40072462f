// The event queue: a calendar of buckets in front of an indexed 4-ary min-heap, ties
// broken by bead index. Compared with a brute-force minimum over random updates, and with
// an ordered set over long event-loop-like runs that exhaust and rebuild the calendar.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/scheduler.hpp"

using namespace syncseg::edmd;

namespace {
using syncseg::core::kInf;

// The bead the queue must return: smallest time, then smallest index.
std::uint32_t brute_top(const std::vector<double>& t) {
  std::uint32_t best = 0;
  for (std::uint32_t i = 1; i < t.size(); ++i)
    if (t[i] < t[best]) best = i;
  return best;
}
}  // namespace

TEST_CASE("scheduler: reset leaves every bead unscheduled", "[scheduler]") {
  Scheduler q;
  q.reset(7);
  CHECK(q.size() == 7);
  CHECK(q.top_time() == kInf);
  CHECK(q.top() == 0);  // ties by index
  for (std::uint32_t i = 0; i < 7; ++i) CHECK(q.time(i) == kInf);
  CHECK(q.bytes() >= 7 * (sizeof(double) + 2 * sizeof(std::uint32_t)));
}

TEST_CASE("scheduler: ties go to the lower bead index", "[scheduler]") {
  Scheduler q;
  q.reset(10);
  for (std::uint32_t i : {9u, 4u, 7u, 2u, 5u}) q.set(i, 1.0);
  CHECK(q.top() == 2);
  q.set(2, 2.0);
  CHECK(q.top() == 4);
  q.set(9, 0.5);
  CHECK(q.top() == 9);
  q.set(9, 1.0);
  CHECK(q.top() == 4);
}

TEST_CASE("scheduler: random updates against a brute-force minimum", "[scheduler]") {
  const std::size_t n = GENERATE(1u, 2u, 5u, 17u, 64u, 1000u);
  std::mt19937_64 rng(n);
  std::uniform_int_distribution<std::uint32_t> bead(0, std::uint32_t(n - 1));
  std::uniform_int_distribution<int> coarse(0, 20);  // few distinct values: many ties
  std::uniform_real_distribution<double> fine(0.0, 100.0);
  Scheduler q;
  q.reset(n);
  std::vector<double> t(n, kInf);
  for (int k = 0; k < 20000; ++k) {
    const std::uint32_t i = bead(rng);
    const int kind = k % 4;
    const double v = kind == 0 ? double(coarse(rng)) : kind == 1 ? kInf : fine(rng);
    q.set(i, v);
    t[i] = v;
    const std::uint32_t expected = brute_top(t);
    INFO("step " << k);
    REQUIRE(q.top_time() == t[expected]);
    REQUIRE(q.top() == expected);
    REQUIRE(q.time(i) == v);
  }
  for (std::uint32_t i = 0; i < n; ++i) CHECK(q.time(i) == t[i]);
}

TEST_CASE("scheduler: popping in order yields times sorted, ties by index", "[scheduler]") {
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> coarse(0, 50);
  const std::size_t n = 500;
  Scheduler q;
  q.reset(n);
  std::vector<double> t(n);
  for (std::uint32_t i = 0; i < n; ++i) q.set(i, t[i] = double(coarse(rng)));
  double last_time = -kInf;
  std::uint32_t last_bead = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = q.top();
    const double ti = q.top_time();
    CHECK(ti == t[i]);
    CHECK((ti > last_time || (ti == last_time && i > last_bead)));
    last_time = ti;
    last_bead = i;
    q.set(i, kInf);  // "pop"
  }
  CHECK(q.top_time() == kInf);
}

TEST_CASE("scheduler: shift moves every key and keeps the order", "[scheduler]") {
  Scheduler q;
  q.reset(4);
  q.set(0, 3.0);
  q.set(1, 1.5);
  q.set(2, 2.0);
  q.set(3, kInf);
  q.shift(1.0);
  CHECK(q.time(0) == 2.0);
  CHECK(q.time(1) == 0.5);
  CHECK(q.time(2) == 1.0);
  CHECK(q.time(3) == kInf);
  CHECK(q.top() == 1);
  CHECK(q.top_time() == 0.5);
  q.set(1, 5.0);
  CHECK(q.top() == 2);
}

TEST_CASE("scheduler: an event loop's pattern of updates, through rebuilds and shifts", "[scheduler]") {
  // Pop the earliest key and move it into the future (sometimes to infinity, sometimes to
  // the same time as another key); update random other keys too; shift the clock now and
  // then. Time runs far past every calendar horizon, so buckets run out and are rebuilt.
  const std::size_t n = GENERATE(3u, 100u, 5000u);
  std::mt19937_64 rng(n + 11);
  std::exponential_distribution<double> lead(10.0);
  std::uniform_int_distribution<std::uint32_t> bead(0, std::uint32_t(n - 1));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Scheduler q;
  q.reset(n);
  std::vector<double> t(n);
  std::set<std::pair<double, std::uint32_t>> reference;
  auto assign = [&](std::uint32_t i, double v) {
    reference.erase({t[i], i});
    t[i] = v;
    reference.insert({v, i});
    q.set(i, v);
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    t[i] = kInf;
    reference.insert({kInf, i});
  }
  for (std::uint32_t i = 0; i < n; ++i) assign(i, lead(rng));
  double last = -kInf;
  for (int step = 0; step < 100000; ++step) {
    const auto [tt, ti] = *reference.begin();
    INFO("step " << step);
    REQUIRE(q.top_time() == tt);
    REQUIRE(q.top() == ti);
    REQUIRE(tt >= last);  // popped in order
    last = tt;
    if (tt == kInf) break;
    const double u = unit(rng);
    assign(ti, u < 0.01 ? kInf : (u < 0.05 ? t[bead(rng)] : tt + lead(rng)));
    if (u > 0.7) {
      const std::uint32_t other = bead(rng);
      if (t[other] != kInf) assign(other, tt + lead(rng));
    }
    if (step % 5000 == 4999) {  // the simulation's rebase
      const double dt = std::floor(tt);
      q.shift(dt);
      std::set<std::pair<double, std::uint32_t>> shifted;
      for (std::uint32_t i = 0; i < n; ++i) shifted.insert({t[i] -= dt, i});
      reference.swap(shifted);
      last -= dt;
    }
    if (step % 997 == 0) {
      const std::uint32_t i = bead(rng);
      REQUIRE(q.time(i) == t[i]);
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) CHECK(q.time(i) == t[i]);
}
