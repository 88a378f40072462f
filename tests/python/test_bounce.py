# bounce(): the same impacts and altitudes as `syncseg bounce` (both core::run_ensemble),
# compared at full precision.
import numpy as np

import syncseg
from conftest import read_csv


def test_bounce_equals_the_cli_impacts_and_altitudes(cli, tmp_path):
    cli("bounce", "--gamma", 0.1, "--beads", 3, "--periods", 5, "--transient", 2, "--seed", 4, "--samples", 3,
        "--observe", "impacts,altitude", "--out", tmp_path, "-q")
    ours = syncseg.bounce(gamma=0.1, beads=3, recorded_periods=5, transient_periods=2, seed=4, samples_per_period=3)
    rows = [r for r in read_csv(tmp_path / "impacts.csv") if r["kind"] == "impact"]
    imp = ours["impacts"]
    assert len(imp["time"]) == len(rows) > 0
    assert list(imp["time"]) == [float(r["t"]) for r in rows]
    assert list(imp["phase"]) == [float(r["phase"]) for r in rows]
    assert list(imp["v_after"]) == [float(r["v_after"]) for r in rows]
    assert list(imp["bead"]) == [int(r["bead"]) for r in rows]
    assert list(imp["plate"]) == [0 if r["plate"] == "bottom" else 1 for r in rows]
    alt = read_csv(tmp_path / "altitude.csv")
    assert list(ours["altitudes"]["z"]) == [float(r["z"]) for r in alt]
    assert list(ours["altitudes"]["time"]) == [float(r["t"]) for r in alt]


def test_bounce_impacts_obey_the_restitution_law():
    ours = syncseg.bounce(gamma=0.1, eps=[0.5, 0.8], species=["A", "B"], beads=2, recorded_periods=10)
    imp = ours["impacts"]
    eps = np.where(imp["species"] == 0, 0.5, 0.8)
    u = imp["plate_velocity"]
    # v_after - u = -eps (v_before - u), to rounding of velocities ~100 bead diameters per time unit.
    assert np.allclose(imp["v_after"] - u, -eps * (imp["v_before"] - u), rtol=0, atol=1e-10)
