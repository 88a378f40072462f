// `syncseg orbit`: every period-1 orbit at one parameter point (ε, H, Γ, f, g) —
// ps::all_orbits, i.e. every root of Γ(T1) = Γ on the explicit family, each polished by
// GSL's multiroot solver — with its admissibility, stability, multipliers, the Jacobian D,
// the residuals of the orbit equations and the recovery time τ1. Text or `--json`.

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <fmt/format.h>

#include "syncseg/ps_analysis/orbit_solver.hpp"
#include "syncseg/tools/cli/errors.hpp"
#include "syncseg/tools/cli/text.hpp"
#include "syncseg/tools/commands/commands.hpp"
#include "syncseg/tools/io/json.hpp"
#include "syncseg/tools/io/run_info.hpp"
#include "syncseg/tools/scene/ps_scene.hpp"

namespace syncseg::tools {

const TableSpec& orbit_scene_schema() {
  static const TableSpec schema = [] {
    const ps::OrbitSolverOptions o;
    TableSpec root;
    root.keys = ps_root_keys("syncseg orbit");
    TableSpec solver = table_spec(
        "solver", "the orbit solver (ps::OrbitSolverOptions)",
        {
            integer_key("grid", o.grid, Range::between(16, 1e7), "", "samples of Gamma(T1) over (0, T)"),
            number_key("time_tolerance", o.time_tolerance, Range::between(1e-17, 1e-6), "periods",
                       "final bracket on T1", true),
            number_key("edge", o.edge, Range::between(1e-15, 1e-2), "periods", "T1 is searched in [edge, 1 - edge] T",
                       true),
            boolean_key("polish", o.polish, "polish each orbit with GSL's multiroot solver (the second route)"),
        });
    root.tables = {ps_drive_table(true), ps_gap_table(), ps_species_table({"A"}), solver};
    return root;
  }();
  return schema;
}

OrbitScene read_orbit_scene(const SceneDocument& doc) {
  OrbitScene scene;
  scene.base = read_orbit_params(doc);
  scene.gamma = doc.number("drive.amplitude");
  // Beyond 2^32 H the flight between the plates is not resolved in double precision: the
  // family evaluations lose the gap in Γ's rounding (1e16 found no orbit and blamed the fold).
  doc.validate_with([&] {
    core::require_non_negative("drive.amplitude", scene.gamma);
    core::require_resolved_gap(scene.gamma, scene.base.room);
  });
  scene.species = read_ps_species(doc, scene.base);
  ps::OrbitSolverOptions& options = scene.options;
  options.grid = int(doc.integer("solver.grid"));
  options.time_tolerance = doc.number("solver.time_tolerance");
  options.edge = doc.number("solver.edge");
  options.polish = doc.boolean("solver.polish");
  doc.validate_with([&] { options.validate(); }, {{"orbit_solver.grid", "solver.grid"},
                                                  {"orbit_solver.time_tolerance", "solver.time_tolerance"},
                                                  {"orbit_solver.edge", "solver.edge"}});
  return scene;
}

namespace {

using Clock = std::chrono::steady_clock;

struct OrbitFlags {
  std::string scene;
  bool json = false, quiet = false, scene_keys = false;
  SceneFlags keys;  ///< the flags that set scene keys
};

struct SpeciesOrbits {
  PsSpecies species;
  ps::OrbitParams params;
  ps::OrbitSet set;
  double seconds = 0.0;
};

Json orbit_info_json(const ps::OrbitInfo& info, const ps::OrbitParams& p) {
  const auto& a = info.admissibility;
  Json D = Json::array();
  for (int i = 0; i < 2; ++i) D.push_back(Json::array({info.D(i, 0), info.D(i, 1)}));
  return Json{{"orbit", orbit_json(info.orbit)},
      {"admissible", info.admissible()},
      {"stable", info.stable()},
      {"admissibility", Json{{"approach_bottom", a.approach_bottom},
    {"approach_top", a.approach_top},
    {"clearance", a.clearance},
    {"solver_agrees", a.solver_agrees}}},
      {"D", std::move(D)},
      {"det_D_minus_eps4", info.D.determinant() - std::pow(p.restitution, 4)},
      {"multipliers", multipliers_json(info.multipliers, p.period())},
      {"recovery_time", info.recovery_time},
      {"residual", info.residual},
      {"polish_residual", info.polish_residual >= 0.0 ? Json(info.polish_residual) : Json()},
      {"polish_shift", info.polish_shift},
      {"symmetric_line", info.symmetric_line}};
}

void print_text(const std::string& name, double gamma, const ps::OrbitParams& base, const std::vector<SpeciesOrbits>& all) {
  fmt::print("{}: period-1 orbits at Γ = {}, H = {}, f = {}, g = {} (Γω²/g = {:.4g})\n", name, format_number(gamma),
             format_number(base.room), format_number(base.frequency), format_number(base.gravity),
             peak_acceleration_over_g(base, gamma));
  for (const auto& s : all) {
    const auto& set = s.set;
    const double T = s.params.period();
    fmt::print("\nspecies {} (ε = {}): {} solution{} of the orbit equations, {} admissible, {} stable and admissible\n",
               s.species.name, format_number(s.species.restitution), set.orbits.size(), set.orbits.size() == 1 ? "" : "s",
               set.admissible_count(), set.stable_count());
    if (set.orbits.empty()) fmt::print("  (Γ(T1) = Γ has no root: below the fold where the first orbits are born)\n");
    for (std::size_t k = 0; k < set.orbits.size(); ++k) {
      const auto& o = set.orbits[k];
      const auto& a = o.admissibility;
      fmt::print("  #{}  {}, {}{}\n", k + 1, o.admissible() ? "admissible" : "NOT admissible",
                 o.stable() ? "stable" : "unstable", o.symmetric_line ? " (on the g = 0 symmetric line)" : "");
      fmt::print("      orbit: {}; w1 = {:.10g}, w2 = {:.10g}\n", orbit_text(o.orbit, T), o.orbit.w1, o.orbit.w2);
      // Infinite clearance: neither gap has an interior minimum (each flight leaves one
      // plate and meets the other monotonically).
      fmt::print("      admissibility: approach speed bottom {:.6g}, top {:.6g}; clearance {}; core's contact "
                 "solver {}\n",
                 a.approach_bottom, a.approach_top,
                 std::isfinite(a.clearance) ? fmt::format("{:.6g}", a.clearance) : std::string("unbounded (no interior "
                                                                                            "minimum of either gap)"),
                 a.solver_agrees ? "agrees" : "DISAGREES");
      fmt::print("      D = [[{:.10g}, {:.10g}], [{:.10g}, {:.10g}]]; det D - ε⁴ = {:.2g}\n", o.D(0, 0), o.D(0, 1),
                 o.D(1, 0), o.D(1, 1), o.D.determinant() - std::pow(s.params.restitution, 4));
      fmt::print("      {}\n", multipliers_text(o.multipliers, T));
      fmt::print("      residual of (i)-(iii), scaled: {:.2g}; after GSL's multiroot polish: {}; polish moved (φ1, T1) "
                 "by {:.2g} (relative)\n",
                 o.residual, o.polish_residual >= 0.0 ? fmt::format("{:.2g}", o.polish_residual) : "not run",
                 o.polish_shift);
    }
    fmt::print("  max scaled residual {:.2g}; {} family evaluations; {:.3g} s\n", set.max_residual,
               set.family_evaluations, s.seconds);
  }
}

void run_orbit(const OrbitFlags& flags, const Invocation& /*invocation*/) {
  if (flags.scene_keys) {
    std::cout << format_schema(orbit_scene_schema());
    return;
  }
  SceneDocument doc = load_scene(flags.scene, orbit_scene_schema(), flags.keys);

  const std::string name = scene_name(doc, "orbit");
  const auto [base, gamma, species, options] = read_orbit_scene(doc);

  std::vector<SpeciesOrbits> all;
  for (const auto& s : species) {
    SpeciesOrbits r;
    r.species = s;
    r.params = with_restitution(base, s.restitution);
    const auto t0 = Clock::now();
    r.set = ps::all_orbits(r.params, gamma, options);
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    all.push_back(std::move(r));
  }

  if (!flags.json) {
    print_text(name, gamma, base, all);
    return;
  }
  Json list = Json::array();
  for (const auto& s : all) {
    Json orbits = Json::array();
    for (const auto& o : s.set.orbits) orbits.push_back(orbit_info_json(o, s.params));
    list.push_back(Json{{"name", s.species.name},
        {"restitution", s.species.restitution},
        {"solutions", s.set.orbits.size()},
        {"admissible", s.set.admissible_count()},
        {"stable", s.set.stable_count()},
        {"max_residual", s.set.max_residual},
        {"family_evaluations", s.set.family_evaluations},
        {"orbits", std::move(orbits)},
        {"seconds", s.seconds}});
  }
  const Json doc_json = Json{{"program", "syncseg " + program_version()},
      {"command", "orbit"},
      {"name", name},
      {"parameters", Json{{"gamma", gamma},
    {"H", base.room},
    {"f", base.frequency},
    {"g", base.gravity},
    {"gamma_omega2_over_g", peak_acceleration_over_g(base, gamma)}}},
      {"species", std::move(list)}};
  std::cout << dump_json(doc_json) << std::endl;
}

}  // namespace

void register_orbit(CLI::App& app, const Invocation& invocation) {
  auto flags = std::make_shared<OrbitFlags>();
  CLI::App* sub = app.add_subcommand(
      "orbit",
      "Every period-1 orbit at one Gamma (ps::all_orbits): admissibility, stability, multipliers, the Jacobian D, "
      "the residuals of the orbit equations (also after GSL's polish) and the recovery time tau1. Flags override "
      "the scene.");
  sub->add_option("scene", flags->scene, "scene file (TOML), e.g. data/scenes/orbit.toml; see --scene-keys");
  flags->keys.value<double>(*sub, "--gamma", "drive.amplitude", "plate amplitude Gamma (bead diameters)");
  add_physics_flags(flags->keys, *sub);
  flags->keys.value<std::int64_t>(*sub, "--grid", "solver.grid", "samples of Gamma(T1)");
  sub->add_flag("--json", flags->json, "print a JSON document on stdout instead of the text report");
  sub->add_flag("-q,--quiet", flags->quiet, "accepted for symmetry with the other subcommands (the run is short)");
  sub->add_flag("--scene-keys", flags->scene_keys, "print every scene key with its type, default and range, and exit");
  sub->callback([flags, &invocation] { run_orbit(*flags, invocation); });
}

}  // namespace syncseg::tools
