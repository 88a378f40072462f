#pragma once
// The segregation binding's part that phase-diagram uses: its [verdict] table (the
// segregation keys of a verdict taken once, at each run's end) and the options read from it.

#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/tools/scene/schema.hpp"
#include "syncseg/tools/scene/scene_document.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

namespace syncseg::tools {

/// phase-diagram's [verdict] table (tile, relabellings, threshold, seed).
TableSpec verdict_table();

/// The segregation options of a checked phase-diagram document's [verdict], for `scene`
/// (read with SceneFlavour::PhaseDiagram): one sample, at run.t_end, and no mobility
/// windows. Errors are InputError at the key, as [observe.segregation]'s.
edmd::SegregationOptions read_verdict(const SceneDocument& doc, const SimulateScene& scene);

}  // namespace syncseg::tools
