"""data/python/fig7_other_pieces.py on the committed paper-size sweep: its strict-rule tally at
the primary orbit's unique level equals the sweep's own (C++) `agrees_strict_unique` column,
and every point it moves into PS lies in a stable piece that `orbit` confirms at that Γ."""
import csv
import os
import re
import subprocess
import sys

import syncseg

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SCRIPT = os.path.join(ROOT, "data", "python", "fig7_other_pieces.py")
SWEEP = os.path.join(ROOT, "data", "reference", "fig7_paper", "phase_diagram.csv")
RESTITUTION = {"A": 0.5, "B": 0.8}  # data/scenes/fig7_paper.toml


def test_primary_tally_equals_the_sweeps_and_moved_points_are_stable():
    done = subprocess.run([sys.executable, SCRIPT, SWEEP], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    primary = re.search(r"primary: (\d+) of (\d+) points agree", done.stdout)
    assert primary and re.search(r"any piece: (\d+) of (\d+) points agree", done.stdout)
    with open(SWEEP) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    agree = sum(r["agrees_strict_unique"] == "yes" for r in rows)
    decided = sum(r["agrees_strict_unique"] in ("yes", "no") for r in rows)
    assert (int(primary.group(1)), int(primary.group(2))) == (agree, decided)

    moved = re.findall(r"f = ([\d.]+), Γ = ([\d.]+): in PS (.+?) -> (.+?);", done.stdout)
    assert moved
    for f, gamma, before, after in moved:
        gained = set(after.split(", ")) - set(before.split(", "))
        for name in gained:
            found = syncseg.orbit(float(gamma), eps=RESTITUTION[name], f=float(f))
            assert found.stable_count == 1, (f, gamma, name)
