#include "syncseg/tools/io/xyz.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "syncseg/tools/cli/text.hpp"

namespace syncseg::tools {

std::string xyz_frame(const XyzCell& cell, double time, const std::vector<edmd::Simulation::BeadView>& beads,
                      const std::vector<std::pair<std::string, std::string>>& extra) {
  std::string out;
  out.reserve(beads.size() * 120 + 256);
  out += std::to_string(beads.size());
  out += '\n';
  const std::string L = format_number(cell.box), h = format_number(cell.height);
  out += fmt::format("Lattice=\"{0} 0 0 0 {0} 0 0 0 {1}\" Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1:id:I:1 "
                     "Time={2} pbc=\"T T {3}\"",
                     L, h, format_number(time), cell.periodic_z ? "T" : "F");
  for (const auto& [key, value] : extra) out += fmt::format(" {}={}", key, value);
  out += '\n';
  for (const auto& b : beads) {
    const std::string& name = b.species < cell.species.size() ? cell.species[b.species] : std::string("X");
    fmt::format_to(std::back_inserter(out), "{} {} {} {} {} {} {} 0.5 {}\n", name, b.x, b.y, b.z, b.vx, b.vy, b.vz,
                   b.id);
  }
  return out;
}

std::vector<edmd::Simulation::BeadView> beads_by_id(const edmd::Simulation& sim) {
  std::vector<edmd::Simulation::BeadView> out;
  out.reserve(sim.size());
  for (std::uint32_t i = 0; i < sim.size(); ++i) out.push_back(sim.bead(i));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  return out;
}

}  // namespace syncseg::tools
