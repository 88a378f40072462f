#pragma once
// Parameters of a many-bead run: the bilayer between vibrated plates (the paper's
// system) or plain hard spheres in a periodic cube (the reference benchmark state).
// Units as in core: bead diameter 1, mass 1, g = 980 in the time unit.

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "syncseg/core/params.hpp"

namespace syncseg::edmd {

enum class Geometry : std::uint8_t {
  Bilayer,       ///< x, y periodic (L × L); plates at Γ sin ωt and h + Γ sin ωt; gravity along -z
  PeriodicCube   ///< x, y, z periodic (L³); no plates; gravity must be 0
};

const char* to_string(Geometry g) noexcept;

/// The smallest box: four cells (of side >= 1) across. With three, every cell neighbours
/// every other, so a cell crossing brings no new cell to scan, and a pair that meets through
/// the periodic image it was not predicted with is missed (beads then overlap).
inline constexpr double kMinBox = 4.0;
inline constexpr const char* kMinBoxReason = ">= 4 (four cells across)";
/// The largest cell grid: floor(L)^2 cells for the bilayer, floor(L)^3 for the cube, of 17
/// bytes each (four bead slots and a count). 2^28 cells take 4.6 GB; beyond, the grid would
/// not fit this kind of machine, and at 2^64 its size does not even fit a size_t.
inline constexpr double kMaxCells = 268435456.0;  // 2^28

struct SystemParams {
  Geometry geometry = Geometry::Bilayer;
  core::Drive drive;                     ///< Γ = 0.1, f = 50 (bilayer only)
  double room = 0.5;                     ///< H = h - 1 (bilayer only); > 0
  double gravity = 980.0;                ///< g >= 0 (0 in the cube)
  double box = 60.0;                     ///< L >= kMinBox
  core::RestitutionTable restitution;    ///< species names, plate ε per species, pair ε per pair
  std::vector<std::int64_t> counts{1568, 1568};  ///< beads per species (paper: 3136, half A, half B)
  /// TC model (Luding & McNamara 1998): a collision within tc of either bead's previous
  /// collision is elastic (ε -> 1), which stops inelastic collapse. Applies to bead-bead
  /// and bead-plate impacts alike. Default: 1e-5 time units = T/2000 at f = 50, far below
  /// the flight time between plates (~T/2) and above the collapse time scale.
  double tc = 1e-5;
  /// Roughness: standard deviation of a Gaussian kick to the tangential relative velocity
  /// at each bead-bead collision (0 = smooth beads, the default).
  double roughness = 0.0;
  std::uint64_t seed = 1;                ///< initial placement, velocities and kicks
  double initial_speed = 30.0;           ///< initial velocity components uniform in ± this

  std::int64_t total() const noexcept;
  double period() const noexcept { return drive.period(); }
  void validate() const;
};

/// Every field of SystemParams, listed once with its name: `visit(name, field)` for each,
/// in a fixed order (the fingerprint's, so not to be reordered). Params is SystemParams,
/// const or not. Drive's fields are listed one by one; the restitution table and the
/// counts are one field each. A field added to SystemParams or core::Drive must be added
/// here: tests/edmd/params_test.cpp counts their fields and fails until it is.
template <class Params, class Visitor>
  requires std::is_same_v<std::remove_const_t<Params>, SystemParams>
void visit_fields(Params& p, Visitor&& visit) {
  visit("geometry", p.geometry);
  visit("drive.amplitude", p.drive.amplitude);
  visit("drive.frequency", p.drive.frequency);
  visit("room", p.room);
  visit("gravity", p.gravity);
  visit("box", p.box);
  visit("restitution", p.restitution);
  visit("counts", p.counts);
  visit("tc", p.tc);
  visit("roughness", p.roughness);
  visit("seed", p.seed);
  visit("initial_speed", p.initial_speed);
}

/// 64-bit FNV-1a of every field visit_fields lists (values by their bytes, names by their
/// size and characters): a checkpoint keeps it, so that one written for other parameters
/// (another Γ, ε, box or seed with the same bead count) is refused rather than resumed
/// under the wrong physics. Stable across versions: checkpoints already written keep loading.
std::uint64_t fingerprint(const SystemParams& p);

/// The names visit_fields lists, comma-separated: what a refused fingerprint may differ in.
std::string field_names();

/// The one-bead problem (core's parameters) of species `species` in the bilayer `p`: its
/// drive, room and gravity, and that species' plate restitution.
core::BeadPlateParams bead_plate_params(const SystemParams& p, std::size_t species = 0);

/// The paper's bilayer: 3136 beads, half A (ε 0.5), half B (ε 0.8), L = 60, h = 1.5,
/// Γ = 0.1, f = 50, ε_AA = 0.5, ε_BB = 0.8, ε_AB = 0.7.
SystemParams paper_bilayer();

/// Elastic hard spheres at packing fraction φ in a periodic cube of n beads.
SystemParams elastic_cube(std::int64_t n, double packing_fraction, std::uint64_t seed = 1);

}  // namespace syncseg::edmd
