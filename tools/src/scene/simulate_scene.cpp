#include "syncseg/tools/scene/simulate_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/scene/output_location.hpp"
#include "syncseg/tools/scene/scene_keys.hpp"

namespace syncseg::tools {
namespace {

constexpr double kMaxBeads = 2147483648.0;  // 2^31, edmd's limit
constexpr double kMaxTime = 1e7;
constexpr double kMaxRuns = 1000;
constexpr double kSweepTEnd = 20.0;  // a phase-diagram point: the paper's two Fig. 6 cases are told apart by then

// The paper's plate restitution for its two species; any other name defaults to A's.
double default_restitution(const std::string& species) { return species == "B" ? 0.8 : 0.5; }

// The paper's ε_AB, the default of every pair of different species.
constexpr double kDefaultCrossRestitution = 0.7;

TableSpec output_table() {
  return table_spec("output", "where to write",
                    {string_key("dir", "", Range::any(), "output directory, created; \"\" for out/<name>")});
}

TableSpec make_schema(const std::vector<std::string>& species, SceneFlavour flavour,
                      const std::vector<TableSpec>& observer_tables) {
  const bool sweep = flavour == SceneFlavour::PhaseDiagram;
  const edmd::SystemParams paper = edmd::paper_bilayer();
  const std::string speed_unit = "bead diameters per time unit";

  TableSpec system = table_spec(
      "system", "the bilayer: beads between two plates, periodic in x and y (edmd::SystemParams)",
      {
          integer_key("beads", paper.total(), Range::between(1, kMaxBeads), "",
                      "total beads, shared among the species by species.<name>.fraction (ignored when every "
                      "species sets beads)"),
          number_key("box", paper.box, Range::at_least(edmd::kMinBox), "bead diameters",
                     "L: the periodic x-y box is L x L (at most floor(L)^2 beads; at least four cells across, "
                     "L < 16385: at most 2^28 cells)", true),
          number_key("H", paper.room, Range::open(0, 1), "bead diameters",
                     "H = h - 1: the travel of a bead centre between the plates, < 1 (a single layer)", true),
          number_key("gravity", paper.gravity, Range::at_least(0), "bead diameters per time unit^2",
                     "g (980: time unit = s for 1 cm beads)", true),
          number_key("tc", paper.tc, Range::at_least(0), "time units",
                     "TC model (Luding & McNamara): a collision within tc of a bead's previous one is elastic", true),
          // Bounded as initial_speed is, and checked here (core checks only >= 0): kicks of 1e300
          // made the collisions' times collapse, and the run never advanced.
          number_key("roughness", paper.roughness, Range::between(0, 1e6), speed_unit,
                     "standard deviation of a Gaussian tangential kick at each bead-bead collision (0: smooth)"),
          integer_key("seed", std::int64_t(paper.seed), Range::between(0, 9.007199254740992e15), "",
                      "placement, velocities and kicks of the first run; run k (0-based) uses seed + k"),
          // As bounce's initial.speed: beyond 1e6 a flight is shorter than the clock resolves. The
          // schema checks the range (core checks only >= 0: 1e300 was taken, and never advanced).
          number_key("initial_speed", paper.initial_speed, Range::between(0, 1e6), speed_unit,
                     "initial velocity components uniform in [-initial_speed, initial_speed]"),
      });

  TableSpec drive = table_spec("drive", "the plates' sinusoidal drive: bottom at Gamma sin(2 pi f t), top at h + that",
                               {
                                   number_key("amplitude", paper.drive.amplitude, Range::at_least(0), "bead diameters",
                                              "Gamma", true),
                                   number_key("frequency", paper.drive.frequency, Range::greater_than(0), "1/time unit",
                                              "f", true),
                               });

  auto species_entry = std::make_shared<TableSpec>();
  species_entry->help = "one species of beads, named by the table (e.g. [species.A])";
  species_entry->keys = {
      number_key("restitution", 0.5, Range::between(0, 1), "",
                 "bead-plate restitution epsilon; unset: the paper's A 0.5, B 0.8 (0.5 for other names)"),
      number_key("fraction", 0.5, Range::between(0, 1), "",
                 "share of system.beads; unset: an equal share of what the other species leave"),
      integer_key("beads", 0, Range::between(0, kMaxBeads), "",
                  "beads of this species; set it for every species (then system.beads is their sum) or for none"),
  };
  TableSpec species_table = table_spec("species", "the bead species (equal size and mass)", {});
  species_table.entry = species_entry;
  species_table.default_entries = {"A", "B"};

  TableSpec pairs = table_spec("pairs",
                               "bead-bead restitution of each pair of species, keyed by the two names (AB = 0.7; "
                               "AB and BA are the same pair)",
                               {});
  std::set<std::string> declared;
  for (std::size_t i = 0; i < species.size(); ++i)
    for (std::size_t j = i; j < species.size(); ++j) {
      const bool same = i == j;
      const std::string help =
          same ? fmt::format("epsilon_{0}{0}; unset: species.{0}.restitution", species[i])
               : fmt::format("epsilon_{}{} (= {}{}); unset: the paper's epsilon_AB, 0.7", species[i], species[j],
                             species[j], species[i]);
      const double fallback = same ? default_restitution(species[i]) : kDefaultCrossRestitution;
      for (const std::string& key : {species[i] + species[j], species[j] + species[i]}) {
        if (!declared.insert(key).second) continue;
        pairs.keys.push_back(number_key(key, fallback, Range::between(0, 1), "", help));
      }
    }

  TableSpec run = table_spec(
      "run", sweep ? "each run of each point: its length, independent seeds, the sweep's checkpoint, invariant checks"
                   : "the run: its length, independent seeds, checkpoints and invariant checks",
      {
          number_key("t_end", sweep ? kSweepTEnd : 90.0, Range::between(1e-9, kMaxTime), "time units",
                     sweep ? "simulated time of each run, from 0; the verdict is taken at its end"
                           : "simulated time of each run, from 0"),
          integer_key("runs", 1, Range::between(1, kMaxRuns), "",
                      sweep ? "independent runs (seeds system.seed + k) per point"
                            : "independent runs (seeds system.seed + k) for error bars (the paper's Fig. 6: over ten)"),
      });
  if (!sweep)
    run.keys.push_back(number_key("checkpoint_interval", 0.0, Range::at_least(0), "time units",
                                  "a checkpoint every this much simulated time; 0: t_end / 20"));
  for (auto& k : std::vector<KeySpec>{
           boolean_key("checkpoints", true,
                       sweep ? "write the sweep's checkpoint (every finished run; at most every 2 s, and at the end; the results are "
                             "the same either way)"
                             : "write the checkpoints (the run is the same either way)"),
           string_key("checkpoint", "", Range::any(), "checkpoint file; \"\" for <output dir>/checkpoint.bin"),
           sweep ? boolean_key("keep_checkpoint", true,
                               "keep the checkpoint (every finished run) after a successful sweep, for a later "
                               "--resume with more points or runs; false: remove it")
                 : boolean_key("keep_checkpoint", false,
                               "keep the last checkpoint after a successful run (--keep-checkpoint)"),
           number_key("invariant_checks", 0.0, Range::at_least(0), "time units",
                      "check overlaps, plate penetrations and missed events every this much time, and at the end; "
                      "0: t_end / 10"),
           number_key("invariant_tolerance", 1e-9, Range::between(1e-15, 1e-2), "bead diameters",
                      "largest overlap or penetration that passes"),
       })
    run.keys.push_back(std::move(k));

  TableSpec root;
  root.keys = {
      string_key("name", "", Range::any(), "scene name: default output dir out/<name>; \"\" for the file name"),
      string_key("description", "", Range::any(), "free text, copied to output headers"),
  };
  if (sweep) {
    root.tables = {system, species_table, pairs, run};
    for (const auto& t : observer_tables) root.tables.push_back(t);
    root.tables.push_back(table_spec("observe", "what to draw: each table present is one output", {}));
    root.tables.push_back(output_table());
    return root;
  }
  TableSpec observe = table_spec("observe", "what to record: each table present is one observer (none: no per-event cost)", {});
  observe.tables = observer_tables;
  root.tables = {system, drive, species_table, pairs, run, observe, output_table()};
  return root;
}

// Keys that do not shape the run: a checkpoint is resumable whatever they say.
bool shapes_run(const std::string& key) {
  static const std::set<std::string> excluded = {"name", "description", "output.dir", "run.checkpoint",
                                                 "run.checkpoints", "run.keep_checkpoint"};
  if (excluded.count(key)) return false;
  if (key.rfind("observe.", 0) == 0) {
    const std::string leaf = key.substr(key.rfind('.') + 1);
    static const std::set<std::string> looks = {"figure", "width", "height", "keep_script", "title", "columns"};
    if (looks.count(leaf)) return false;
  }
  return true;
}

// Species, their plate restitution and their counts.
void read_species(const SceneDocument& doc, edmd::SystemParams& p) {
  const std::vector<std::string> names = doc.entries("species");
  const std::size_t n = names.size();
  core::RestitutionTable& table = p.restitution;
  table.species = names;
  table.plate.assign(n, 0.0);
  table.pair.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t s = 0; s < n; ++s) {
    const std::string key = "species." + names[s] + ".restitution";
    table.plate[s] = doc.has(key) ? doc.number(key) : default_restitution(names[s]);
  }
  std::size_t with_beads = 0;
  for (const auto& name : names) with_beads += doc.has("species." + name + ".beads") ? 1 : 0;
  p.counts.assign(n, 0);
  if (with_beads > 0) {
    for (std::size_t s = 0; s < n; ++s) {
      const std::string key = "species." + names[s] + ".beads";
      if (!doc.has(key))
        doc.fail("species." + names[s], fmt::format("set species.{}.beads too (another species sets beads), or "
                                                    "use fractions of system.beads for every species", names[s]));
      if (doc.has("species." + names[s] + ".fraction"))
        doc.fail("species." + names[s] + ".fraction",
                 fmt::format("species.{0}.beads and species.{0}.fraction: set one of the two", names[s]));
      p.counts[s] = doc.integer(key);
    }
    const std::int64_t total = p.total();
    if (doc.has("system.beads") && doc.integer("system.beads") != total)
      doc.fail("system.beads", fmt::format("key 'system.beads' = {} is not the sum of species.<name>.beads ({}): "
                                           "leave it out or make them agree", doc.integer("system.beads"), total));
    if (total < 1) doc.fail("species", "every species has 0 beads: allowed at least one bead in all");
  } else {
    const std::int64_t total = doc.integer("system.beads");
    std::vector<double> fraction(n, 0.0);
    double given = 0.0;
    std::size_t unset = 0;
    std::string last_set;
    for (std::size_t s = 0; s < n; ++s) {
      const std::string key = "species." + names[s] + ".fraction";
      if (doc.has(key)) {
        fraction[s] = doc.number(key);
        given += fraction[s];
        last_set = key;
      } else {
        ++unset;
      }
    }
    if (given > 1.0 + 1e-9)
      doc.fail(last_set, fmt::format("the species fractions add up to {} > 1", format_number(given)));
    if (unset == 0 && std::abs(given - 1.0) > 1e-9)
      doc.fail(last_set, fmt::format("the species fractions add up to {}: allowed 1 (or leave one out to take the rest)",
                                     format_number(given)));
    for (std::size_t s = 0; s < n; ++s)
      if (!doc.has("species." + names[s] + ".fraction")) fraction[s] = std::max(0.0, 1.0 - given) / double(unset);
    std::int64_t assigned = 0;
    for (std::size_t s = 0; s + 1 < n; ++s) {
      p.counts[s] = std::min<std::int64_t>(total - assigned, std::llround(fraction[s] * double(total)));
      assigned += p.counts[s];
    }
    p.counts[n - 1] = total - assigned;
  }

}

using PairKeys = std::map<std::string, std::pair<std::size_t, std::size_t>>;  // [pairs] keys → species

// Pair restitution (AB or BA, not both), then the system validated by edmd; returns the
// [pairs] keys with their species.
PairKeys read_pairs(const SceneDocument& doc, SimulateScene& scene) {
  edmd::SystemParams& p = scene.system;
  const std::vector<std::string>& names = p.restitution.species;
  const std::size_t n = names.size();
  core::RestitutionTable& table = p.restitution;
  PairKeys pair_keys;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j)
      for (const std::string& key : {names[i] + names[j], names[j] + names[i]}) {
        const auto [it, inserted] = pair_keys.emplace(key, std::make_pair(i, j));
        if (!inserted && it->second != std::make_pair(i, j))
          doc.fail("species", fmt::format("the species names make the [pairs] key '{}' ambiguous ({}{} and {}{}): "
                                          "rename a species", key, names[it->second.first], names[it->second.second],
                                          names[i], names[j]));
      }
  std::map<std::string, std::string> key_for;  // edmd's parameter names → scene keys
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i; j < n; ++j) {
      const std::string ij = "pairs." + names[i] + names[j], ji = "pairs." + names[j] + names[i];
      double eps = i == j ? table.plate[i] : kDefaultCrossRestitution;
      std::string where = ij;
      if (i != j && doc.has(ij) && doc.has(ji))
        doc.fail(ji, fmt::format("{} and {} are the same pair: set it once", ij, ji));
      if (doc.has(ij)) {
        eps = doc.number(ij);
      } else if (doc.has(ji)) {
        eps = doc.number(ji);
        where = ji;
      }
      table.pair[i][j] = table.pair[j][i] = eps;
      key_for["restitution.pair." + names[i] + names[j]] = where;
      key_for["restitution.pair." + names[j] + names[i]] = where;
    }
  key_for["gap.H"] = "system.H";
  key_for["box"] = "system.box";
  key_for["beads"] = "system.beads";
  key_for["gravity"] = "system.gravity";
  key_for["tc"] = "system.tc";
  key_for["roughness"] = "system.roughness";
  key_for["initial_speed"] = "system.initial_speed";
  for (std::size_t s = 0; s < n; ++s) key_for["species." + names[s] + ".count"] = "species." + names[s] + ".beads";
  doc.validate_with([&] { p.validate(); }, key_for);
  // Below the default, TC may not cover the chains of collisions that resolve a bead pressed
  // on a riding one, and their overlap can grow (README, known limits): say so up front.
  const double safe_tc = edmd::SystemParams{}.tc;  // the default: a 500-scene fuzz all passed at it
  bool inelastic_pairs = false;
  for (const auto& row : table.pair)
    for (const double e : row) inelastic_pairs = inelastic_pairs || e < 1.0;
  if (p.tc < safe_tc && p.total() > 1 && inelastic_pairs)
    scene.notes.push_back(fmt::format("note: {}: system.tc = {} is below {}: inelastic beads pressed on one another "
                                      "may overlap (README, known limits); the invariant checks will say so",
                                      doc.origin("system.tc"), format_number(p.tc), format_number(safe_tc)));

  return pair_keys;
}

// The run: its length, seeds, checkpoints and invariant checks.
void read_run(const SceneDocument& doc, bool sweep, SimulateScene& scene) {
  scene.t_end = doc.number("run.t_end");
  scene.runs = int(doc.integer("run.runs"));
  const double ci = sweep ? 0.0 : doc.number("run.checkpoint_interval");
  scene.checkpoint_interval = ci > 0.0 ? ci : scene.t_end / 20.0;
  scene.write_checkpoints = doc.boolean("run.checkpoints");
  scene.keep_checkpoint = doc.boolean("run.keep_checkpoint");
  const std::string ck = doc.string("run.checkpoint");
  scene.checkpoint = ck.empty() ? scene.output_dir / "checkpoint.bin" : std::filesystem::path(ck);
  if (!ck.empty() && (ck.back() == '/' || std::filesystem::is_directory(scene.checkpoint)))
    doc.fail("run.checkpoint", fmt::format("key 'run.checkpoint' = \"{}\" is a directory: allowed a file path", ck));
  if (scene.write_checkpoints) {
    // Found before the run, not at its first checkpoint: the nearest existing folder on the
    // way must be a folder we may write in (nothing is created here).
    std::error_code ec;
    const char* key = ck.empty() ? "output.dir" : "run.checkpoint";
    const std::string value = ck.empty() ? scene.output_dir.string() : ck;
    if (const auto why = unwritable_reason(std::filesystem::absolute(scene.checkpoint, ec).parent_path()))
      doc.fail(key, fmt::format("key '{}' = \"{}\": the checkpoint cannot be written there ({})", key, value, *why));
  }
  const double ic = doc.number("run.invariant_checks");
  scene.invariant_interval = ic > 0.0 ? ic : scene.t_end / 10.0;
  // Each check or checkpoint visits every bead: more than this many per run is a typo, not
  // a run (1e-12 would take days), so it is refused before the run starts.
  constexpr double kMaxPerRun = 1e6;
  for (const auto& [key, interval] : {std::pair{"run.invariant_checks", ic}, std::pair{"run.checkpoint_interval", ci}})
    if (interval > 0.0 && scene.t_end / interval > kMaxPerRun)
      doc.fail_out_of_range(key, format_number(interval),
                            fmt::format("0 (the default) or >= run.t_end / 1e6 = {:.3g}", scene.t_end / kMaxPerRun));
  if (doc.has("run.keep_checkpoint") && scene.keep_checkpoint && !scene.write_checkpoints)
    doc.fail("run.keep_checkpoint", "key 'run.keep_checkpoint' = true needs run.checkpoints = true: no checkpoint is "
                                    "written to keep");
  scene.invariant_tolerance = doc.number("run.invariant_tolerance");

}

// Output headers: every key as resolved, and what follows from them; the fingerprint.
void describe(const SceneDocument& doc, bool sweep, const PairKeys& pair_keys, SimulateScene& scene) {
  const edmd::SystemParams& p = scene.system;
  const std::vector<std::string>& names = p.restitution.species;
  const std::size_t n = names.size();
  const core::RestitutionTable& table = p.restitution;
  const std::int64_t total = p.total();
  for (auto& m : doc.effective_values()) {
    const std::string& k = m.key;
    if (k == "name") m.value = scene.name;
    else if (k == "output.dir") m.value = scene.output_dir.string();
    else if (k == "system.beads") m.value = std::to_string(total);
    else if (k == "run.checkpoint_interval") m.value = format_number(scene.checkpoint_interval);
    else if (k == "run.checkpoint") m.value = scene.checkpoint.string();
    else if (k == "run.invariant_checks") m.value = format_number(scene.invariant_interval);
    else if (const auto it = scene.resolved.find(k); it != scene.resolved.end())
      m.value = it->second;
    else if (k.rfind("species.", 0) == 0) {
      const std::string rest = k.substr(8);
      const std::string sp = rest.substr(0, rest.rfind('.')), leaf = rest.substr(rest.rfind('.') + 1);
      const std::size_t s = std::size_t(std::find(names.begin(), names.end(), sp) - names.begin());
      if (s < n) {
        if (leaf == "restitution") m.value = format_number(table.plate[s]);
        if (leaf == "beads") m.value = std::to_string(p.counts[s]);
        if (leaf == "fraction") m.value = format_number(double(p.counts[s]) / double(total));
      }
    } else if (k.rfind("pairs.", 0) == 0) {
      const auto it = pair_keys.find(k.substr(6));
      if (it == pair_keys.end()) continue;
      const auto [i, j] = it->second;
      if (k.substr(6) != names[i] + names[j]) continue;  // BA: listed once, as AB
      m.value = format_number(table.pair[i][j]);
    }
    scene.metadata.push_back(std::move(m));
  }
  const double period = p.drive.period();
  scene.metadata.push_back({"derived.plate_spacing", format_number(p.room + 1.0), "bead diameters"});
  scene.metadata.push_back(
      {"derived.area_fraction", format_number(double(total) * std::numbers::pi / 4.0 / (p.box * p.box)), ""});
  if (!sweep) {
    scene.metadata.push_back({"derived.period", format_number(period), "time units"});
    scene.metadata.push_back({"derived.peak_acceleration_over_g",
                              p.gravity > 0.0 ? format_number(p.drive.peak_acceleration() / p.gravity) : "inf", ""});
  }

  for (const auto& m : scene.metadata)
    if (shapes_run(m.key)) scene.fingerprint += m.key + " = " + m.value + "\n";
}

}  // namespace

std::vector<KeySpec> figure_request_keys(std::int64_t width, std::int64_t height, const std::string& what) {
  std::vector<KeySpec> keys = {boolean_key("figure", true, "draw " + what + " (PNG, through gnuplot)")};
  for (auto& k : figure_keys(width, height)) keys.push_back(std::move(k));
  return keys;
}

FigureRequestOptions read_figure_request(const SceneDocument& doc, const std::string& table) {
  FigureRequestOptions f;
  f.enabled = doc.boolean(table + ".figure");
  f.figure = read_figure_options(doc, table);
  return f;
}

std::vector<std::string> scene_species(const std::filesystem::path& file) {
  std::vector<std::string> names;
  if (!file.empty()) {
    try {
      const toml::table root = toml::parse(read_scene_text(file), file.string());
      if (const auto* species = root["species"].as_table())
        for (auto&& [key, node] : *species) names.emplace_back(key.str());
    } catch (const toml::parse_error&) {
      // Reported with its line by SceneDocument::from_file.
    } catch (const InputError&) {
      // Not readable as a scene (missing, a folder, too large): from_file says so.
    }
  }
  std::sort(names.begin(), names.end());
  if (names.empty()) names = {"A", "B"};
  return names;
}

std::shared_ptr<const TableSpec> simulate_scene_schema(const std::vector<std::string>& species, SceneFlavour flavour,
                                                       const std::vector<TableSpec>& observer_tables) {
  return std::make_shared<const TableSpec>(make_schema(species, flavour, observer_tables));
}

namespace {

// The system: [system], [drive] (not in a sweep: each point sets it), [species.*] and
// [pairs], validated by edmd under the scene's keys; returns the [pairs] keys.
PairKeys read_system(const SceneDocument& doc, bool sweep, SimulateScene& scene) {
  edmd::SystemParams& p = scene.system;
  p = edmd::paper_bilayer();
  p.geometry = edmd::Geometry::Bilayer;
  p.box = doc.number("system.box");
  p.room = doc.number("system.H");
  p.gravity = doc.number("system.gravity");
  p.tc = doc.number("system.tc");
  p.roughness = doc.number("system.roughness");
  p.seed = std::uint64_t(doc.integer("system.seed"));
  p.initial_speed = doc.number("system.initial_speed");
  if (!sweep) {
    p.drive.amplitude = doc.number("drive.amplitude");
    p.drive.frequency = doc.number("drive.frequency");
  }
  read_species(doc, p);
  return read_pairs(doc, scene);
}

}  // namespace

edmd::SystemParams read_simulate_system(const SceneDocument& doc) {
  SimulateScene scene;
  read_system(doc, false, scene);
  return scene.system;
}

SimulateScene read_simulate_scene(const SceneDocument& doc, SceneFlavour flavour,
                                  const std::function<void(SimulateScene&)>& read_observers) {
  const bool sweep = flavour == SceneFlavour::PhaseDiagram;
  SimulateScene scene;
  scene.file = doc.file();
  scene.name = scene_name(doc, sweep ? "phase_diagram" : "simulate");
  scene.description = doc.string("description");
  scene.output_dir = scene_output_dir(doc, scene.name);

  const PairKeys pair_keys = read_system(doc, sweep, scene);
  read_run(doc, sweep, scene);

  // Observers: their own tables, by their bindings.
  read_observers(scene);

  describe(doc, sweep, pair_keys, scene);
  return scene;
}

}  // namespace syncseg::tools
