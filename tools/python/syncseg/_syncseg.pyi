# Type stubs of the compiled module (src/*.cpp). Units: lengths and Gamma in bead
# diameters, time in the unit where g = 980 (s for 1 cm beads), phases in radians.
from typing import Any, Optional, Sequence

import numpy as np
import numpy.typing as npt

__version__: str

class Orbit:
    gamma: float  # Gamma, bead diameters
    phi1: float  # bottom-impact phase, rad
    T1: float  # ascent time, time units
    T2: float  # descent time, time units
    phi2: float  # top-impact phase, rad
    V: float  # incoming velocity at the bottom impact, bead diameters / time unit
    V_top: float
    w1: float
    w2: float
    def report(self) -> str: ...

class Multipliers:
    lambdas: list[complex]
    trace: float
    det: float
    max_modulus: float
    condition: list[float]
    margin: float
    stable: bool
    def report(self) -> str: ...

class WindowEnd:
    gamma: float  # bead diameters
    error: float  # bound on the error in Gamma
    kind: str  # fold, pitchfork, period_doubling, grazing, grazing_impact, other_branch_fold, range_end, none
    other_orbit: bool
    orbit: Orbit
    multipliers: Multipliers
    def describe(self) -> str: ...

class GammaInterval:
    low: WindowEnd
    high: WindowEnd
    width: float

class AttractorInterval:
    low: float
    high: float
    resolution: float
    low_reason: str
    high_reason: str

class ClosedFormWindow:
    sigma: float
    gamma_min: float
    gamma_max: float

class WindowResult:
    species: str
    eps: float
    stable: Optional[GammaInterval]
    unique: list[GammaInterval]
    other_stable: list[GammaInterval]
    attractor: Optional[list[AttractorInterval]]
    basin_checks: int
    closed: ClosedFormWindow
    error: float
    max_error: float
    orbit_evaluations: int
    def report(self) -> str: ...

def window(eps: float = 0.5, H: float = 0.5, f: float = 50.0, g: float = 980.0, gamma_low: float = 1e-4,
           gamma_high: float = 1.0, grid: int = 4096, max_gamma_step: float = 5e-3,
           parameter_tolerance: float = 1e-15, attractor: bool = True, velocity_samples: int = 8,
           phase_samples: int = 8, probe_step: float = 2.5e-3, resolution: float = 5e-4) -> WindowResult:
    """PS windows of one species at three levels; eps in [0, 1), H and Gamma in bead diameters, f in
    1/time unit, g in bead diameters / time unit^2. ValueError with `syncseg window`'s message."""

class OrbitInfo:
    orbit: Orbit
    multipliers: Multipliers
    stable: bool
    admissible: bool
    residual: float
    recovery_time: float  # time units
    symmetric_line: bool

class OrbitSet:
    gamma: float
    orbits: list[OrbitInfo]
    max_residual: float
    admissible_count: int
    stable_count: int
    def report(self) -> str: ...

def orbit(gamma: float, eps: float = 0.5, H: float = 0.5, f: float = 50.0, g: float = 980.0, grid: int = 2048,
          time_tolerance: float = 1e-15, edge: float = 1e-9, polish: bool = True) -> OrbitSet:
    """Every period-1 orbit at amplitude gamma (bead diameters)."""

class WindowMap:
    axis: str
    values: npt.NDArray[np.float64]
    species: list[str]
    stable_low: npt.NDArray[np.float64]  # (species, points), Gamma in bead diameters, NaN: none
    stable_high: npt.NDArray[np.float64]
    unique_low: npt.NDArray[np.float64]
    unique_high: npt.NDArray[np.float64]
    closed_min: npt.NDArray[np.float64]
    closed_max: npt.NDArray[np.float64]
    max_error: float
    def report(self) -> str: ...

def window_map(values: Sequence[float] | npt.ArrayLike, axis: str = "frequency", eps: Sequence[float] = (0.5, 0.8),
               species: Sequence[str] = ("A", "B"), H: float = 0.5, f: float = 50.0, g: float = 980.0,
               gamma_low: float = 1e-4, gamma_high: float = 1.0, grid: int = 4096) -> WindowMap:
    """The windows over frequency (f), H, gravity (g) or restitution (eps)."""

def closed_forms(eps: float = 0.5, H: float = 0.5) -> ClosedFormWindow:
    """The paper's closed-form window (the g = 0 limit); H and Gamma in bead diameters."""

def bounce(gamma: float = 0.1, f: float = 50.0, H: float = 0.5, g: float = 980.0, eps: Sequence[float] = (0.5,),
           species: Sequence[str] = ("A",), beads: int = 1, seed: int = 1, initial_speed: float = 30.0,
           transient_periods: int = 0, recorded_periods: int = 1, samples_per_period: int = 0) -> dict[str, Any]:
    """One-bead runs: {'impacts': {bead, species, time, phase, plate, v_before, v_after, plate_velocity},
    'altitudes': {bead, time, z}, 'species', 'period'}, numpy arrays."""

class Scene:
    name: str
    file: str
    t_end: float  # time units
    runs: int
    checkpoint_interval: float
    beads: int
    species: list[str]
    fingerprint: str

def load_scene(path: str) -> Scene:
    """A `syncseg simulate` scene, read and checked as the CLI reads it."""

class Simulation:
    observers: list[str]
    counters: dict[str, int]
    time: float  # time units
    beads: int
    scene_file: Optional[str]
    # Keywords: a `syncseg simulate` scene's keys; None is the key's default (in brackets).
    def __init__(self, scene: Scene = ..., beads: Optional[Sequence[int]] = None,  # (1568, 1568): system.beads 3136 shared
                 species: Sequence[str] = ("A", "B"),
                 eps: Optional[Sequence[float]] = None,  # (0.5, 0.8)
                 pairs: Optional[Sequence[Sequence[float]]] = None,  # ((0.5, 0.7), (0.7, 0.8))
                 gamma: Optional[float] = None,  # 0.1 bead diameters
                 f: Optional[float] = None,  # 50 per time unit
                 H: Optional[float] = None,  # 0.5 bead diameters
                 g: Optional[float] = None,  # 980
                 box: Optional[float] = None,  # 60 bead diameters
                 tc: Optional[float] = None,  # 1e-5 time units
                 roughness: Optional[float] = None,  # 0
                 seed: Optional[int] = None,  # 1
                 initial_speed: Optional[float] = None  # 30
                 ) -> None: ...
    def add_observer(self, name: str, **options: Any) -> None: ...
    def run_until(self, t: float) -> None: ...
    def observer(self, name: str) -> dict[str, Any]: ...
    def state(self) -> dict[str, Any]: ...
    def check_invariants(self, tolerance: float = 1e-9) -> str: ...
    def report(self) -> str: ...
    def save_checkpoint(self, path: str) -> None: ...
    def restore_checkpoint(self, path: str) -> None: ...
    @staticmethod
    def load(path: str) -> "Simulation": ...
