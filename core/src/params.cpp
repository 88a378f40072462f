#include "syncseg/core/params.hpp"

#include <cmath>
#include <sstream>

#include "syncseg/core/constants.hpp"

namespace syncseg::core {
namespace {

std::string describe(const std::string& name, double value, const std::string& allowed) {
  std::ostringstream out;
  out.precision(17);
  out << name << " = " << value << " is out of range: allowed " << allowed;
  return out.str();
}

std::string number(double x) {
  std::ostringstream out;
  out.precision(17);
  out << x;
  return out.str();
}

}  // namespace

ParameterError::ParameterError(std::string name, double value, std::string allowed)
    : std::invalid_argument(describe(name, value, allowed)),
      name_(std::move(name)),
      value_(value),
      allowed_(std::move(allowed)) {}

void require_finite(const std::string& name, double value) {
  if (!std::isfinite(value)) throw ParameterError(name, value, "a finite number");
}

void require_positive(const std::string& name, double value) {
  if (!std::isfinite(value) || !(value > 0.0)) throw ParameterError(name, value, "> 0 (finite)");
}

void require_non_negative(const std::string& name, double value) {
  if (!std::isfinite(value) || !(value >= 0.0)) throw ParameterError(name, value, ">= 0 (finite)");
}

void require_in_closed(const std::string& name, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi)
    throw ParameterError(name, value, "[" + number(lo) + ", " + number(hi) + "]");
}

void require_in_half_open(const std::string& name, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value >= hi)
    throw ParameterError(name, value, "[" + number(lo) + ", " + number(hi) + ")");
}

void require_resolved_gap(double amplitude, double room) {
  if (amplitude > kMaxAmplitudeOverRoom * room)
    throw ParameterError("drive.amplitude", amplitude,
                         "<= 2^32 x gap.H = " + number(kMaxAmplitudeOverRoom * room) +
                             " (beyond, double precision cannot resolve a bead's place in the gap)");
}

void require_resolved_fall(double frequency, double room, double gravity) {
  if (!(gravity > 0.0)) return;
  const double fall = std::sqrt(2.0 * room / gravity);
  const double periods = frequency * fall;
  // Blamed on the factor out of its usual scale: a plate frequency below 1 (the paper's is
  // 50), a gap above 1 (a single layer's is below), else the other.
  if (periods < 1.0 / kMaxFallPeriods) {
    const std::string why = " (below, the fall across the gap is shorter than double precision resolves in one period)";
    if (frequency < 1.0)
      throw ParameterError("drive.frequency", frequency,
                           ">= 2^-32 / sqrt(2 gap.H / g) = " + number(1.0 / (kMaxFallPeriods * fall)) + why);
    throw ParameterError("gap.H", room,
                         ">= (g / 2) (2^-32 / f)^2 = " + number(0.5 * gravity * std::pow(1.0 / (kMaxFallPeriods * frequency), 2)) + why);
  }
  if (!(periods <= kMaxFallPeriods)) {
    const std::string why = " (beyond, the fall across the gap spans more plate periods than double precision resolves the phase of)";
    if (room > 1.0)
      throw ParameterError("gap.H", room,
                           "<= (g / 2) (2^32 / f)^2 = " + number(0.5 * gravity * std::pow(kMaxFallPeriods / frequency, 2)) + why);
    throw ParameterError("gravity", gravity,
                         ">= 2 gap.H (f / 2^32)^2 = " + number(2.0 * room * std::pow(frequency / kMaxFallPeriods, 2)) + why);
  }
}

void Drive::validate() const {
  require_non_negative("drive.amplitude", amplitude);
  require_positive("drive.frequency", frequency);
  // A subnormal frequency has an infinite period: every time in periods would collapse to 0.
  if (!std::isfinite(period()))
    throw ParameterError("drive.frequency", frequency, "> 0 with a finite period 1/f");
  // ω² Γ must stay finite too, or every kinematic quantity overflows.
  if (!std::isfinite(peak_acceleration()))
    throw ParameterError("drive.frequency", frequency, "small enough that amplitude*omega^2 is finite");
}

double BeadPlateParams::gravity_ratio() const noexcept {
  const double a = drive.peak_acceleration();
  if (a == 0.0) return gravity == 0.0 ? 0.0 : kInf;
  return gravity / a;
}

void BeadPlateParams::validate() const {
  drive.validate();
  require_positive("gap.H", room);
  require_resolved_gap(drive.amplitude, room);
  require_non_negative("gravity", gravity);
  require_resolved_fall(drive.frequency, room, gravity);
  require_in_closed("restitution", restitution, 0.0, 1.0);
}

std::size_t RestitutionTable::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < species.size(); ++i)
    if (species[i] == name) return i;
  std::string known;
  for (const auto& s : species) known += (known.empty() ? "" : ", ") + s;
  throw std::out_of_range("unknown species '" + name + "': known species are " + known);
}

void RestitutionTable::validate() const {
  const std::size_t n = species.size();
  if (n == 0) throw ParameterError("species.count", 0.0, ">= 1 species");
  if (plate.size() != n) throw ParameterError("restitution.plate.count", double(plate.size()), "one per species (" + std::to_string(n) + ")");
  if (pair.size() != n) throw ParameterError("restitution.pair.rows", double(pair.size()), "one per species (" + std::to_string(n) + ")");
  // Every row's length first: the symmetry check below reads pair[j][i] for j > i.
  for (std::size_t i = 0; i < n; ++i)
    if (pair[i].size() != n)
      throw ParameterError("restitution.pair." + species[i] + ".count", double(pair[i].size()),
                           "one per species (" + std::to_string(n) + ")");
  for (std::size_t i = 0; i < n; ++i) {
    require_in_closed("species." + species[i] + ".restitution", plate[i], 0.0, 1.0);
    for (std::size_t j = 0; j < n; ++j) {
      const std::string key = "restitution.pair." + species[i] + species[j];
      require_in_closed(key, pair[i][j], 0.0, 1.0);
      if (pair[i][j] != pair[j][i])
        throw ParameterError(key, pair[i][j], "equal to restitution.pair." + species[j] + species[i] + " (symmetric)");
    }
  }
}

}  // namespace syncseg::core
