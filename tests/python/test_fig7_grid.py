"""data/python/fig7_grid.py: the Fig. 7 grid tables from a phase_diagram.csv built from chosen
points (known answers: the cells and the agreement counts are set by the rows written here)."""
import os
import subprocess
import sys

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "data", "python", "fig7_grid.py")
LEVELS = ("stable", "unique", "attractor", "closed")


def point(f, gamma, verdict, segregated, ratio, region, paper, strict, agrees_paper, agrees_strict):
    row = {"f": f, "gamma": gamma, "area_fraction": 0.68, "H": 0.5, "runs": 3, "segregated_runs": segregated,
           "verdict": verdict, "ratio_mean": ratio}
    for level in LEVELS:
        row.update({f"region_{level}": region, f"paper_{level}": paper, f"strict_{level}": strict,
                    f"agrees_paper_{level}": agrees_paper, f"agrees_strict_{level}": agrees_strict})
    return row


def write_points(path, rows):
    header = list(rows[0])
    with open(path, "w") as out:
        out.write("# program = test\n# units = none\n")
        out.write(",".join(header) + "\n")
        for row in rows:
            out.write(",".join(str(row[key]) for key in header) + "\n")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *map(str, args)], capture_output=True, text=True)


def test_cells_and_agreement_counts(tmp_path):
    rows = [point(50, 0.1, "segregated", 3, 3.5, "all", "segregated", "segregated", "yes", "yes"),
            point(50, 0.2, "mixed", 0, 1.2, "only_A", "segregated", "open", "no", ""),
            point(100, 0.1, "undecided", 1, 1.9, "all", "segregated", "segregated", "", ""),
            point(100, 0.2, "mixed", 0, 1.04, "none", "mixed", "mixed", "yes", "yes")]
    path = tmp_path / "phase_diagram.csv"
    write_points(path, rows)
    done = run(path, "attractor")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert "| Γ \\ f | 50 | 100 |" in lines
    # Rows from the largest Γ down, as the figure's axis reads.
    assert lines.index("| 0.2 | M 0/3 1.20 A | M 0/3 1.04 - |") < lines.index("| 0.1 | S 3/3 3.50 all | U 1/3 1.90 all |")
    assert "- strict rule, attractor level: 2 of 2 judged points agree" in lines
    assert ("- paper rule, attractor level: 2 of 3 judged points agree; not: (50, 0.2) mixed predicted segregated"
            in lines)


def test_refuses_an_unknown_level(tmp_path):
    done = run(tmp_path / "none.csv", "exact")
    assert done.returncode != 0
    assert "stable|unique|attractor|closed" in done.stderr
