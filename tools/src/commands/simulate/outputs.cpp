// `syncseg simulate`: its outputs at the end of the runs — the final state and the event
// counts of every run, then each observer's CSVs, XYZ and figures (observers/).

#include "syncseg/tools/commands/simulate/outputs.hpp"

#include <fmt/format.h>

#include "syncseg/tools/io/csv.hpp"
#include "syncseg/tools/io/xyz.hpp"

namespace syncseg::tools {

void write_simulate_outputs(const SimulateScene& scene, const SimulateState& state, const SceneObservers& observers,
                            const Metadata& metadata, OutputBatch& batch,
                            const std::optional<std::filesystem::path>& gnuplot) {
  const OutputContext out{scene, metadata, batch, gnuplot};
  const XyzCell cell = xyz_cell(scene);
  // The final state of every run (bit for bit: shortest round-trip numbers).
  {
    std::string text;
    for (std::size_t r = 0; r < state.completed.size(); ++r) {
      const RunRecord& rec = state.completed[r];
      text += xyz_frame(cell, rec.time, rec.final_state,
                        {{"run", std::to_string(r + 1)}, {"seed", std::to_string(rec.seed)}});
    }
    out.write_text("final.xyz", text);
  }

  // Events of every run.
  {
    CsvWriter csv(out.batch.stage("events.csv"),
                  out.with_columns("run (1-based), seed, t_end; events by type: pair (bead-bead collisions), "
                                   "bottom, top (plate impacts), cell (cell crossings), liftoff, recheck (riding "
                                   "horizons), stale (invalidated predictions); tc_pair, tc_plate: collisions "
                                   "made elastic by the TC model; ride_starts; held_pair: pair collisions with a "
                                   "bead riding a plate; contact_failures (should be 0)"),
                  {"run", "seed", "t_end", "events", "collisions", "pair", "bottom", "top", "cell", "liftoff",
                   "recheck", "stale", "tc_pair", "tc_plate", "ride_starts", "held_pair", "contact_failures"});
    for (std::size_t r = 0; r < state.completed.size(); ++r) {
      const auto& rec = state.completed[r];
      const auto& c = rec.counters;
      csv.row(r + 1, rec.seed, rec.time, c.events(), c.collisions(), c.pair, c.bottom, c.top, c.cell, c.liftoff,
              c.recheck, c.stale, c.tc_pair, c.tc_plate, c.ride_starts, c.held_pair, c.contact_failures);
    }
    csv.close();
  }

  observers.write_outputs(out);
}

}  // namespace syncseg::tools
