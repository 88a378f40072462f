"""syncseg: segregation by phase synchronization of beads between vibrated plates.

The C++ libraries of the syncseg toolkit as Python calls (their own options and results,
not the command line's). Units: lengths in bead diameters, time in the unit where g = 980
(seconds for 1 cm beads); Gamma (plate amplitude) in bead diameters, f in 1/time unit,
phases in radians.

    window(eps=0.5, H=0.5, f=50)      the PS windows in Gamma at three levels
    orbit(gamma, ...)                 every period-1 orbit at one Gamma
    window_map(values, axis=...)      the windows over f, H, g or eps (numpy arrays)
    closed_forms(eps, H)              the paper's closed-form window
    bounce(gamma=..., ...)            one-bead runs: impacts and altitudes as arrays
    load_scene(path), Simulation(...) the many-bead bilayer, its observers' data as arrays

Bad input raises ValueError with the message `syncseg` prints; long calls release the
GIL and stop on Ctrl-C (KeyboardInterrupt).
"""

from ._syncseg import (  # noqa: F401
    AttractorInterval,
    ClosedFormWindow,
    GammaInterval,
    Multipliers,
    Orbit,
    OrbitInfo,
    OrbitSet,
    Scene,
    Simulation,
    WindowEnd,
    WindowMap,
    WindowResult,
    __version__,
    bounce,
    closed_forms,
    load_scene,
    orbit,
    window,
    window_map,
)

__all__ = [
    "AttractorInterval", "ClosedFormWindow", "GammaInterval", "Multipliers", "Orbit", "OrbitInfo",
    "OrbitSet", "Scene", "Simulation", "WindowEnd", "WindowMap", "WindowResult", "bounce",
    "closed_forms", "load_scene", "orbit", "window", "window_map",
]
