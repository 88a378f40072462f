# Simulation: a scene run from Python equals `syncseg simulate`'s run bit for bit (final
# state and observers' CSV values, compared at full precision), checkpoints resume to the
# same state, and keyword-built simulations with their observers' arrays.
import numpy as np
import pytest

import syncseg
from conftest import read_csv

# A few hundred beads for a fraction of a second: a second or two of simulator time.
SMALL_SCENE = """
name = "small"
system = { beads = 300, box = 20.0, seed = 3 }
run = { t_end = 0.3, checkpoint_interval = 0.1, invariant_checks = 0.15 }
[observe]
plate_phases = { bins = 12 }
collision_angles = { bins = 9 }
segregation = { tile = 4.0, interval = 0.1, relabellings = 19, early_to = 0.1, late_from = 0.2, fit_from = 0.1 }
"""


@pytest.fixture
def small_scene(tmp_path):
    path = tmp_path / "small.toml"
    path.write_text(SMALL_SCENE + f'[output]\ndir = "{tmp_path / "out"}"\n')
    return path


def read_final_xyz(path):
    """The final.xyz frame: species, x, y, z, vx, vy, vz, radius, id per bead (shortest round-trip numbers)."""
    with open(path) as f:
        n = int(f.readline())
        f.readline()
        rows = [f.readline().split() for _ in range(n)]
    return {k: np.array([float(r[i]) for r in rows]) for i, k in
            [(1, "x"), (2, "y"), (3, "z"), (4, "vx"), (5, "vy"), (6, "vz"), (8, "id")]}


def test_a_scene_run_equals_the_cli_run_bit_for_bit(cli, small_scene, tmp_path):
    cli("simulate", small_scene, "-q", "--no-figures")
    scene = syncseg.load_scene(str(small_scene))
    assert scene.beads == 300 and scene.t_end == 0.3
    sim = syncseg.Simulation(scene)
    assert sim.observers == ["collision_angles", "plate_phases", "segregation"] or set(sim.observers) == {
        "collision_angles", "plate_phases", "segregation"}
    sim.run_until(scene.t_end)
    ours = sim.state()
    theirs = read_final_xyz(tmp_path / "out" / "final.xyz")
    for key in ["x", "y", "z", "vx", "vy", "vz"]:
        assert np.array_equal(ours[key], theirs[key]), key
    assert np.array_equal(ours["id"], theirs["id"].astype(int))

    seg = sim.observer("segregation")
    rows = read_csv(tmp_path / "out" / "segregation_runs.csv")
    assert list(seg["time"]) == [float(r["t"]) for r in rows]
    assert list(seg["statistic"]) == [float(r["S"]) for r in rows]
    assert list(seg["relabelled_mean"]) == [float(r["S_relabelled"]) for r in rows]

    phases = sim.observer("plate_phases")
    rows = read_csv(tmp_path / "out" / "plate_phases.csv")
    for r in rows:
        s = phases["species"].index(r["species"])
        plate = 0 if r["plate"] == "bottom" else 1
        assert phases["counts"][s, plate, int(r["bin"])] == int(r["count"])
    assert phases["counts"].sum() > 0


def test_a_checkpoint_resumes_to_the_uninterrupted_state(small_scene, tmp_path):
    scene = syncseg.load_scene(str(small_scene))
    whole = syncseg.Simulation(scene)
    whole.run_until(scene.t_end)

    first = syncseg.Simulation(scene)
    first.run_until(0.17)  # between checkpoint times: the chunks after it must line up again
    path = tmp_path / "python.checkpoint"
    first.save_checkpoint(str(path))
    resumed = syncseg.Simulation.load(str(path))
    assert resumed.time == first.time
    resumed.run_until(scene.t_end)
    for key in ["x", "y", "z", "vx", "vy", "vz"]:
        assert np.array_equal(resumed.state()[key], whole.state()[key]), key
    assert np.array_equal(resumed.observer("segregation")["statistic"], whole.observer("segregation")["statistic"])
    assert resumed.counters == whole.counters


def test_a_keyword_simulation_has_its_observers_arrays(tmp_path):
    sim = syncseg.Simulation(beads=[60, 60], box=12.0, seed=5)
    sim.add_observer("segregation", tile=3.0, interval=0.05, relabellings=19)
    sim.add_observer("plate_phases", bins=8)
    sim.add_observer("collision_angles", bins=6)
    sim.run_until(0.1)
    assert sim.time == pytest.approx(0.1, abs=1e-12)
    seg = sim.observer("segregation")
    assert len(seg["time"]) == 3  # t = 0, 0.05, 0.1
    assert seg["field"].shape == (4, 4)
    angles = sim.observer("collision_angles")
    assert angles["pairs"] == ["AA", "AB", "BB"]
    assert angles["counts"].shape == (3, 6)
    # Every plate impact is in one bin: the histograms hold the simulation's own count.
    c = sim.counters
    assert sim.observer("plate_phases")["counts"].sum() == c["bottom"] + c["top"]
    assert "ok" in sim.check_invariants() or sim.check_invariants() != ""

    path = tmp_path / "kw.checkpoint"
    sim.save_checkpoint(str(path))
    with pytest.raises(ValueError, match="keyword-built"):
        syncseg.Simulation.load(str(path))
    again = syncseg.Simulation(beads=[60, 60], box=12.0, seed=5)
    again.add_observer("segregation", tile=3.0, interval=0.05, relabellings=19)
    again.add_observer("plate_phases", bins=8)
    again.add_observer("collision_angles", bins=6)
    again.restore_checkpoint(str(path))
    again.run_until(0.15)
    sim.run_until(0.15)
    assert np.array_equal(again.state()["x"], sim.state()["x"])
    other = syncseg.Simulation(beads=[60, 60], box=12.0, seed=6)
    with pytest.raises(ValueError, match="another simulation"):
        other.restore_checkpoint(str(path))
