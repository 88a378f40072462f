// `report accuracy`'s edmd and statistics measurements (the errors, not the timings): the
// elastic limit's energy balance, one bead against core's engine, and the spread over seeds.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "syncseg/edmd/simulation.hpp"
#include "syncseg/tools/commands/report/accuracy.hpp"
#include "syncseg/tools/commands/report/accuracy_edmd.hpp"
#include "syncseg/tools/io/output.hpp"
#include "cli_workspace.hpp"

using namespace syncseg;
using namespace syncseg::tools;

namespace {

// Round-off bound of the energy balance: measured 2026-12-18 at most 5e-14 of E over
// 10^4-10^5 events (98 and 784 beads, t_end = 0.2); x20 for longer runs and other compilers.
constexpr double kBalanceRoundOff = 1e-12;
// One bead on an attracting period-1 orbit: edmd's and core's impact phases agreed to
// 1.1e-13 rad (measured, 500 periods, seeds 1..3); x10 for other math libraries.
constexpr double kPhaseRoundOff = 1e-12;

struct PairLoss : edmd::Observer {
  bool wants_pairs() const override { return true; }
  void on_pair(const edmd::PairCollision& c) override {
    auto ke = [](const double* v) { return 0.5 * (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
    loss += ke(c.vi_before) + ke(c.vj_before) - ke(c.vi_after) - ke(c.vj_after);
  }
  double loss = 0.0;
};

}  // namespace

TEST_CASE("elastic limit: the energy balance closes to round-off, plates standing and moving", "[report_accuracy]") {
  const double amplitude = GENERATE(0.0, 0.1);
  const double tc = GENERATE(0.0, 1e-5);
  const edmd::SystemParams p = elastic_bilayer(98, 60.0 * std::sqrt(98.0 / 3136.0), amplitude, tc, 2);
  const EnergyBalance b = energy_balance(p, 0.1);
  INFO("amplitude " << amplitude << ", tc " << tc << ": error " << b.relative_error);
  CHECK(b.plate_impacts > 100);
  CHECK(b.ride_starts == 0);
  CHECK(b.relative_error <= kBalanceRoundOff);
  if (amplitude == 0.0)
    CHECK(b.plate_work == 0.0);  // a standing plate reverses an elastic bead's velocity exactly
  else
    CHECK(std::abs(b.plate_work) > 1e-6 * b.initial);  // the moving plates do work that the balance needs
}

TEST_CASE("the energy balance shows what inelastic pair collisions lose", "[report_accuracy]") {
  // An independent route to the same number: the pairs' kinetic-energy loss summed from the
  // collisions themselves, against the balance's residue.
  edmd::SystemParams p = elastic_bilayer(98, 60.0 * std::sqrt(98.0 / 3136.0), 0.0, 0.0, 3);
  p.restitution.pair = {{0.9}};
  const EnergyBalance b = energy_balance(p, 0.1);
  edmd::Simulation sim(p);
  PairLoss loss;
  sim.add_observer(&loss);
  REQUIRE(sim.run_until(0.1) == edmd::RunStatus::Completed);
  REQUIRE(loss.loss > 0.0);
  const double expected = loss.loss / std::max(b.initial, b.final);
  CHECK(expected > 1e3 * kBalanceRoundOff);  // large enough to tell from round-off
  CHECK(std::abs(b.relative_error - expected) <= kBalanceRoundOff);
}

TEST_CASE("one bead on the period-1 orbit: impact phases match core's engine to round-off", "[report_accuracy]") {
  const double eps = GENERATE(0.5, 0.8);
  const OneBeadComparison c = one_bead_phase_error(one_bead_params(0.1, eps, 1e-5, 1), 200.0);
  INFO("eps " << eps << ": max phase error " << c.max_phase_error);
  CHECK(c.impacts >= 300);
  CHECK(c.impacts == c.reference_impacts);
  CHECK(c.max_phase_error <= kPhaseRoundOff);
  CHECK(c.median_phase_error <= c.max_phase_error);
}

TEST_CASE("one bead that chatters: edmd resolves more of core's impacts as tc shrinks, all of them at tc = 0",
          "[report_accuracy]") {
  std::vector<std::int64_t> impacts;
  std::int64_t reference = -1;
  for (const double tc : {1e-3, 1e-4, 1e-5, 1e-6, 0.0}) {
    const OneBeadComparison c = one_bead_phase_error(one_bead_params(0.05, 0.3, tc, 1), 100.0);
    INFO("tc " << tc << ": " << c.impacts << " of " << c.reference_impacts << " impacts");
    if (reference < 0) reference = c.reference_impacts;
    CHECK(c.reference_impacts == reference);  // core's run does not depend on edmd's tc
    if (!impacts.empty()) CHECK(c.impacts > impacts.back());
    impacts.push_back(c.impacts);
  }
  CHECK(impacts.back() == reference);
}

TEST_CASE("spread over seeds: the mean and the standard error of chosen values", "[report_accuracy]") {
  const SpreadOverSeeds s = spread_over_seeds({1.0, 2.0, 3.0, 4.0});
  CHECK(s.seeds == 4);
  CHECK(s.mean == Approx(2.5).epsilon(1e-15));
  // sd with n - 1: sqrt(((1.5² + 0.5²) · 2) / 3) = sqrt(5/3); over sqrt(4).
  CHECK(s.standard_error == Approx(std::sqrt(5.0 / 3.0) / 2.0).epsilon(1e-15));
  CHECK(std::isnan(spread_over_seeds({7.0}).standard_error));
  CHECK(spread_over_seeds({7.0}).mean == 7.0);
}

TEST_CASE("a seed's run at several ends: the ratio and the exponent are the observer's own at the last end",
          "[report_accuracy]") {
  // A small bilayer at the paper's area density; an independent run with the observer's
  // own verdict and fit gives the same numbers at the run's end.
  edmd::SystemParams p = edmd::paper_bilayer();
  p.box = 15.0;
  p.counts = {98, 98};
  p.seed = 5;
  edmd::SegregationOptions seg;
  seg.end = 4.0;
  const SeedRun run = run_seed(p, seg, {3.0, 4.0}, 1.0);
  REQUIRE(run.ends.size() == 2);
  CHECK(run.seconds[1] >= run.seconds[0]);
  edmd::Simulation sim(p);
  edmd::SegregationObserver observer(p, seg);
  sim.add_observer(&observer);
  REQUIRE(sim.run_until(4.0) == edmd::RunStatus::Completed);
  CHECK(run.ratio[1] == Approx(observer.verdict().ratio).epsilon(1e-12));
  const edmd::PowerLawFit fit = observer.fit_length(1.0);
  REQUIRE(fit.points == 4);  // t = 1, 2, 3, 4
  CHECK(run.exponent[1] == Approx(fit.exponent).epsilon(1e-12));
  CHECK(std::isfinite(run.exponent[0]));  // t = 1, 2, 3: three points, enough for a fit
}

TEST_CASE("the work-precision CSV names its reference and holds one row per point", "[report_accuracy]") {
  const auto dir = std::filesystem::temp_directory_path() / ("syncseg_report_accuracy_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  {
    OutputBatch batch(dir);
    AccuracyOptions options;  // no gnuplot: the CSV only
    WorkPrecisionRow r;
    r.method = "m";
    r.setting = "tc=0";
    r.repeats = 3;
    r.seconds = 0.5;
    r.error_median = 1e-14;
    r.error_max = 2e-14;
    r.reference = "an exact balance";
    std::vector<WorkPrecisionRow> rows = {r, r};
    write_work_precision(batch, options, "demo", {{"reference", "the exact balance", ""}}, rows, {"error"});
    batch.commit();
  }
  std::ifstream in(dir / "demo_work_precision.csv");
  std::stringstream text;
  text << in.rdbuf();
  const std::string csv = text.str();
  CHECK(csv.find("# reference = the exact balance") != std::string::npos);
  CHECK(csv.find("method,setting,repeats,seconds,error_median,error_max,reference,value,events_per_second\n") !=
        std::string::npos);
  CHECK(csv.find("m,tc=0,3,0.5,") != std::string::npos);
  CHECK(!std::filesystem::exists(dir / "demo_work_precision.png"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("report accuracy end to end: bad input exits 2 writing nothing, a section writes its CSV", "[report_accuracy]") {
  const syncseg_test::Workspace ws("report_accuracy");
  const auto bad = ws.run("report accuracy --section nonsense --out o");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--section") != std::string::npos);
  CHECK(bad.err.find("allowed core_contact, core_engine, ps_orbit, ps_window, ps_jacobian, attractor, edmd_energy, "
                     "edmd_one_bead, statistics") != std::string::npos);
  CHECK(syncseg_test::lines_of(bad.err).size() == 1);
  CHECK(!std::filesystem::exists(ws.dir() / "o"));
  CHECK(ws.run("report accuracy --jobs -1 --out o").status == 2);
  CHECK(!std::filesystem::exists(ws.dir() / "o"));
  // --quick is the group's flag for stability's short form; accuracy has none and says so.
  const auto quick = ws.run("report accuracy --quick --section edmd_one_bead --out o");
  CHECK(quick.status == 2);
  CHECK(quick.err.find("--quick") != std::string::npos);
  CHECK(!std::filesystem::exists(ws.dir() / "o"));

  // The group's flags before the report's name (-q) and after it (--out), as for stability.
  const auto good = ws.run("report -q accuracy --section edmd_one_bead --no-figures --out o");
  REQUIRE(good.status == 0);
  CHECK(good.out.find("--full would take about") != std::string::npos);
  CHECK(good.err.empty());  // -q: no progress lines
  const std::string csv = syncseg_test::read_all(ws.dir() / "o" / "edmd_one_bead_work_precision.csv");
  CHECK(syncseg_test::data_rows(csv).size() == 1 + 3 * 5);  // the column row, 3 drives x 5 tc
  CHECK(!std::filesystem::exists(ws.dir() / "o" / "edmd_one_bead_work_precision.png"));
  CHECK(!std::filesystem::exists(ws.dir() / "o" / "edmd_energy_work_precision.csv"));
}
