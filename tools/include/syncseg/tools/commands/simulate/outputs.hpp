#pragma once
// `syncseg simulate`'s outputs (outputs.cpp), for simulate.cpp.

#include <filesystem>
#include <optional>

#include "syncseg/tools/io/metadata.hpp"
#include "syncseg/tools/io/output.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/run/simulate_run.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

namespace syncseg::tools {

/// Every CSV, XYZ and figure of the run, staged in `batch`: the runs' final states and
/// events, then the observers'. `gnuplot` empty: no figures.
void write_simulate_outputs(const SimulateScene& scene, const SimulateState& state, const SceneObservers& observers,
                            const Metadata& metadata, OutputBatch& batch,
                            const std::optional<std::filesystem::path>& gnuplot);

}  // namespace syncseg::tools
