#!/usr/bin/env python3
"""Fig. 3 and a window map with the syncseg Python module, notebook style.

Run:  PYTHONPATH=build/tools/python python3 data/python/fig3_and_window_map.py out/python
Writes fig3.png (the plate phases at the impacts of beads A against Gamma, with the
predicted PS window) and window_map.png (the windows of A and B over f) into the folder.
Units: Gamma in bead diameters, f in 1/time unit (Hz for 1 cm beads), phases in rad.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt
import numpy as np

import syncseg

out = sys.argv[1] if len(sys.argv) > 1 else "out/python"
os.makedirs(out, exist_ok=True)

# --- Fig. 3: for each Gamma, beads of species A from spread-out starts, their impact phases
# after a transient (a coarser sweep than `syncseg fig3` scene's, to stay quick).
gammas = np.linspace(0.01, 0.3, 30)
bottom, top = [], []
for gamma in gammas:
    run = syncseg.bounce(gamma=gamma, eps=[0.5], beads=4, transient_periods=60, recorded_periods=4, seed=1)
    imp = run["impacts"]
    bottom.append(imp["phase"][imp["plate"] == 0])
    top.append(imp["phase"][imp["plate"] == 1])

window = syncseg.window(eps=0.5, H=0.5, f=50, attractor=False)
fig, ax = plt.subplots(figsize=(8, 5))
for gamma, b, t in zip(gammas, bottom, top):
    ax.plot(np.full(len(b), gamma), b, ".", color="black", ms=2)
    ax.plot(np.full(len(t), gamma), t, ".", color="gray", ms=2)
for u in window.unique:
    ax.axvspan(u.low.gamma, u.high.gamma, color="tab:green", alpha=0.15, label="unique period-1 (predicted)")
ax.set_xlabel("Γ (bead diameters)")
ax.set_ylabel("plate phase at impact ωt (rad)")
ax.set_ylim(0, 2 * np.pi)
ax.set_title("Fig. 3: impacts of beads A (ε = 0.5), f = 50, H = 0.5 (black bottom, gray top)")
ax.legend(loc="upper right")
fig.savefig(os.path.join(out, "fig3.png"), dpi=100)
plt.close(fig)

# --- A window map: the PS windows of A (ε 0.5) and B (ε 0.8) over f, with the closed forms.
freqs = np.linspace(20.0, 100.0, 9)
m = syncseg.window_map(freqs, axis="f", eps=[0.5, 0.8], species=["A", "B"])
fig, ax = plt.subplots(figsize=(8, 5))
for j, (name, colour) in enumerate(zip(m.species, ["tab:blue", "tab:orange"])):
    ax.fill_between(m.values, m.unique_low[j], m.unique_high[j], color=colour, alpha=0.3,
                    label=f"{name}: unique period-1 window")
    ax.plot(m.values, m.closed_min[j], "--", color=colour, lw=1, label=f"{name}: closed forms")
    ax.plot(m.values, m.closed_max[j], "--", color=colour, lw=1)
ax.set_xlabel("f (1/time unit)")
ax.set_ylabel("Γ (bead diameters)")
ax.set_title("PS windows over f (H = 0.5, g = 980)")
ax.legend()
fig.savefig(os.path.join(out, "window_map.png"), dpi=100)
plt.close(fig)

print(window.report())
print(m.report())
print(f"wrote {os.path.join(out, 'fig3.png')} and {os.path.join(out, 'window_map.png')}")
