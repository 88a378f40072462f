// The predicted regions' shading (tools/figures/regions.hpp shade_polygons) against chosen
// windows whose ends are straight lines in the axis: the polygons' areas per shade equal
// the integrals of the bands between those lines (worked by hand), the gray band is told
// apart, and a species whose unique intervals change in number steps at the midpoint.

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <vector>

#include "syncseg/tools/figures/regions.hpp"

using namespace syncseg;
using namespace syncseg::tools;

namespace {

ps::SpeciesWindow unique_window(std::vector<std::pair<double, double>> intervals) {
  ps::SpeciesWindow w;
  for (const auto& [low, high] : intervals) {
    ps::GammaInterval u;
    u.low.gamma = low;
    u.high.gamma = high;
    w.unique.push_back(u);
  }
  return w;
}

ps::WindowMapPoint map_point(double x, std::vector<ps::SpeciesWindow> species) {
  ps::WindowMapPoint p;
  p.axis_value = x;
  p.species = std::move(species);
  return p;
}

// The shoelace area of each shade's polygons.
std::map<Shade, double> areas(const std::vector<ShadePolygon>& polygons) {
  std::map<Shade, double> out;
  for (const auto& p : polygons) {
    double twice = 0.0;
    for (std::size_t k = 0; k < p.vertices.size(); ++k) {
      const auto& [x0, y0] = p.vertices[k];
      const auto& [x1, y1] = p.vertices[(k + 1) % p.vertices.size()];
      twice += x0 * y1 - x1 * y0;
    }
    out[p.shade] += std::abs(twice) / 2.0;
  }
  return out;
}

constexpr double kTop = 0.6;
constexpr int kStrips = 8;
constexpr double kRounding = 1e-12;  // sums of a few dozen products of decimal coordinates

}  // namespace

TEST_CASE("regions: the shading polygons follow straight window ends exactly", "[tools][figures]") {
  // On a linear axis, x = 1 and 2 (cells from 0.5 to 2.5). A: (0.1, 0.4) to (0.1, 0.5); B:
  // (0.05, 0.3) to (0.05, 0.2). Both in PS from 0.1 to B's top; the gray band from B's top
  // to A's; only B in PS from 0.05 to 0.1.
  ps::WindowMap map;
  map.points.push_back(map_point(1.0, {unique_window({{0.1, 0.4}}), unique_window({{0.05, 0.3}})}));
  map.points.push_back(map_point(2.0, {unique_window({{0.1, 0.5}}), unique_window({{0.05, 0.2}})}));
  const auto polygons = shade_polygons(map, kTop, false, kStrips);
  const auto area = areas(polygons);
  // Each band's area: the left half-step at x = 1's widths, the step the mean of the two
  // widths (straight lines), the right half-step at x = 2's.
  const auto band = [](double w1, double w2) { return 0.5 * w1 + 0.5 * (w1 + w2) + 0.5 * w2; };
  CHECK(area.at(Shade::AllPS) == Approx(band(0.3 - 0.1, 0.2 - 0.1)).margin(kRounding));
  CHECK(area.at(Shade::GrayBand) == Approx(band(0.4 - 0.3, 0.5 - 0.2)).margin(kRounding));
  CHECK(area.at(Shade::OtherOnly) == Approx(band(0.05, 0.05)).margin(kRounding));
  CHECK(area.count(Shade::FirstOnly) == 0);
  CHECK(area.count(Shade::None) == 0);
  // Every vertex lies on a window end (interpolated) or on the axis' bottom or top.
  for (const auto& p : polygons)
    for (const auto& [x, y] : p.vertices) {
      const double t = std::clamp(x - 1.0, 0.0, 1.0);
      const std::vector<double> ends = {0.0, kTop, 0.1, 0.05, 0.4 + 0.1 * t, 0.3 - 0.1 * t};
      const bool on_end = std::any_of(ends.begin(), ends.end(), [&](double e) { return std::abs(e - y) < kRounding; });
      CHECK(on_end);
    }
}

TEST_CASE("regions: a species whose unique intervals change in number steps at the midpoint", "[tools][figures]") {
  // A alone: one interval (0.1, 0.3) at x = 1, two, (0.1, 0.2) and (0.25, 0.3), at x = 2.
  ps::WindowMap map;
  map.points.push_back(map_point(1.0, {unique_window({{0.1, 0.3}})}));
  map.points.push_back(map_point(2.0, {unique_window({{0.1, 0.2}, {0.25, 0.3}})}));
  const auto area = areas(shade_polygons(map, kTop, false, kStrips));
  // From 0.5 to 1.5 the first window (width 0.2), from 1.5 to 2.5 the second (0.1 + 0.05).
  CHECK(area.at(Shade::AllPS) == Approx(1.0 * 0.2 + 1.0 * 0.15).margin(kRounding));
  CHECK(area.size() == 1);
}

TEST_CASE("regions: the gray band needs every species out of PS past its window's top", "[tools][figures]") {
  const ps::WindowMapPoint p = map_point(1.0, {unique_window({{0.1, 0.4}}), unique_window({{0.2, 0.3}})});
  CHECK(shade_of(p, 0.25) == Shade::AllPS);
  CHECK(shade_of(p, 0.35) == Shade::GrayBand);   // B past 0.3
  CHECK(shade_of(p, 0.15) == Shade::FirstOnly);  // B below its window
  CHECK(shade_of(p, 0.45) == Shade::None);
}
