#include "syncseg/edmd/params.hpp"

#include <cmath>
#include <numeric>
#include <string>

#include "syncseg/core/constants.hpp"
#include "syncseg/edmd/serialize.hpp"

namespace syncseg::edmd {
namespace {

// The fields' bytes as checkpoints have always hashed them: the restitution table as its
// size, then per species its name, plate ε and row of pair ε; the counts without a size
// (there is one per species, and validate() says so).
struct FingerprintEncoder {
  BinaryWriter& out;
  void operator()(const char*, const core::RestitutionTable& table) {
    out.put(std::uint64_t(table.size()));
    for (std::size_t a = 0; a < table.size(); ++a) {
      out.put_string(table.species[a]);
      out.put(table.plate[a]);
      for (const double e : table.pair[a]) out.put(e);
    }
  }
  void operator()(const char*, const std::vector<std::int64_t>& counts) {
    for (const std::int64_t c : counts) out.put(c);
  }
  template <class T>
  void operator()(const char*, const T& value) {
    out.put(value);
  }
};

}  // namespace

const char* to_string(Geometry g) noexcept {
  return g == Geometry::Bilayer ? "bilayer" : "periodic cube";
}

std::int64_t SystemParams::total() const noexcept {
  return std::accumulate(counts.begin(), counts.end(), std::int64_t{0});
}

void SystemParams::validate() const {
  restitution.validate();
  if (counts.size() != restitution.size())
    throw core::ParameterError("counts.size", double(counts.size()),
                               "one count per species (" + std::to_string(restitution.size()) + ")");
  for (std::size_t s = 0; s < counts.size(); ++s)
    if (counts[s] < 0) throw core::ParameterError("species." + restitution.species[s] + ".count", double(counts[s]), ">= 0");
  const std::int64_t n = total();
  if (n < 1 || n > (std::int64_t{1} << 31))
    throw core::ParameterError("beads", double(n), "[1, 2^31]");
  core::require_positive("box", box);
  core::require_non_negative("gravity", gravity);
  core::require_non_negative("tc", tc);
  core::require_non_negative("roughness", roughness);
  core::require_non_negative("initial_speed", initial_speed);
  if (geometry == Geometry::Bilayer) {
    drive.validate();
    core::require_positive("gap.H", room);
    core::require_resolved_gap(drive.amplitude, room);
    core::require_resolved_fall(drive.frequency, room, gravity);
    // Two beads between the plates can be at most H apart vertically; H < 1 keeps the
    // layer single (no bead passes over another), which the 2D cell grid relies on.
    if (!(room < 1.0)) throw core::ParameterError("gap.H", room, "(0, 1): a single layer (h < 2 diameters)");
    if (!(box >= kMinBox)) throw core::ParameterError("box", box, kMinBoxReason);
    if (std::floor(box) * std::floor(box) > kMaxCells)
      throw core::ParameterError("box", box, "< 16385 (the x-y cell grid of floor(L)^2 cells holds at most 2^28)");
    const double capacity = std::floor(box) * std::floor(box);
    if (double(n) > capacity)
      throw core::ParameterError("beads", double(n), "<= " + std::to_string(std::int64_t(capacity)) +
                                 " (floor(L)^2 for a box of " + std::to_string(box) + ")");
  } else {
    if (gravity != 0.0) throw core::ParameterError("gravity", gravity, "0 in the periodic cube");
    if (!(box >= kMinBox)) throw core::ParameterError("box", box, kMinBoxReason);
    if (std::pow(std::floor(box), 3) > kMaxCells)
      throw core::ParameterError("box", box, "< 646 (the cell grid of floor(L)^3 cells holds at most 2^28)");
    const double capacity = std::pow(std::floor(box), 3);
    if (double(n) > capacity)
      throw core::ParameterError("beads", double(n), "<= floor(L)^3 = " + std::to_string(std::int64_t(capacity)));
  }
}

std::uint64_t fingerprint(const SystemParams& p) {
  BinaryWriter bytes;
  visit_fields(p, FingerprintEncoder{bytes});
  return fnv1a(bytes.bytes());
}

std::string field_names() {
  std::string names;
  const SystemParams any;
  visit_fields(any, [&](const char* name, const auto&) { names += (names.empty() ? "" : ", ") + std::string(name); });
  return names;
}

SystemParams paper_bilayer() { return SystemParams{}; }

core::BeadPlateParams bead_plate_params(const SystemParams& p, std::size_t species) {
  core::BeadPlateParams bp;
  bp.drive = p.drive;
  bp.room = p.room;
  bp.gravity = p.gravity;
  bp.restitution = p.restitution.plate.at(species);
  return bp;
}

SystemParams elastic_cube(std::int64_t n, double packing_fraction, std::uint64_t seed) {
  core::require_in_closed("packing_fraction", packing_fraction, 1e-6, 0.45);
  SystemParams p;
  p.geometry = Geometry::PeriodicCube;
  p.gravity = 0.0;
  p.restitution.species = {"A"};
  p.restitution.plate = {1.0};
  p.restitution.pair = {{1.0}};
  p.counts = {n};
  p.tc = 0.0;
  p.seed = seed;
  p.initial_speed = 1.0;
  // n π/6 = φ L³
  p.box = std::cbrt(double(n) * core::kPi / (6.0 * packing_fraction));
  return p;
}

}  // namespace syncseg::edmd
