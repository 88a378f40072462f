#pragma once
// The window boundaries continued over one axis (f by default; H, g or ε too), for each
// species: the predicted regions of the paper's Fig. 7 — both species in PS, only the
// first in PS, neither — with the closed forms beside the exact windows.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "syncseg/ps_analysis/closed_forms.hpp"
#include "syncseg/ps_analysis/windows.hpp"

namespace syncseg::ps {

/// Restitution sets every species' ε to the axis value: a map over ε is for one species.
enum class MapAxis : std::uint8_t { Frequency, Room, Gravity, Restitution };
const char* to_string(MapAxis a) noexcept;

struct SpeciesSpec {
  std::string name = "A";
  double restitution = 0.5;
};

struct SpeciesWindow {
  SpeciesSpec species;
  std::optional<GammaInterval> stable;
  std::vector<GammaInterval> unique;
  ClosedFormWindow closed;
  double max_error = 0.0;
};

struct WindowMapPoint {
  double axis_value = 0.0;
  OrbitParams params;  ///< restitution is per species; the rest is this point's
  std::vector<SpeciesWindow> species;
};

enum class Region : std::uint8_t { AllPS, FirstOnly, OtherOnly, None };
const char* to_string(Region r) noexcept;

/// Which species are in PS (unique period-1 level) at Γ for one map point.
Region classify(const WindowMapPoint& point, double gamma);

struct WindowMap {
  MapAxis axis = MapAxis::Frequency;
  std::vector<WindowMapPoint> points;
  double max_error = 0.0;
};

/// One window search per species per axis value. `progress` (may be empty) is called
/// with the fraction done after each search; an exception it throws abandons the map and
/// propagates (a caller's way to stop a long map, e.g. on a signal).
WindowMap window_map(const OrbitParams& base, const std::vector<SpeciesSpec>& species, MapAxis axis,
                     const std::vector<double>& values, const WindowOptions& options = {},
                     const std::function<void(double)>& progress = {});

}  // namespace syncseg::ps
