// bounce(): K beads in the dilute limit, each an independent one-bead run of core's engine
// (core::run_ensemble, as `syncseg bounce` runs them), with every impact of the recorded
// window and, optionally, altitude samples, as numpy arrays.

#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common.hpp"
#include "syncseg/core/ensemble.hpp"
#include "syncseg/tools/scene/bounce_scene.hpp"

namespace syncseg::python {
namespace {

/// Every event and sample of the recorded window, column by column.
class Recorder : public core::EnsembleObserver {
 public:
  Recorder(const core::EnsembleSpec& spec, std::int64_t samples_per_period)
        // as `syncseg bounce` writes them: periods / f
      : frequency_(spec.plates.drive.frequency), samples_per_period_(samples_per_period) {}
  std::int64_t samples_per_period() const override { return samples_per_period_; }
  void on_sample(const core::BeadTag& bead, const core::Instant& t, double z) override {
    sample_bead.push_back(bead.index);
    sample_time.push_back(t.periods() / frequency_);
    sample_z.push_back(z);
  }
  void on_event(const core::BeadTag& bead, const core::BounceEvent& e) override {
    if (e.kind != core::EventKind::Impact) return;
    bead_.push_back(bead.index);
    species_.push_back(std::int64_t(bead.species));
    time_.push_back(e.time.periods() / frequency_);
    phase_.push_back(e.phase());
    plate_.push_back(e.plate == core::Plate::Top ? 1 : 0);
    v_before_.push_back(e.v_before);
    v_after_.push_back(e.v_after);
    plate_velocity_.push_back(e.plate_velocity);
  }
  py::dict impacts() const {
    py::dict d;
    d["bead"] = to_array(bead_);
    d["species"] = to_array(species_);
    d["time"] = to_array(time_);
    d["phase"] = to_array(phase_);
    d["plate"] = to_array(plate_);
    d["v_before"] = to_array(v_before_);
    d["v_after"] = to_array(v_after_);
    d["plate_velocity"] = to_array(plate_velocity_);
    return d;
  }
  py::dict altitudes() const {
    py::dict d;
    d["bead"] = to_array(sample_bead);
    d["time"] = to_array(sample_time);
    d["z"] = to_array(sample_z);
    return d;
  }

 private:
  double frequency_;
  std::int64_t samples_per_period_;
  std::vector<std::int64_t> bead_, species_, plate_;
  std::vector<double> time_, phase_, v_before_, v_after_, plate_velocity_;
  std::vector<std::int64_t> sample_bead;
  std::vector<double> sample_time, sample_z;
};

}  // namespace

void register_bounce(py::module_& m) {
  const core::EnsembleSpec s0;
  m.def(
      "bounce",
      [](py::object gamma, py::object f, py::object H, py::object g, py::object eps,
         const std::vector<std::string>& species, py::object beads, py::object seed, py::object initial_speed,
         py::object transient_periods, py::object recorded_periods, std::int64_t samples_per_period) {
        // The keywords set `syncseg bounce`'s scene keys, as its flags do: its checks, its messages.
        const std::size_t eps_count = py::len(eps);
        if (species.size() != eps_count)
          throw py::value_error(fmt::format("species = {} names, eps = {} values: allowed one name per eps",
                                            species.size(), eps_count));
        using Type = Keyword::Type;
        tools::SceneDocument doc = tools::SceneDocument::empty();
        std::size_t k = 0;
        for (py::handle e : eps) {
          const std::string name = species[k++];
          doc.set("species." + name + ".restitution", number_keyword(e, "eps"), "eps");
          set_keywords(doc, {{"species." + name + ".beads", "beads", beads, Type::Integer}});
        }
        set_keywords(doc, {{"drive.amplitude", "gamma", gamma},
                           {"drive.frequency", "f", f},
                           {"gap.H", "H", H},
                           {"gravity", "g", g},
                           {"initial.seed", "seed", seed, Type::Integer},
                           {"initial.speed", "initial_speed", initial_speed},
                           {"run.transient", "transient_periods", transient_periods, Type::Integer},
                           {"run.periods", "recorded_periods", recorded_periods, Type::Integer}});
        // 0: no altitudes (the CLI leaves [observe.altitude] out); otherwise its range.
        if (samples_per_period != 0)
          doc.set("observe.altitude.samples_per_period", samples_per_period, "samples_per_period");
        doc.check(tools::bounce_scene_schema());
        const core::EnsembleSpec spec = tools::read_bounce_ensemble(doc);
        Recorder recorder(spec, samples_per_period);
        core::EnsembleResult result;
        {
          py::gil_scoped_release release;
          result = core::run_ensemble(spec, {&recorder}, [](double) { check_signals(); });
        }
        if (const auto* failed = result.first_failure())
          throw std::runtime_error(fmt::format("bead {} failed: {}", failed->tag.index, failed->summary.report()));
        py::dict out;
        out["impacts"] = recorder.impacts();
        out["altitudes"] = recorder.altitudes();
        out["species"] = species;
        out["period"] = spec.plates.drive.period();
        return out;
      },
      "K beads in the dilute limit (core::run_ensemble, as `syncseg bounce`): `beads` beads of each species\n"
      "(eps[k] named species[k]) from seeded initial conditions (z uniform in (0, H), v uniform in\n"
      "+-initial_speed), run transient_periods, then recorded_periods recorded.\n"
      "gamma: amplitude (bead diameters); f: frequency (1/time unit); H: room (bead diameters); g: gravity.\n"
      "Returns a dict: 'impacts' (arrays bead, species, time, phase (rad, [0, 2 pi)), plate (0 bottom, 1 top),\n"
      "v_before, v_after, plate_velocity), 'altitudes' (bead, time, z: samples_per_period a period),\n"
      "'species', 'period'. Interruptible by Ctrl-C. Raises ValueError with `syncseg bounce`'s message, the\n"
      "keyword standing for the flag (recorded_periods: --periods, transient_periods: --transient,\n"
      "initial_speed: --speed, samples_per_period: --samples).",
      py::arg("gamma") = s0.plates.drive.amplitude, py::arg("f") = s0.plates.drive.frequency,
      py::arg("H") = s0.plates.room, py::arg("g") = s0.plates.gravity, py::arg("eps") = std::vector<double>{0.5},
      py::arg("species") = std::vector<std::string>{"A"}, py::arg("beads") = 1, py::arg("seed") = s0.seed,
      py::arg("initial_speed") = s0.initial_speed, py::arg("transient_periods") = s0.transient_periods,
      py::arg("recorded_periods") = s0.recorded_periods, py::arg("samples_per_period") = 0);
}

}  // namespace syncseg::python
