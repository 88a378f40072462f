#pragma once
// What `syncseg simulate` carries through its runs (and its checkpoints) besides its
// observers: the record of every finished run, and the bookkeeping of the current one.

#include <cstdint>
#include <vector>

#include "syncseg/edmd/simulation.hpp"

namespace syncseg::tools {

struct RunRecord {
  std::uint64_t seed = 0;
  double time = 0.0;  ///< final time
  edmd::Counters counters;
  std::vector<edmd::Simulation::BeadView> final_state;  ///< sorted by id
};

/// The bookkeeping of the runs (the observers are the scene's: observers/observers.hpp).
struct SimulateState {
  std::vector<RunRecord> completed;
  std::uint32_t run = 0;               ///< the current run (0-based)
  std::uint64_t next_checkpoint = 1;   ///< the current run's next checkpoint is at this x interval
  std::uint64_t next_check = 1;        ///< its next invariant check, likewise
  std::int64_t checks_passed = 0;
  double max_overlap = 0.0, max_penetration = 0.0;
  double wall_before = 0.0;            ///< wall seconds spent before this process (resumed runs)
};

}  // namespace syncseg::tools
