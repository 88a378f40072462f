# window(), orbit(), window_map(), closed_forms(): the same numbers as the C++ API through
# `syncseg window --json` (another route to the same calls), consistency between the calls,
# and the closed forms against the paper's formulas computed here.
import json
import math

import numpy as np
import pytest

import syncseg

# The CLI's JSON keeps 17 significant digits (shortest round trip): values compare exactly.


def cli_window(cli, *flags):
    return json.loads(cli("window", "--json", "-q", *flags).stdout)["species"][0]


def test_window_equals_the_cli_window(cli):
    ours = syncseg.window(eps=0.5, H=0.5, f=50, attractor=False)
    theirs = cli_window(cli, "--eps", 0.5, "--H", 0.5, "--f", 50, "--no-attractor")
    assert ours.stable is not None
    assert ours.stable.low.gamma == theirs["stable"]["low"]["gamma"]
    assert ours.stable.high.gamma == theirs["stable"]["high"]["gamma"]
    assert ours.stable.low.kind == theirs["stable"]["low"]["kind"]
    assert len(ours.unique) == len(theirs["unique"])
    for mine, other in zip(ours.unique, theirs["unique"]):
        assert mine.low.gamma == other["low"]["gamma"]
        assert mine.high.gamma == other["high"]["gamma"]
    assert ours.closed.gamma_min == theirs["closed_form"]["gamma_min"]
    assert ours.error == theirs["error"]
    assert ours.attractor is None


def test_window_attractor_level_equals_the_cli(cli, tmp_path):
    # A coarse basin check keeps this to a fraction of a second; the CLI reads it from a scene.
    scene = tmp_path / "coarse.toml"
    scene.write_text("[attractor]\nvelocity_samples = 3\nphase_samples = 3\nprobe_step = 0.02\nresolution = 0.005\n")
    ours = syncseg.window(eps=0.5, velocity_samples=3, phase_samples=3, probe_step=0.02, resolution=0.005)
    theirs = cli_window(cli, scene)["attractor"]
    assert theirs["enabled"] and ours.attractor is not None
    assert [(a.low, a.high) for a in ours.attractor] == [(a["low"], a["high"]) for a in theirs["intervals"]]
    assert ours.basin_checks == theirs["basin_checks"]


def test_other_stable_pieces_are_stable_orbits_the_levels_leave_out():
    # At f = 30, B's family restabilises past a period-doubling gap (0.0574 .. 0.0775).
    w = syncseg.window(eps=0.8, f=30, attractor=False)
    assert len(w.other_stable) >= 1
    piece = w.other_stable[0]
    assert w.stable.high.gamma < piece.low.gamma
    inside = 0.5 * (piece.low.gamma + piece.high.gamma)
    assert syncseg.orbit(inside, eps=0.8, f=30).stable_count == 1
    assert syncseg.orbit(0.5 * (w.stable.high.gamma + piece.low.gamma), eps=0.8, f=30).stable_count == 0
    assert all(u.high.gamma <= piece.low.gamma for u in w.unique)  # no level counts it


def test_window_ends_carry_their_orbit_and_multipliers():
    w = syncseg.window(eps=0.5, attractor=False)
    low = w.stable.low
    assert low.kind == "fold"
    assert low.orbit.gamma == pytest.approx(low.gamma, rel=1e-12)
    # At a fold one multiplier is +1 (to the bracket's precision) and det D = eps^4.
    assert max(abs(l) for l in low.multipliers.lambdas) == pytest.approx(1.0, abs=1e-6)
    assert low.multipliers.det == pytest.approx(0.5**4, rel=1e-9)
    assert "stable" in w.report()


def test_closed_forms_are_the_papers_formulas():
    for eps, H in [(0.5, 0.5), (0.8, 0.5), (0.3, 1.7)]:
        c = syncseg.closed_forms(eps=eps, H=H)
        sigma = math.pi * (1 + eps) / (2 * (1 - eps))
        assert c.sigma == pytest.approx(sigma, rel=1e-14)
        assert c.gamma_min == pytest.approx(H / (2 * math.sqrt(1 + sigma**2)), rel=1e-14)
        assert c.gamma_max == pytest.approx(H * math.sqrt(16 * sigma**2 + math.pi**4) / (2 * sigma * (math.pi**2 - 4)),
                                            rel=1e-14)


def test_orbit_finds_the_windows_stable_orbit_inside_the_window():
    w = syncseg.window(eps=0.5, attractor=False)
    gamma = 0.5 * (w.unique[0].low.gamma + w.unique[0].high.gamma)
    found = syncseg.orbit(gamma, eps=0.5)
    stable = [o for o in found.orbits if o.stable and o.admissible]
    assert len(stable) == 1  # the unique period-1 level: exactly one stable admissible orbit
    assert found.stable_count == 1
    assert stable[0].orbit.gamma == pytest.approx(gamma, rel=1e-12)
    assert found.max_residual < 1e-10


def test_window_map_columns_equal_single_windows():
    values = [40.0, 50.0, 60.0]
    m = syncseg.window_map(values, axis="f", eps=[0.5, 0.8], species=["A", "B"])
    assert m.stable_low.shape == (2, 3)
    assert list(m.values) == values
    assert m.species == ["A", "B"]
    for j, eps in enumerate([0.5, 0.8]):
        for k, f in enumerate(values):
            w = syncseg.window(eps=eps, f=f, attractor=False)
            assert m.stable_low[j, k] == w.stable.low.gamma
            assert m.stable_high[j, k] == w.stable.high.gamma
            assert m.closed_min[j, k] == syncseg.closed_forms(eps=eps).gamma_min
    assert np.all(m.stable_low < m.stable_high)
