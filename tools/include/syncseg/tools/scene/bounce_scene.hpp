#pragma once
// The scene of `syncseg bounce`: the schema of its TOML file and the typed scene it reads.
// `syncseg bounce --scene-keys` prints the schema; data/scenes/fig1.toml is an example.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "syncseg/core/ensemble.hpp"
#include "syncseg/tools/io/metadata.hpp"
#include "syncseg/tools/scene/scene_document.hpp"

namespace syncseg::tools {

enum class FigureStyle : std::uint8_t {
  Beads,   ///< one colour per bead (Fig. 1: beads merging into one n = 1 trajectory)
  Species  ///< one colour per species (Fig. 2: the A and B orbits, out of phase)
};

struct AltitudeRequest {
  std::int64_t samples_per_period = 50;
};

struct FigureRequest {
  FigureStyle style = FigureStyle::Beads;
  std::int64_t samples_per_period = 100;
  std::int64_t width = 1200, height = 700;  ///< pixels
  bool keep_script = false;                 ///< also keep the gnuplot script (<name>.gp)
  std::string title;                        ///< "" for one made from the parameters
};

struct BounceScene {
  std::string name;  ///< names the default output directory and the figure
  std::string description;
  std::filesystem::path file;  ///< empty when run from flags alone
  core::EnsembleSpec ensemble;
  // Observables: each computed only if the scene asks for it.
  std::optional<AltitudeRequest> altitude;
  bool impacts = false;
  bool phase_spread = false;
  std::optional<FigureRequest> figure;
  std::filesystem::path output_dir;

  bool writes_anything() const noexcept { return altitude || impacts || phase_spread || figure; }
};

/// The declared keys of a bounce scene (types, defaults from core's structs, ranges).
const TableSpec& bounce_scene_schema();

/// Read a checked document (doc.check(bounce_scene_schema()) first). Physics parameters
/// are validated by core's validate(); errors are InputError at the offending key.
BounceScene read_bounce_scene(const SceneDocument& doc);
/// Its physics and run alone (no outputs, so no output folder is checked): what the Python
/// module's bounce() reads its keywords by.
core::EnsembleSpec read_bounce_ensemble(const SceneDocument& doc);

/// Every parameter of the run with its unit, for output headers.
Metadata bounce_scene_metadata(const SceneDocument& doc, const BounceScene& scene);

}  // namespace syncseg::tools
