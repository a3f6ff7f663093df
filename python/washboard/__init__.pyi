"""Type hints of the washboard package (SI units: m, s, kg, N, rad)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np
import numpy.typing as npt

Source = Union[Mapping[str, Any], str, os.PathLike[str]]
PathLike = Union[str, os.PathLike[str]]

class ScenarioError(ValueError):
    """A bad scenario or sweep (the CLI's exit code 2); the message names the field path."""

    path: str
    """The dotted field path alone, e.g. `vehicle.suspension.stiffness` or `axes[0].n`."""

class RunError(RuntimeError):
    """A study that failed while running (the CLI's exit code 1)."""

class Result:
    """A finished study: the summary and NumPy arrays where the study has them."""

    summary: Dict[str, Any]
    """The full summary.json (elapsed_s [s], groups, the study's fields)."""
    out_dir: Optional[str]
    """The output folder, None when run without `out`."""
    amplitudes: Optional[npt.NDArray[np.float64]]
    """multipass: (K+1, H) harmonic amplitudes after k vehicles, normalised by the initial base [-]."""
    phases: Optional[npt.NDArray[np.float64]]
    """multipass: (K+1, H) phases [rad]."""
    road_x: Optional[npt.NDArray[np.float64]]
    """multipass: positions of the final road's samples [m]."""
    road_u: Optional[npt.NDArray[np.float64]]
    """multipass: elevations of the final road [m]."""
    per_pass: Dict[str, npt.NDArray[np.float64]]
    """multipass: (K,) arrays: V [-], delta_eps [rad], laps, residual [-], steps, events,
    dynamic_load_coefficient [-], min_contact_force [N], untracked_fraction [-]."""
    values: Optional[npt.NDArray[np.float64]]
    """map: (ny, nx) values of the mapped quantity."""
    x: Optional[npt.NDArray[np.float64]]
    """map: the x axis' group values [-]."""
    y: Optional[npt.NDArray[np.float64]]
    """map: the y axis' group values [-]."""
    @property
    def study(self) -> str: ...

class SweepResult:
    """A finished sweep (or shard)."""

    dir: str
    table: Optional[str]
    total: int
    selected: int
    skipped: int
    failed: int
    missing: int
    def rows(self) -> List[Dict[str, str]]: ...

def run(
    scenario: Source,
    out: Optional[PathLike] = None,
    *,
    overrides: Optional[Mapping[str, Any]] = None,
    allow_outside_paths: bool = False,
) -> Result:
    """Runs a scenario like `washboard run`; raises ScenarioError or RunError."""

def check(
    scenario: Source,
    *,
    overrides: Optional[Mapping[str, Any]] = None,
    allow_outside_paths: bool = False,
) -> Dict[str, Any]:
    """Validates a scenario like `washboard check`: {"study", "name", "groups"}."""

def sweep(
    sweep: Source,
    out: Optional[PathLike] = None,
    *,
    jobs: Optional[int] = None,
    shard: Optional[str] = None,
    client: Any = None,
    allow_outside_paths: bool = False,
) -> SweepResult:
    """Runs a sweep like `washboard sweep`, on threads or (client) one Dask task per case."""

def merge(directory: PathLike) -> SweepResult:
    """Builds sweep.csv from a sweep folder's cases like `washboard merge`."""
