// The window map: region classification from constructed windows, and a small real map
// (f = 50, 100; species A and B) consistent with find_windows and the closed forms.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "syncseg/ps_analysis/window_map.hpp"

using namespace syncseg;
using namespace syncseg::ps;

namespace {

GammaInterval interval(double lo, double hi) {
  GammaInterval g;
  g.low.gamma = lo;
  g.high.gamma = hi;
  return g;
}

SpeciesWindow species(const std::string& name, std::vector<GammaInterval> unique) {
  SpeciesWindow w;
  w.species.name = name;
  w.unique = std::move(unique);
  return w;
}

bool inside(const std::vector<GammaInterval>& u, double gamma) {
  for (const auto& i : u)
    if (gamma > i.low.gamma && gamma < i.high.gamma) return true;
  return false;
}

}  // namespace

TEST_CASE("classify: regions from constructed windows", "[window_map]") {
  WindowMapPoint point;
  CHECK(classify(point, 0.1) == Region::None);  // no species at all

  // A in PS on (0.05, 0.23); B on (0.02, 0.10) and again on (0.15, 0.17).
  point.species.push_back(species("A", {interval(0.05, 0.23)}));
  point.species.push_back(species("B", {interval(0.02, 0.10), interval(0.15, 0.17)}));
  CHECK(classify(point, 0.07) == Region::AllPS);
  CHECK(classify(point, 0.16) == Region::AllPS);
  CHECK(classify(point, 0.12) == Region::FirstOnly);
  CHECK(classify(point, 0.20) == Region::FirstOnly);
  CHECK(classify(point, 0.03) == Region::OtherOnly);
  CHECK(classify(point, 0.01) == Region::None);
  CHECK(classify(point, 0.30) == Region::None);
  // Open intervals: an end itself is outside.
  CHECK(classify(point, 0.05) == Region::OtherOnly);
  CHECK(classify(point, 0.10) == Region::FirstOnly);
  CHECK(classify(point, 0.23) == Region::None);

  // Three species: "all" needs every one; one other species is enough for OtherOnly.
  point.species.push_back(species("C", {interval(0.06, 0.08)}));
  CHECK(classify(point, 0.07) == Region::AllPS);
  CHECK(classify(point, 0.09) == Region::FirstOnly);
  point.species[0].unique.clear();
  CHECK(classify(point, 0.07) == Region::OtherOnly);
  // A single species: AllPS or None.
  WindowMapPoint one;
  one.species.push_back(species("A", {interval(0.05, 0.23)}));
  CHECK(classify(one, 0.1) == Region::AllPS);
  CHECK(classify(one, 0.3) == Region::None);

  for (const auto r : {Region::AllPS, Region::FirstOnly, Region::OtherOnly, Region::None})
    CHECK(std::string(to_string(r)) != "?");
  CHECK(std::string(to_string(MapAxis::Frequency)) == "frequency");
  CHECK(std::string(to_string(MapAxis::Room)) == "H");
  CHECK(std::string(to_string(MapAxis::Gravity)) == "gravity");
}

TEST_CASE("a small real map (f = 50, 100, A and B) agrees with find_windows", "[window_map]") {
  const OrbitParams base;  // H = 0.5, g = 980
  const std::vector<SpeciesSpec> ab = {{"A", 0.5}, {"B", 0.8}};
  std::vector<double> fractions;
  const WindowMap map = window_map(base, ab, MapAxis::Frequency, {50.0, 100.0}, {},
                                   [&](double x) { fractions.push_back(x); });
  CHECK(map.axis == MapAxis::Frequency);
  REQUIRE(map.points.size() == 2);
  REQUIRE(fractions.size() == 4);
  for (std::size_t i = 0; i < fractions.size(); ++i) CHECK(fractions[i] == Approx(double(i + 1) / 4.0));

  double largest = 0.0;
  for (std::size_t i = 0; i < 2; ++i) {
    const WindowMapPoint& pt = map.points[i];
    const double f = i == 0 ? 50.0 : 100.0;
    CHECK(pt.axis_value == f);
    CHECK(pt.params.frequency == f);
    REQUIRE(pt.species.size() == 2);
    for (std::size_t s = 0; s < 2; ++s) {
      const SpeciesWindow& w = pt.species[s];
      CHECK(w.species.name == ab[s].name);
      OrbitParams p = base;
      p.frequency = f;
      p.restitution = ab[s].restitution;
      const WindowReport r = find_windows(p);
      INFO("f " << f << " species " << ab[s].name << "\n" << r.report());
      REQUIRE(w.stable.has_value() == r.stable.has_value());
      REQUIRE(w.stable);
      CHECK(w.stable->low.gamma == r.stable->low.gamma);
      CHECK(w.stable->high.gamma == r.stable->high.gamma);
      REQUIRE(w.unique.size() == r.unique.size());
      for (std::size_t k = 0; k < w.unique.size(); ++k) {
        CHECK(w.unique[k].low.gamma == r.unique[k].low.gamma);
        CHECK(w.unique[k].high.gamma == r.unique[k].high.gamma);
      }
      const ClosedFormWindow c = closed_form_window(ab[s].restitution, base.room);
      CHECK(w.closed.gamma_min == c.gamma_min);
      CHECK(w.closed.gamma_max == c.gamma_max);
      CHECK(w.max_error == r.max_error);
      largest = std::max(largest, r.max_error);
      // Gravity only narrows the window from below.
      CHECK(w.stable->low.gamma > c.gamma_min);
    }
    // The regions agree with the windows, everywhere on a fine Γ grid.
    for (int k = 1; k < 300; ++k) {
      const double gamma = 0.001 * k;
      const bool a = inside(pt.species[0].unique, gamma), b = inside(pt.species[1].unique, gamma);
      const Region expect = a && b ? Region::AllPS : a ? Region::FirstOnly : b ? Region::OtherOnly : Region::None;
      INFO("Gamma " << gamma);
      CHECK(classify(pt, gamma) == expect);
    }
    // The paper's picture: B's window opens first (ε_B > ε_A), at Γ = 0.1 both are in PS.
    CHECK(pt.species[1].stable->low.gamma < pt.species[0].stable->low.gamma);
    CHECK(classify(pt, 0.1) == Region::AllPS);
    CHECK(classify(pt, 0.3) == Region::None);
  }
  CHECK(map.max_error == largest);
}

TEST_CASE("window_map over H and g sets the axis parameter", "[window_map]") {
  const OrbitParams base;
  const std::vector<SpeciesSpec> a = {{"A", 0.5}};
  const WindowMap by_room = window_map(base, a, MapAxis::Room, {0.4, 0.7});
  REQUIRE(by_room.points.size() == 2);
  CHECK(by_room.points[1].params.room == 0.7);
  CHECK(by_room.points[1].params.frequency == base.frequency);
  CHECK(by_room.points[1].species[0].closed.gamma_min == closed_form_window(0.5, 0.7).gamma_min);
  // A wider gap needs a larger drive.
  const double r = by_room.points[1].species[0].stable->low.gamma / by_room.points[0].species[0].stable->low.gamma;
  CHECK(r > 1.0);

  const WindowMap by_g = window_map(base, a, MapAxis::Gravity, {0.0, 980.0});
  REQUIRE(by_g.points.size() == 2);
  CHECK(by_g.points[0].params.gravity == 0.0);
  // At g = 0 the map's window is the closed form, to round-off: README, <= 8e-16 relative
  // (windows_test holds it on 18 cases), with the same margin 2.
  constexpr double kClosedFormTol = 2 * 8e-16;
  CHECK(by_g.points[0].species[0].stable->low.gamma ==
        Approx(by_g.points[0].species[0].closed.gamma_min).epsilon(kClosedFormTol));
  CHECK(by_g.points[0].species[0].stable->high.gamma ==
        Approx(by_g.points[0].species[0].closed.gamma_max).epsilon(kClosedFormTol));
}

TEST_CASE("window_map rejects an empty species list and bad options", "[window_map][errors]") {
  try {
    window_map(OrbitParams{}, {}, MapAxis::Frequency, {50.0});
    FAIL("no throw");
  } catch (const core::ParameterError& e) {
    CHECK(e.name() == "species.count");
  }
  WindowOptions bad;
  bad.grid = 10;
  try {
    window_map(OrbitParams{}, {{"A", 0.5}}, MapAxis::Frequency, {50.0}, bad);
    FAIL("no throw");
  } catch (const core::ParameterError& e) {
    CHECK(e.name() == "window.grid");
  }
  // A bad axis value is caught by the parameter validation.
  CHECK_THROWS_AS(window_map(OrbitParams{}, {{"A", 0.5}}, MapAxis::Frequency, {-50.0}), core::ParameterError);
  CHECK_THROWS_AS(window_map(OrbitParams{}, {{"A", 1.0}}, MapAxis::Frequency, {50.0}), core::ParameterError);
  const WindowMap empty = window_map(OrbitParams{}, {{"A", 0.5}}, MapAxis::Frequency, {});
  CHECK(empty.points.empty());
}

TEST_CASE("window_map over the restitution: each point is find_windows at that eps", "[window_map]") {
  const OrbitParams base;  // H = 0.5, f = 50, g = 980
  const WindowMap map = window_map(base, {{"A", 0.5}}, MapAxis::Restitution, {0.3, 0.8});
  REQUIRE(map.points.size() == 2);
  for (const auto& point : map.points) {
    OrbitParams p = base;
    p.restitution = point.axis_value;
    const WindowReport direct = find_windows(p);
    const SpeciesWindow& w = point.species.front();
    CHECK(w.species.restitution == point.axis_value);
    REQUIRE(w.stable);
    REQUIRE(direct.stable);
    // The same computation: equal to the last bit.
    CHECK(w.stable->low.gamma == direct.stable->low.gamma);
    CHECK(w.stable->high.gamma == direct.stable->high.gamma);
    // Closed forms follow the axis value, not the species' own ε.
    CHECK(w.closed.gamma_min == closed_form_window(point.axis_value, p.room).gamma_min);
  }
}
