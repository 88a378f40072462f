#include "syncseg/tools/scene/bounce_scene.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/scene/output_location.hpp"

namespace syncseg::tools {
namespace {

KeySpec number_key(std::string name, double fallback, Range range, std::string unit, std::string help,
                   bool checked_by_core = false) {
  return {std::move(name), ValueKind::Number, fallback, std::move(range), std::move(unit), std::move(help),
          checked_by_core};
}

KeySpec integer_key(std::string name, std::int64_t fallback, Range range, std::string unit, std::string help) {
  return {std::move(name), ValueKind::Integer, fallback, std::move(range), std::move(unit), std::move(help), false};
}

KeySpec string_key(std::string name, std::string fallback, Range range, std::string help) {
  return {std::move(name), ValueKind::String, std::move(fallback), std::move(range), "", std::move(help), false};
}

KeySpec boolean_key(std::string name, bool fallback, std::string help) {
  return {std::move(name), ValueKind::Boolean, fallback, Range::any(), "", std::move(help), false};
}

// Bounds that keep a run finite rather than encode physics.
constexpr double kMaxPeriods = 1e9;
constexpr double kMaxBeads = 1e5;
constexpr double kMaxSamplesPerPeriod = 1e5;

TableSpec make_schema() {
  const core::BeadPlateParams physics;  // defaults are core's: the paper's parameters
  const core::BounceOptions engine;
  const std::string speed_unit = "bead diameters per time unit";

  TableSpec drive{"drive", "the plates' sinusoidal drive, displacement Gamma sin(2 pi f t)", {}, {}, nullptr, {}, false};
  drive.keys = {
      number_key("amplitude", physics.drive.amplitude, Range::at_least(0), "bead diameters", "Gamma", true),
      number_key("frequency", physics.drive.frequency, Range::greater_than(0), "1/time unit", "f", true),
  };
  TableSpec gap{"gap", "the space between the plates", {}, {}, nullptr, {}, false};
  gap.keys = {number_key("H", physics.room, Range::greater_than(0), "bead diameters",
                         "H = h - 1: the travel of a bead centre (plate spacing minus a diameter)", true)};

  auto species_entry = std::make_shared<TableSpec>();
  species_entry->help = "one species of beads, named by the table (e.g. [species.A])";
  species_entry->keys = {
      number_key("restitution", physics.restitution, Range::between(0, 1), "",
                 "bead-plate restitution coefficient epsilon (paper: A 0.5, B 0.8)", true),
      integer_key("beads", 8, Range::between(1, kMaxBeads), "", "K: number of independent beads of this species"),
  };
  TableSpec species{"species", "the bead species", {}, {}, species_entry, {"A"}, false};

  TableSpec initial{"initial", "seeded initial conditions at t = 0", {}, {}, nullptr, {}, false};
  initial.keys = {
      integer_key("seed", 1, Range::at_least(0), "", "seed of the std::mt19937_64 stream (z, v per bead)"),
      // 1e6 is 3e4 times the paper's plate speed; far beyond it a flight across the gap
      // is shorter than the clock resolves and the run stops at its first instant.
      number_key("speed", 30.0, Range::between(0, 1e6), speed_unit,
                 "initial velocities uniform in [-speed, speed]; heights uniform across the gap (0, H)"),
  };
  TableSpec run{"run", "the time window", {}, {}, nullptr, {}, false};
  run.keys = {
      integer_key("transient", 0, Range::between(0, kMaxPeriods), "periods", "simulated first and not recorded"),
      integer_key("periods", 40, Range::between(1, kMaxPeriods), "periods", "then simulated and recorded"),
  };

  TableSpec altitude{"altitude", "z(t) of every bead as CSV (t, bead, species, z)", {}, {}, nullptr, {}, true};
  altitude.keys = {integer_key("samples_per_period", 50, Range::between(1, kMaxSamplesPerPeriod), "",
                               "samples at t = k T / n over the window, both ends included")};
  TableSpec impacts{"impacts", "every event as CSV (t, phase, plate, kind, v_before, v_after, bead, species)",
                    {}, {}, nullptr, {}, true};
  TableSpec phase_spread{"phase_spread",
                         "per period and species, the circular spread of bottom-impact phases as CSV",
                         {}, {}, nullptr, {}, true};
  TableSpec figure{"figure", "a PNG of the altitudes and both plates, through gnuplot", {}, {}, nullptr, {}, true};
  figure.keys = {
      string_key("style", "beads", Range::one_of({"beads", "species"}),
                 "beads: a colour per bead (Fig. 1); species: a colour per species (Fig. 2)"),
      integer_key("samples_per_period", 100, Range::between(1, 10000), "", "plotted points per period and bead"),
      integer_key("width", 1200, Range::between(200, 10000), "pixels", "image width"),
      integer_key("height", 700, Range::between(150, 10000), "pixels", "image height"),
      boolean_key("keep_script", false, "also keep the gnuplot script <name>.gp (data inline)"),
      string_key("title", "", Range::any(), "plot title; \"\" for one made from the parameters"),
  };
  TableSpec observe{"observe", "what to record: each table present is one observable", {}, {}, nullptr, {}, false};
  observe.tables = {altitude, impacts, phase_spread, figure};

  TableSpec output{"output", "where to write", {}, {}, nullptr, {}, false};
  output.keys = {string_key("dir", "", Range::any(), "output directory, created; \"\" for out/<name>")};

  TableSpec contact{"contact", "first-contact solver options (core::ContactOptions)", {}, {}, nullptr, {}, false};
  contact.keys = {
      number_key("time_tolerance", engine.contact.time_tolerance, Range::between(1e-17, 1e-2), "periods",
                 "width of the final bracket on each contact time", true),
      integer_key("max_pieces", engine.contact.max_pieces, Range::between(1, 1e9), "",
                  "guard on monotone pieces per solve"),
      integer_key("max_root_iterations", engine.contact.max_root_iterations, Range::between(8, 1e6), "",
                  "guard on TOMS748 iterations per root"),
  };
  TableSpec chatter{"chatter", "chattering options (core::ChatterOptions)", {}, {}, nullptr, {}, false};
  chatter.keys = {number_key("accumulation_window", engine.chatter.accumulation_window, Range::between(0, 1e-3),
                             "periods", "an impact sequence shorter than this is summed in closed form", true)};

  TableSpec root;
  root.keys = {
      string_key("name", "", Range::any(), "scene name: default output dir out/<name>, figure <name>.png; \"\" for the file name"),
      string_key("description", "", Range::any(), "free text, copied to output headers"),
      number_key("gravity", physics.gravity, Range::at_least(0), "bead diameters per time unit^2",
                 "g (980: time unit = s for 1 cm beads)", true),
  };
  root.tables = {drive, gap, species, initial, run, observe, output, contact, chatter};
  return root;
}

}  // namespace

const TableSpec& bounce_scene_schema() {
  static const TableSpec schema = make_schema();
  return schema;
}

core::EnsembleSpec read_bounce_ensemble(const SceneDocument& doc) {
  core::EnsembleSpec e;
  e.plates.drive.amplitude = doc.number("drive.amplitude");
  e.plates.drive.frequency = doc.number("drive.frequency");
  e.plates.room = doc.number("gap.H");
  e.plates.gravity = doc.number("gravity");
  for (const auto& name : doc.entries("species")) {
    const std::string prefix = "species." + name;
    e.species.push_back({name, doc.number(prefix + ".restitution"), doc.integer(prefix + ".beads")});
  }
  e.seed = std::uint64_t(doc.integer("initial.seed"));
  e.initial_speed = doc.number("initial.speed");
  e.transient_periods = doc.integer("run.transient");
  e.recorded_periods = doc.integer("run.periods");
  e.engine.contact.time_tolerance = doc.number("contact.time_tolerance");
  e.engine.contact.max_pieces = int(doc.integer("contact.max_pieces"));
  e.engine.contact.max_root_iterations = int(doc.integer("contact.max_root_iterations"));
  e.engine.chatter.accumulation_window = doc.number("chatter.accumulation_window");

  // Core is the single judge of physics parameters; its errors name the key ("drive.frequency",
  // "gap.H", "restitution"), mapped here to where the scene set it.
  doc.validate_with([&] { e.plates.validate(); });
  doc.validate_with([&] { e.engine.validate(); });
  for (std::size_t s = 0; s < e.species.size(); ++s)
    doc.validate_with([&] { e.params_of(s).validate(); },
                      {{"restitution", "species." + e.species[s].name + ".restitution"}});
  doc.validate_with([&] { e.validate(); });
  if (double(e.bead_count()) > kMaxBeads)
    doc.fail("species", fmt::format("{} beads in all is out of range: allowed at most {}", e.bead_count(),
                                    format_number(kMaxBeads)));
  return e;
}

BounceScene read_bounce_scene(const SceneDocument& doc) {
  BounceScene scene;
  scene.file = doc.file();
  scene.name = scene_name(doc, "bounce");
  scene.description = doc.string("description");
  scene.ensemble = read_bounce_ensemble(doc);

  if (doc.has("observe.altitude")) scene.altitude = AltitudeRequest{doc.integer("observe.altitude.samples_per_period")};
  scene.impacts = doc.has("observe.impacts");
  scene.phase_spread = doc.has("observe.phase_spread");
  if (doc.has("observe.figure")) {
    FigureRequest f;
    f.style = doc.string("observe.figure.style") == "species" ? FigureStyle::Species : FigureStyle::Beads;
    f.samples_per_period = doc.integer("observe.figure.samples_per_period");
    f.width = doc.integer("observe.figure.width");
    f.height = doc.integer("observe.figure.height");
    f.keep_script = doc.boolean("observe.figure.keep_script");
    f.title = doc.string("observe.figure.title");
    scene.figure = f;
  }
  scene.output_dir = scene_output_dir(doc, scene.name);
  return scene;
}

Metadata bounce_scene_metadata(const SceneDocument& doc, const BounceScene& scene) {
  Metadata out = doc.effective_values();
  for (auto& m : out) {
    // The two derived defaults, as they were resolved.
    if (m.key == "name") m.value = scene.name;
    if (m.key == "output.dir") m.value = scene.output_dir.string();
  }
  const auto& p = scene.ensemble.plates;
  out.push_back({"derived.omega", format_number(p.drive.omega()), "rad per time unit"});
  out.push_back({"derived.period", format_number(p.drive.period()), "time units"});
  out.push_back({"derived.peak_acceleration_over_g", format_number(1.0 / p.gravity_ratio()), ""});
  return out;
}

}  // namespace syncseg::tools
