"""The strict rule of a `syncseg phase-diagram` sweep at the unique period-1 level, recomputed
with the stable pieces of the period-1 family beyond the primary orbit's (`WindowResult.other_stable`),
which no level of the prediction counts: a species is then in PS where exactly one stable
piece, primary or not, holds Γ. Prints the points whose prediction changes and the strict
rule's agreement both ways (the first equals the sweep's own `agrees_strict_unique` tally).

    PYTHONPATH=build/tools/python python3 data/python/fig7_other_pieces.py OUT/phase_diagram.csv
"""
import csv
import sys

import syncseg


def read(path):
    header = {}
    with open(path) as f:
        lines = f.readlines()
    for line in lines:
        if line.startswith("# ") and " = " in line:
            key, value = line[2:].split(" = ", 1)
            header[key.strip()] = value.split("[")[0].strip()
    rows = list(csv.DictReader(line for line in lines if not line.startswith("#")))
    return header, rows


def species_of(header):
    names = sorted({k.split(".")[1] for k in header if k.startswith("species.") and k.endswith(".restitution")})
    return [(n, float(header[f"species.{n}.restitution"])) for n in names]


def in_ps(f, gamma, eps, H, g, cache):
    key = (f, eps)
    if key not in cache:
        w = syncseg.window(eps=eps, H=H, f=f, g=g, attractor=False)
        pieces = ([(w.stable.low.gamma, w.stable.high.gamma)] if w.stable else []) + \
            [(p.low.gamma, p.high.gamma) for p in w.other_stable]
        cache[key] = ([(u.low.gamma, u.high.gamma) for u in w.unique], pieces)
    unique, pieces = cache[key]
    primary = any(a < gamma < b for a, b in unique)
    any_piece = sum(1 for a, b in pieces if a < gamma < b) == 1
    return primary, any_piece


def main(path):
    header, rows = read(path)
    species = species_of(header)
    H, g = float(header["system.H"]), float(header["system.gravity"])
    cache, tally = {}, {"primary": [0, 0], "any piece": [0, 0]}
    for r in rows:
        f, gamma = float(r["f"]), float(r["gamma"])
        states = [in_ps(f, gamma, eps, H, g, cache) for _, eps in species]
        primary = [s[0] for s in states]
        any_piece = [s[1] for s in states]
        if primary != any_piece:
            def names(flags):
                return ", ".join(n for (n, _), x in zip(species, flags) if x) or "none"
            print(f"f = {f:g}, Γ = {gamma:g}: in PS {names(primary)} -> {names(any_piece)}; "
                  f"simulated {r['verdict']} ({float(r['ratio_mean']):.3g})")
        if r["verdict"] not in ("segregated", "mixed"):
            continue
        for rule, flags in (("primary", primary), ("any piece", any_piece)):
            if all(flags) or not any(flags):
                expected = "segregated" if all(flags) else "mixed"
                tally[rule][0] += expected == r["verdict"]
                tally[rule][1] += 1
    for rule, (agree, decided) in tally.items():
        print(f"strict rule, unique level, {rule}: {agree} of {decided} points agree")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
