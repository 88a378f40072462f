#pragma once
// Extended XYZ (OVITO, ASE): one frame is a line with the bead count, a comment line of
// key=value pairs, then one line per bead. The comment line of a bilayer frame:
//
//   Lattice="L 0 0 0 L 0 0 0 h" Properties=species:S:1:pos:R:3:velo:R:3:radius:R:1:id:I:1 Time=t pbc="T T F"
//
// (periodic in x and y, bounded by the plates in z; h = H + 1, the plate spacing). Numbers
// are written in the shortest form that reads back to the same double, so a file holds
// the state bit for bit.

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "syncseg/edmd/simulation.hpp"

namespace syncseg::tools {

struct XyzCell {
  double box = 60.0;     ///< L (x and y)
  double height = 1.5;   ///< h, the plate spacing (z)
  bool periodic_z = false;
  std::vector<std::string> species;  ///< names by species index
};

/// One frame: beads in the given order (callers sort by id). `extra` key=value pairs are
/// appended to the comment line (e.g. {"run", "1"}).
std::string xyz_frame(const XyzCell& cell, double time, const std::vector<edmd::Simulation::BeadView>& beads,
                      const std::vector<std::pair<std::string, std::string>>& extra = {});

/// A bead's state as the tools keep it (the fields of Simulation::BeadView).
std::vector<edmd::Simulation::BeadView> beads_by_id(const edmd::Simulation& sim);

}  // namespace syncseg::tools
