"""The Fig. 7 grid of a `syncseg phase-diagram` sweep as Markdown tables, for the README.

One table per (area fraction, H) bilayer of phase_diagram.csv: a row per Gamma, a column per f,
each cell the point's verdict (S segregated, M mixed, U undecided), its segregated runs of all,
S/S_relabelled (mean over seeds) and the predicted region at the chosen level (all, A, B, -);
then the points where the simulated verdict and the chosen level's prediction disagree, under
the strict rule and the paper's.

    python3 data/python/fig7_grid.py OUT/phase_diagram.csv [stable|unique|attractor|closed]
"""
import csv
import sys
from collections import defaultdict

VERDICT = {"segregated": "S", "mixed": "M", "undecided": "U"}
REGION = {"all": "all", "only_A": "A", "only_B": "B", "none": "-", "": "?"}
LEVELS = ("stable", "unique", "attractor", "closed")


def read_points(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def number(text):
    return f"{float(text):g}"


def grid_table(points, level):
    fs = sorted({float(p["f"]) for p in points})
    gammas = sorted({float(p["gamma"]) for p in points}, reverse=True)
    cell = {(float(p["f"]), float(p["gamma"])): p for p in points}
    lines = ["| Γ \\ f | " + " | ".join(f"{f:g}" for f in fs) + " |",
             "|---|" + "---|" * len(fs)]
    for g in gammas:
        row = []
        for f in fs:
            p = cell.get((f, g))
            if p is None:
                row.append("")
                continue
            row.append(f"{VERDICT[p['verdict']]} {p['segregated_runs']}/{p['runs']} "
                       f"{float(p['ratio_mean']):.2f} {REGION[p['region_' + level]]}")
        lines.append(f"| {g:g} | " + " | ".join(row) + " |")
    return lines


def disagreements(points, level):
    lines = []
    for rule in ("strict", "paper"):
        wrong = [p for p in points if p[f"agrees_{rule}_{level}"] == "no"]
        judged = [p for p in points if p[f"agrees_{rule}_{level}"] in ("yes", "no")]
        names = ", ".join(f"({number(p['f'])}, {number(p['gamma'])}) {p['verdict']} "
                          f"predicted {p[f'{rule}_{level}']}" for p in wrong)
        lines.append(f"- {rule} rule, {level} level: {len(judged) - len(wrong)} of {len(judged)} "
                     f"judged points agree" + (f"; not: {names}" if names else ""))
    return lines


def main():
    if len(sys.argv) not in (2, 3) or (len(sys.argv) == 3 and sys.argv[2] not in LEVELS):
        sys.exit(f"usage: {sys.argv[0]} phase_diagram.csv [{'|'.join(LEVELS)}]")
    level = sys.argv[2] if len(sys.argv) == 3 else "unique"
    bilayers = defaultdict(list)
    for p in read_points(sys.argv[1]):
        bilayers[(p["area_fraction"], p["H"])].append(p)
    for (phi, h), points in sorted(bilayers.items()):
        print(f"area fraction {float(phi):.4g}, H = {number(h)}; cell: verdict, segregated runs, "
              f"S/S_relabelled, predicted region ({level} level)\n")
        print("\n".join(grid_table(points, level)))
        print()
        print("\n".join(disagreements(points, level)))
        print()


if __name__ == "__main__":
    main()
