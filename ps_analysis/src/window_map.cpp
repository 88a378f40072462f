#include "syncseg/ps_analysis/window_map.hpp"

#include <algorithm>

namespace syncseg::ps {

const char* to_string(MapAxis a) noexcept {
  switch (a) {
    case MapAxis::Frequency: return "frequency";
    case MapAxis::Room: return "H";
    case MapAxis::Gravity: return "gravity";
    case MapAxis::Restitution: return "restitution";
  }
  return "?";
}

const char* to_string(Region r) noexcept {
  switch (r) {
    case Region::AllPS: return "all species in PS";
    case Region::FirstOnly: return "only the first species in PS";
    case Region::OtherOnly: return "only other species in PS";
    case Region::None: return "no species in PS";
  }
  return "?";
}

namespace {
bool inside(const SpeciesWindow& w, double gamma) {
  return std::any_of(w.unique.begin(), w.unique.end(),
                     [&](const GammaInterval& u) { return gamma > u.low.gamma && gamma < u.high.gamma; });
}
}  // namespace

Region classify(const WindowMapPoint& point, double gamma) {
  if (point.species.empty()) return Region::None;
  const bool first = inside(point.species.front(), gamma);
  bool all = first, any_other = false;
  for (std::size_t i = 1; i < point.species.size(); ++i) {
    const bool in = inside(point.species[i], gamma);
    all = all && in;
    any_other = any_other || in;
  }
  if (all) return Region::AllPS;
  if (first) return Region::FirstOnly;
  return any_other ? Region::OtherOnly : Region::None;
}

WindowMap window_map(const OrbitParams& base, const std::vector<SpeciesSpec>& species, MapAxis axis,
                     const std::vector<double>& values, const WindowOptions& options,
                     const std::function<void(double)>& progress) {
  if (species.empty()) throw core::ParameterError("species.count", 0.0, ">= 1");
  options.validate();
  WindowMap map;
  map.axis = axis;
  const double total = double(values.size() * species.size());
  double done = 0.0;
  for (const double x : values) {
    WindowMapPoint point;
    point.axis_value = x;
    point.params = base;
    switch (axis) {
      case MapAxis::Frequency: point.params.frequency = x; break;
      case MapAxis::Room: point.params.room = x; break;
      case MapAxis::Gravity: point.params.gravity = x; break;
      case MapAxis::Restitution: point.params.restitution = x; break;
    }
    for (const auto& s : species) {
      OrbitParams p = point.params;
      if (axis != MapAxis::Restitution) p.restitution = s.restitution;
      const WindowReport r = find_windows(p, options);
      SpeciesWindow w;
      w.species = s;
      w.species.restitution = p.restitution;
      w.stable = r.stable;
      w.unique = r.unique;
      w.closed = closed_form_window(p.restitution, p.room);
      w.max_error = r.max_error;
      map.max_error = std::max(map.max_error, r.max_error);
      point.species.push_back(std::move(w));
      done += 1.0;
      if (progress) progress(done / total);
    }
    map.points.push_back(std::move(point));
  }
  return map;
}

}  // namespace syncseg::ps
