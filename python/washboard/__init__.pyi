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
    wavelength: Optional[float]
    """The profile's base wavelength λ [m]; harmonic j has wavelength λ/j."""
    waveform: Dict[str, npt.NDArray[np.float64]]
    """steady_state: `x` [m] and the normalised tyre force [-] of numeric, hb1, mhb, linear."""
    grid: Dict[str, npt.NDArray[np.float64]]
    """hb_validation: (ny, nx) array per column of validation.csv."""
    values: Optional[npt.NDArray[np.float64]]
    """map: (ny, nx) values of the mapped quantity."""
    x: Optional[npt.NDArray[np.float64]]
    """map, hb_validation: the x axis' group values [-]."""
    y: Optional[npt.NDArray[np.float64]]
    """map, hb_validation: the y axis' group values [-]."""
    @property
    def study(self) -> str: ...
    @property
    def harmonics(self) -> int: ...
    @property
    def wavelengths(self) -> Optional[npt.NDArray[np.float64]]:
        """multipass: wavelength λ/j [m] of harmonic j = 1 … H."""
    @property
    def passes(self) -> Any:
        """multipass: passes.csv as a pandas DataFrame (NumPy record array without pandas)."""
    @property
    def cascade(self) -> Any:
        """multipass: cascade.csv as a DataFrame (record array without pandas)."""
    @property
    def spectrum(self) -> Any:
        """multipass: spectrum.csv as a DataFrame (record array without pandas)."""
    def to_xarray(self) -> Any:
        """multipass: an xarray.Dataset over vehicle and wavelength [m]; needs xarray."""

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
    def to_dataframe(self) -> Any:
        """sweep.csv with numeric dtypes (a NumPy record array without pandas)."""
    def case(self, case_id: str) -> Result:
        """The Result of case `case_id` (sweep.csv's `case` column)."""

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
