"""Cross-check of the unique-attractor census (`syncseg report --full accuracy`'s
attractor_census.csv) by an independent route: `syncseg bounce`, core's ensemble of 400 beads
run in 256 pieces each (every piece boundary re-rounds the flight, so a motion that only an
uninterrupted run keeps does not survive it), 500 periods of transient, 16 recorded.

A census point is "robust" when bounce leaves beads off the period-1 orbit: more or fewer
than 2 impacts per bead per period (one on each plate), or a spread of the final bottom
phases. Every census point with a start off the primary is checked, and 40 points the
census calls unique (seeded sample).

    python3 data/python/census_against_bounce.py CENSUS.csv SYNCSEG OUT.csv
"""
import csv
import random
import re
import subprocess
import sys
import tempfile
from collections import defaultdict

# Rounding-size spread of a locked layer's phases (the census's own orbits agree to ~1e-15 rad).
LOCKED_PHASE_SPREAD = 1e-9


def census_points(path):
    counts = defaultdict(dict)
    with open(path) as f:
        for row in csv.DictReader(line for line in f if not line.startswith("#")):
            counts[float(row["gamma"])][row["distribution"]] = int(row["off_primary"])
    return counts


def bounce(program, gamma, folder):
    done = subprocess.run([program, "bounce", "--gamma", repr(gamma), "--eps", "0.5", "--beads", "400",
                           "--periods", "16", "--transient", "500", "--out", folder],
                          capture_output=True, text=True, check=True)
    found = re.search(r"final phase spread (\S+) rad .*; (\S+) impacts per bead per period", done.stdout)
    return float(found.group(2)), float(found.group(1))


def main(census_csv, program, out_csv):
    counts = census_points(census_csv)
    holes = [g for g in sorted(counts) if sum(counts[g].values()) > 0]
    unique = sorted(random.Random(1).sample([g for g in sorted(counts) if sum(counts[g].values()) == 0], 40))
    robust = {True: 0, False: 0}
    with open(out_csv, "w") as out, tempfile.TemporaryDirectory() as folder:
        out.write("# check = census points against syncseg bounce (400 beads, 256 pieces each, 500 + 16 periods)\n")
        out.write("# species = A (eps = 0.5), f = 50, H = 0.5, g = 980\n")
        out.write("gamma,census_off_primary,bounce_impacts_per_bead_per_period,bounce_final_phase_spread_rad,bounce_off\n")
        for gamma in holes + unique:
            rate, spread = bounce(program, gamma, folder)
            off = abs(rate - 2.0) > 5e-4 or spread > LOCKED_PHASE_SPREAD  # the rate is printed to 3 decimals
            census_off = sum(counts[gamma].values())
            if census_off > 0:
                robust[off] += 1
            out.write(f"{gamma!r},{census_off},{rate},{spread},{int(off)}\n")
            if census_off == 0 and off:
                print(f"census unique, bounce off: Gamma = {gamma!r}")
    print(f"{len(holes)} census holes: {robust[True]} off the primary in bounce too, {robust[False]} not (fragile); "
          f"{len(unique)} census-unique points checked")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
