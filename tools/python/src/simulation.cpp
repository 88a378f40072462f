// The many-bead simulator (edmd::Simulation) from Python: built from a `syncseg simulate`
// scene (load_scene: the CLI's own reading, its observers included) or from keywords (the
// fields of edmd::SystemParams, observers added by add_observer), stepped by run_until(t)
// without the GIL and interruptible by Ctrl-C, checkpointed to a file (tools/run/
// checkpoint.hpp's atomic, checksummed frame), with the observers' data as numpy arrays.
//
// Bit for bit with `syncseg simulate`: a scene's run goes in the chunks the CLI's goes in
// and is synchronised at the scene's checkpoint times, as the CLI's is whether or not it
// writes a checkpoint there; so its final state and observers equal the CLI's run 0's.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "syncseg/edmd/observers/collision_angles.hpp"
#include "syncseg/edmd/observers/plate_phases.hpp"
#include "syncseg/edmd/observers/segregation.hpp"
#include "syncseg/edmd/simulation.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/io/xyz.hpp"
#include "syncseg/tools/observers/observers.hpp"
#include "syncseg/tools/run/checkpoint.hpp"
#include "syncseg/tools/scene/scene_flags.hpp"
#include "syncseg/tools/scene/simulate_scene.hpp"

namespace syncseg::python {
namespace {

namespace fs = std::filesystem;

/// Events between looks at Ctrl-C: a few milliseconds of the simulator's time.
constexpr std::uint64_t kEventsBetweenSignalChecks = std::uint64_t(1) << 16;

/// A `syncseg simulate` scene file, read and checked as the CLI reads it (no flags).
struct Scene {
  std::shared_ptr<const tools::TableSpec> schema;  ///< outlives doc, which points to it
  tools::SceneDocument doc;
  tools::SimulateScene info;  ///< what the scene says (its observers are made afresh per Simulation)
};

std::shared_ptr<const Scene> load_scene(const std::string& path) {
  const auto schema = tools::simulate_schema(tools::scene_species(path));
  tools::SceneDocument doc = tools::load_scene(path, *schema, tools::SceneFlags{}, {}, tools::observer_names());
  tools::SimulateScene info = tools::read_simulate(doc).scene;
  info.file = fs::absolute(path);
  return std::make_shared<const Scene>(Scene{schema, std::move(doc), std::move(info)});
}

py::dict segregation_data(const edmd::SegregationObserver& o) {
  using Sample = edmd::SegregationSample;
  py::dict d;
  for (const auto& [key, member] : {std::pair{"time", &Sample::time}, std::pair{"statistic", &Sample::statistic},
                                    std::pair{"relabelled_mean", &Sample::relabelled_mean},
                                    std::pair{"relabelled_max", &Sample::relabelled_max},
                                    std::pair{"length", &Sample::length}}) {
    std::vector<double> column;
    for (const auto& s : o.samples()) column.push_back(s.*member);
    d[key] = to_array(column);
  }
  d["field"] = to_array(o.field(), std::size_t(o.tiles()), std::size_t(o.tiles()));
  d["mobility_centres"] = to_array(o.mobility_centres());
  d["mobility_early"] = to_array(o.mobility(false));
  d["mobility_late"] = to_array(o.mobility(true));
  if (!o.samples().empty()) {
    const edmd::Verdict v = o.verdict();
    d["verdict"] = py::dict(py::arg("segregated") = v.segregated, py::arg("ratio") = v.ratio,
                            py::arg("p_value") = v.p_value, py::arg("confidence") = v.confidence);
  }
  return d;
}

py::dict plate_phase_data(const edmd::PlatePhaseObserver& o, const std::vector<std::string>& species) {
  const std::size_t bins = std::size_t(o.bins());
  std::vector<std::int64_t> counts;
  for (std::size_t s = 0; s < species.size(); ++s)
    for (const auto plate : {core::Plate::Bottom, core::Plate::Top}) {
      const auto& c = o.counts(s, plate);
      counts.insert(counts.end(), c.begin(), c.end());
    }
  std::vector<double> centres(bins);
  for (std::size_t k = 0; k < bins; ++k) centres[k] = 2.0 * M_PI * (double(k) + 0.5) / double(bins);
  py::dict d;
  d["species"] = species;
  d["bin_centres"] = to_array(centres);
  // counts[species, plate (0 bottom, 1 top), bin]
  d["counts"] = to_array(counts, species.size() * 2, bins).attr("reshape")(species.size(), 2, bins);
  return d;
}

py::dict collision_angle_data(const edmd::CollisionAngleObserver& o, const std::vector<std::string>& species) {
  std::vector<std::string> pairs(o.pairs());
  for (std::size_t a = 0; a < species.size(); ++a)
    for (std::size_t b = a; b < species.size(); ++b) pairs[o.pair_index(a, b)] = species[a] + species[b];
  const std::size_t bins = std::size_t(o.bins());
  std::vector<std::int64_t> counts, held;
  std::vector<double> effective, mean_angle, centres(bins);
  for (std::size_t p = 0; p < o.pairs(); ++p) {
    counts.insert(counts.end(), o.counts(p).begin(), o.counts(p).end());
    held.insert(held.end(), o.held(p).begin(), o.held(p).end());
    const auto e = o.effective_restitution(p);
    effective.insert(effective.end(), e.begin(), e.end());
    mean_angle.push_back(o.mean_angle(p));
  }
  for (std::size_t k = 0; k < bins; ++k) centres[k] = o.bin_centre(int(k));
  py::dict d;
  d["pairs"] = pairs;
  d["bin_centres"] = to_array(centres);
  d["counts"] = to_array(counts, o.pairs(), bins);
  d["held"] = to_array(held, o.pairs(), bins);
  d["effective_restitution"] = to_array(effective, o.pairs(), bins);
  d["mean_angle"] = to_array(mean_angle);
  return d;
}

class PySimulation {
 public:
  /// From a scene: its system (run 0's seed) and its observers.
  explicit PySimulation(std::shared_ptr<const Scene> scene) : scene_(std::move(scene)) {
    setup_.emplace(tools::read_simulate(scene_->doc));
    setup_->scene.file = scene_->info.file;
    params_ = setup_->scene.system;
    setup_->observers.start(setup_->scene, 0);
    sim_ = std::make_unique<edmd::Simulation>(params_);
    setup_->observers.attach(setup_->scene, *sim_, 0);
  }
  explicit PySimulation(const edmd::SystemParams& params)
      : params_(params), sim_(std::make_unique<edmd::Simulation>(params)) {}

  void add_observer(const std::string& name, const py::kwargs& options) {
    if (setup_) throw py::value_error("add_observer: a scene's observers are its [observe.*] tables");
    if (started_) throw py::value_error("add_observer: the run has started; add observers before run_until");
    for (const auto& o : own_)
      if (o.name == name) throw py::value_error(fmt::format("add_observer: '{}' is already there", name));
    auto take = [&](const char* key, auto fallback) {
      using T = decltype(fallback);
      return options.contains(key) ? options[key].cast<T>() : fallback;
    };
    std::unique_ptr<edmd::Observer> o;
    const std::size_t species = params_.restitution.size();
    if (name == "segregation") {
      edmd::SegregationOptions s;
      s.tile = take("tile", s.tile);
      s.interval = take("interval", s.interval);
      s.start = take("start", s.start);
      s.relabellings = take("relabellings", s.relabellings);
      s.threshold = take("threshold", s.threshold);
      s.mobility_bins = take("mobility_bins", s.mobility_bins);
      s.early_from = take("early_from", s.early_from);
      s.early_to = take("early_to", s.early_to);
      s.late_from = take("late_from", s.late_from);
      s.seed = take("seed", s.seed);
      s.validate(params_.box);
      o = std::make_unique<edmd::SegregationObserver>(params_, s);
    } else if (name == "plate_phases") {
      const int bins = take("bins", 90);
      if (bins < 2) throw py::value_error(fmt::format("bins = {} is out of range: allowed >= 2", bins));
      o = std::make_unique<edmd::PlatePhaseObserver>(species, bins, take("start", 0.0));
    } else if (name == "collision_angles") {
      edmd::CollisionAngleOptions c;
      c.bins = take("bins", c.bins);
      c.start = take("start", c.start);
      c.validate();
      o = std::make_unique<edmd::CollisionAngleObserver>(species, c);
    } else {
      throw py::value_error(
          fmt::format("observer = '{}': allowed segregation, plate_phases, collision_angles", name));
    }
    sim_->add_observer(o.get());
    own_.push_back({name, std::move(o)});
  }

  void run_until(double until) {
    if (!std::isfinite(until))
      throw py::value_error(fmt::format("t = {} is out of range: allowed a finite time", until));
    started_ = true;
    py::gil_scoped_release release;
    if (setup_)
      run_scene_until(until);
    else
      run_chunks_until(until);
  }

  py::object observer(const std::string& name) const {
    const edmd::Observer* o = nullptr;
    if (setup_) {
      if (const tools::SceneObserver* s = setup_->observers.find(name)) o = s->edmd_observer(0);
    } else {
      for (const auto& own : own_)
        if (own.name == name) o = own.observer.get();
    }
    if (!o) throw py::key_error(fmt::format("no observer '{}' in this simulation (observers: {})", name,
                                            fmt::join(observer_names(), ", ")));
    const auto& species = params_.restitution.species;
    if (const auto* s = dynamic_cast<const edmd::SegregationObserver*>(o)) return segregation_data(*s);
    if (const auto* p = dynamic_cast<const edmd::PlatePhaseObserver*>(o)) return plate_phase_data(*p, species);
    if (const auto* c = dynamic_cast<const edmd::CollisionAngleObserver*>(o)) return collision_angle_data(*c, species);
    throw py::key_error(fmt::format("observer '{}' has no data for Python (snapshots: use state())", name));
  }

  std::vector<std::string> observer_names() const {
    std::vector<std::string> names;
    if (setup_) {
      for (const auto* b : tools::observer_bindings())
        if (setup_->observers.find(b->name())) names.push_back(b->name());
    } else {
      for (const auto& o : own_) names.push_back(o.name);
    }
    return names;
  }

  py::dict state() const {
    const auto beads = tools::beads_by_id(*sim_);
    std::vector<double> x, y, z, vx, vy, vz;
    std::vector<std::int64_t> id, species;
    for (const auto& b : beads) {
      x.push_back(b.x), y.push_back(b.y), z.push_back(b.z);
      vx.push_back(b.vx), vy.push_back(b.vy), vz.push_back(b.vz);
      id.push_back(b.id), species.push_back(b.species);
    }
    py::dict d;
    d["time"] = sim_->time();
    d["id"] = to_array(id);
    d["species"] = to_array(species);
    d["x"] = to_array(x), d["y"] = to_array(y), d["z"] = to_array(z);
    d["vx"] = to_array(vx), d["vy"] = to_array(vy), d["vz"] = to_array(vz);
    return d;
  }

  py::dict counters() const {
    const edmd::Counters& c = sim_->counters();
    return py::dict(py::arg("pair") = c.pair, py::arg("bottom") = c.bottom, py::arg("top") = c.top,
                    py::arg("cell") = c.cell, py::arg("liftoff") = c.liftoff, py::arg("recheck") = c.recheck,
                    py::arg("stale") = c.stale, py::arg("tc_pair") = c.tc_pair, py::arg("tc_plate") = c.tc_plate,
                    py::arg("ride_starts") = c.ride_starts, py::arg("held_pair") = c.held_pair,
                    py::arg("contact_failures") = c.contact_failures, py::arg("events") = c.events());
  }

  double time() const { return sim_->time(); }
  std::size_t size() const { return sim_->size(); }
  std::string report() const { return sim_->report(); }
  std::string check_invariants(double tolerance) const { return sim_->check_invariants(tolerance).report(); }
  const edmd::SystemParams& params() const { return params_; }
  py::object scene_file() const {
    if (!setup_) return py::none();
    return py::str(setup_->scene.file.string());
  }

  void save_checkpoint(const std::string& path) const {
    tools::BinaryWriter w;
    w.put_string(setup_ ? setup_->scene.file.string() : std::string());
    w.put_string(fingerprint());
    w.put(next_checkpoint_), w.put(next_check_), w.put(next_tick_);
    w.put(std::uint8_t(started_));
    if (setup_) {
      setup_->observers.save(w);
    } else {
      for (const auto& o : own_) w.put_string(tools::observer_blob(o.observer.get()));
    }
    std::ostringstream out(std::ios::binary);
    sim_->save(out);
    w.put_string(out.str());
    const std::string payload = w.take();
    py::gil_scoped_release release;
    tools::write_checkpoint_file(path, tools::CheckpointKind::Python, payload);
  }

  /// The checkpoint's payload, and the scene file it names ("" for a keyword-built run).
  static std::pair<std::string, std::string> read_checkpoint(const std::string& path) {
    std::string payload = tools::read_checkpoint_file(path, tools::CheckpointKind::Python);
    tools::BinaryReader r(payload);
    std::string scene = r.get_string();
    return {std::move(payload), std::move(scene)};
  }

  void restore_checkpoint(const std::string& path, const std::string& payload) {
    tools::BinaryReader r(payload);
    try {
      (void)r.get_string();
      const std::string saved = r.get_string();
      if (saved != fingerprint())
        throw tools::InputError(fmt::format("{}: the checkpoint was written for another simulation ({})", path,
                                            tools::fingerprint_difference(saved, fingerprint())));
      next_checkpoint_ = r.get<std::uint64_t>(), next_check_ = r.get<std::uint64_t>(), next_tick_ = r.get<std::uint64_t>();
      started_ = r.get<std::uint8_t>() != 0;
      if (setup_) {
        setup_->observers.load(setup_->scene, r, 0);
      } else {
        for (auto& o : own_) tools::load_observer_blob(o.observer.get(), r.get_string(), o.name.c_str());
      }
      std::istringstream in(r.get_string(), std::ios::binary);
      sim_->load(in);
      if (!r.done()) throw std::runtime_error("trailing data");
    } catch (const tools::InputError&) {
      throw;
    } catch (const std::exception& e) {
      throw tools::InputError(fmt::format("{}: not a usable checkpoint ({})", path, e.what()));
    }
  }

 private:
  struct OwnObserver {
    std::string name;
    std::unique_ptr<edmd::Observer> observer;
  };

  /// What a checkpoint must match: the scene's fingerprint, or the parameters' and observers'.
  std::string fingerprint() const {
    if (setup_) return setup_->scene.fingerprint;
    std::string text = fmt::format("system = {:016x}\n", edmd::fingerprint(params_));
    for (const auto& o : own_) text += "observer = " + o.name + "\n";
    return text;
  }

  void advance_to(double target) {
    edmd::RunStatus status;
    while ((status = sim_->run_until(target, kEventsBetweenSignalChecks)) == edmd::RunStatus::Paused) check_signals();
    if (status != edmd::RunStatus::Completed)
      throw tools::RunError(fmt::format("stopped at t = {}: {}", sim_->time(), sim_->report()));
  }

  void run_chunks_until(double until) {
    while (sim_->time() < until) {
      check_signals();
      advance_to(until);
      if (sim_->time() >= until) break;
    }
  }

  // `syncseg simulate`'s loop for one run (commands/simulate/simulate.cpp run_all): chunks end
  // at checkpoint times (synchronised there), invariant checks and progress ticks.
  void run_scene_until(double until) {
    const tools::SimulateScene& scene = setup_->scene;
    const double tick = scene.t_end / 200.0;
    const double end_slack = scene.t_end * (1.0 - 1e-12);
    const auto on_grid = [&](double t) { return t >= end_slack && t <= scene.t_end ? scene.t_end : t; };
    while (sim_->time() < until) {
      check_signals();
      const double t_checkpoint = on_grid(double(next_checkpoint_) * scene.checkpoint_interval);
      const double t_check = on_grid(double(next_check_) * scene.invariant_interval);
      const double t_tick = on_grid(double(next_tick_) * tick);
      const double target = std::min({until, t_checkpoint, t_check, t_tick});
      advance_to(target);
      if (target == t_checkpoint) {
        ++next_checkpoint_;
        if (t_checkpoint < end_slack) sim_->synchronise();
      }
      if (target == t_check) {
        ++next_check_;
        const edmd::InvariantReport report = sim_->check_invariants(scene.invariant_tolerance);
        if (!report.ok())
          throw tools::RunError(fmt::format("invariant check failed at t = {}: {}", sim_->time(), report.report()));
      }
      if (target == t_tick) ++next_tick_;
      if (target >= until) break;
    }
  }

  std::shared_ptr<const Scene> scene_;
  std::optional<tools::SimulateSetup> setup_;
  edmd::SystemParams params_;
  std::vector<OwnObserver> own_;
  std::unique_ptr<edmd::Simulation> sim_;
  std::uint64_t next_checkpoint_ = 1, next_check_ = 1, next_tick_ = 1;
  bool started_ = false;
};

// The keywords set a `syncseg simulate` scene's keys (None: the scene's default), read and
// validated as the CLI reads that scene: its checks, its messages, the keyword as the origin.
edmd::SystemParams keyword_params(py::object beads, py::object species, py::object eps, py::object pairs,
                                  py::object gamma, py::object f, py::object H, py::object g, py::object box,
                                  py::object tc, py::object roughness, py::object seed, py::object initial_speed) {
  using Type = Keyword::Type;
  const auto names = species.cast<std::vector<std::string>>();
  const std::size_t n = names.size();
  const auto count_of = [](const py::object& list) { return list.is_none() ? std::size_t(0) : py::len(list); };
  for (const auto& [keyword, list] : {std::pair{"beads", beads}, std::pair{"eps", eps}})
    if (!list.is_none() && count_of(list) != n)
      throw py::value_error(fmt::format("species = {} names, {} = {} values: allowed one per species", n, keyword,
                                        count_of(list)));
  tools::SceneDocument doc = tools::SceneDocument::empty();
  for (std::size_t s = 0; s < n; ++s) {
    const std::string table = "species." + names[s];
    doc.ensure_table(table, "species");  // a species with no key of its own is still one
    if (!beads.is_none()) set_keywords(doc, {{table + ".beads", "beads", beads[py::int_(s)], Type::Integer}});
    if (!eps.is_none()) set_keywords(doc, {{table + ".restitution", "eps", eps[py::int_(s)]}});
  }
  if (!beads.is_none()) {
    // The total too, so a message about it (more beads than the box holds) names `beads`,
    // not the defaults; when it is 0 the CLI's own "every species has 0 beads" is raised.
    std::int64_t total = 0;
    for (std::size_t s = 0; s < n; ++s) total += beads[py::int_(s)].cast<std::int64_t>();  // integers: set above
    if (total >= 1) doc.set("system.beads", total, "beads");
  }
  if (!pairs.is_none()) {
    if (py::len(pairs) != n)
      throw py::value_error(fmt::format("pairs = {} rows: allowed one row per species ({})", py::len(pairs), n));
    for (std::size_t i = 0; i < n; ++i) {
      const py::object row = pairs[py::int_(i)];
      if (py::len(row) != n)
        throw py::value_error(fmt::format("pairs[{}] = {} values: allowed one per species ({})", i, py::len(row), n));
      for (std::size_t j = 0; j < i; ++j) {
        const double upper = number_keyword(pairs[py::int_(j)][py::int_(i)], "pairs");
        const double lower = number_keyword(row[py::int_(j)], "pairs");
        if (upper != lower)
          throw py::value_error(fmt::format("pairs[{0}][{1}] = {2} and pairs[{1}][{0}] = {3}: allowed a symmetric "
                                            "matrix (one restitution per pair)", j, i, upper, lower));
      }
      for (std::size_t j = i; j < n; ++j)
        set_keywords(doc, {{"pairs." + names[i] + names[j], "pairs", row[py::int_(j)]}});
    }
  }
  for (const Keyword& k : {Keyword{"drive.amplitude", "gamma", gamma}, Keyword{"drive.frequency", "f", f},
                           Keyword{"system.H", "H", H}, Keyword{"system.gravity", "g", g},
                           Keyword{"system.box", "box", box}, Keyword{"system.tc", "tc", tc},
                           Keyword{"system.roughness", "roughness", roughness},
                           Keyword{"system.seed", "seed", seed, Type::Integer},
                           Keyword{"system.initial_speed", "initial_speed", initial_speed}})
    if (!k.value.is_none()) set_keywords(doc, {k});
  const auto schema = tools::simulate_schema(names);  // the document points to it until it is read
  doc.check(*schema);
  return tools::read_simulate_system(doc);
}

}  // namespace

void register_simulation(py::module_& m) {
  py::class_<Scene, std::shared_ptr<Scene>>(m, "Scene", "A `syncseg simulate` scene file, read and checked as the CLI reads it.")
      .def_property_readonly("name", [](const Scene& s) { return s.info.name; })
      .def_property_readonly("file", [](const Scene& s) { return s.info.file.string(); })
      .def_property_readonly("t_end", [](const Scene& s) { return s.info.t_end; }, "run.t_end (time units)")
      .def_property_readonly("runs", [](const Scene& s) { return s.info.runs; })
      .def_property_readonly("checkpoint_interval", [](const Scene& s) { return s.info.checkpoint_interval; })
      .def_property_readonly("beads", [](const Scene& s) { return s.info.system.total(); })
      .def_property_readonly("species", [](const Scene& s) { return s.info.system.restitution.species; })
      .def_property_readonly("fingerprint", [](const Scene& s) { return s.info.fingerprint; },
                             "every value that shapes the run, one 'key = value' line each")
      .def("__repr__", [](const Scene& s) {
        return fmt::format("Scene('{}': {} beads, t_end = {})", s.info.name, s.info.system.total(), s.info.t_end);
      });
  m.def(
      "load_scene", [](const std::string& path) { return std::const_pointer_cast<Scene>(load_scene(path)); },
      "Read and check a `syncseg simulate` scene file as the CLI does (ValueError with its message).",
      py::arg("path"));

  py::class_<PySimulation>(m, "Simulation", "The event-driven many-bead bilayer (edmd::Simulation).")
      .def(py::init([](std::shared_ptr<Scene> scene) { return std::make_unique<PySimulation>(std::move(scene)); }),
           py::arg("scene"))
      .def(py::init([](py::object beads, py::object species, py::object eps, py::object pairs, py::object gamma,
                       py::object f, py::object H, py::object g, py::object box, py::object tc, py::object roughness,
                       py::object seed, py::object initial_speed) {
             return std::make_unique<PySimulation>(
                 keyword_params(beads, species, eps, pairs, gamma, f, H, g, box, tc, roughness, seed, initial_speed));
           }),
           // Not kw_only: pybind11 2.10 converts no keyword-only argument (an int for a float) in an overload.
           // None: the scene's default for that key (`syncseg simulate --scene-keys`).
           py::arg("beads") = py::none(), py::arg("species") = std::vector<std::string>{"A", "B"},
           py::arg("eps") = py::none(), py::arg("pairs") = py::none(), py::arg("gamma") = py::none(),
           py::arg("f") = py::none(), py::arg("H") = py::none(), py::arg("g") = py::none(),
           py::arg("box") = py::none(), py::arg("tc") = py::none(), py::arg("roughness") = py::none(),
           py::arg("seed") = py::none(), py::arg("initial_speed") = py::none(),
           "Simulation(scene): a loaded scene's system and observers (run 0). Simulation(beads=..., ...): the\n"
           "system of a `syncseg simulate` scene with these keys (None: that key's default), read and checked as\n"
           "the CLI reads it: beads per species (species.<name>.beads; None: system.beads shared), species names\n"
           "(kept in the scene's order, by name), eps (bead-plate restitution per species), pairs (symmetric\n"
           "bead-bead restitution matrix; None: eps on the diagonal, 0.7 across), gamma (bead diameters),\n"
           "f (1/time unit), H (bead diameters), g, box L (bead diameters), tc (time units), roughness, seed,\n"
           "initial_speed. ValueError with the CLI's message, the keyword standing for the key.")
      .def("add_observer", &PySimulation::add_observer, py::arg("name"),
           "Add an observer before the run (keyword-built simulations): 'segregation' (tile, interval, start,\n"
           "relabellings, threshold, mobility_bins, early_from, early_to, late_from, seed), 'plate_phases'\n"
           "(bins, start) or 'collision_angles' (bins, start); times in time units, tile in bead diameters.")
      .def("run_until", &PySimulation::run_until, py::arg("t"),
           "Run to the absolute time t (time units) without the GIL; Ctrl-C raises KeyboardInterrupt at the\n"
           "next event budget, the state consistent (run_until again goes on).")
      .def("observer", &PySimulation::observer, py::arg("name"),
           "An observer's data as a dict of numpy arrays (segregation: time, statistic, relabelled_mean,\n"
           "relabelled_max, length, field, mobility_*, verdict; plate_phases: counts[species, plate, bin],\n"
           "bin_centres (rad); collision_angles: counts[pair, bin], held, effective_restitution, bin_centres).")
      .def_property_readonly("observers", &PySimulation::observer_names)
      .def("state", &PySimulation::state)
      .def_property_readonly("counters", &PySimulation::counters)
      .def_property_readonly("time", &PySimulation::time)
      .def_property_readonly("beads", &PySimulation::size)
      .def_property_readonly("scene_file", &PySimulation::scene_file)
      .def("check_invariants", &PySimulation::check_invariants, py::arg("tolerance") = 1e-9)
      .def("report", &PySimulation::report)
      .def("save_checkpoint", &PySimulation::save_checkpoint, py::arg("path"),
           "Write the whole state (simulation and observers) to `path`, atomically.")
      .def("restore_checkpoint",
           [](PySimulation& self, const std::string& path) {
             self.restore_checkpoint(path, PySimulation::read_checkpoint(path).first);
           },
           py::arg("path"))
      .def_static(
          "load",
          [](const std::string& path) {
            auto [payload, scene_file] = PySimulation::read_checkpoint(path);
            if (scene_file.empty())
              throw py::value_error(fmt::format("{}: a checkpoint of a keyword-built Simulation: build the same "
                                                "Simulation(...) and call its restore_checkpoint(path)",
                                                path));
            auto sim = std::make_unique<PySimulation>(load_scene(scene_file));
            sim->restore_checkpoint(path, payload);
            return sim;
          },
          py::arg("path"));
}

}  // namespace syncseg::python
