"""The result objects: a finished study (:class:`Result`) and a finished sweep
(:class:`SweepResult`)."""

from __future__ import annotations

import csv
import json
import os
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from . import _tables
from ._native import RunError

#: The tables a Result holds, in the native layer's order (a study writes some of them).
TABLES = ("cascade.csv", "passes.csv", "spectrum.csv", "force.csv", "validation.csv")

# Result.per_pass key -> passes.csv column
_PER_PASS = {
    "V": "base_growth_v",
    "delta_eps": "base_phase_change_rad",
    "laps": "laps",
    "residual": "residual",
    "steps": "steps",
    "events": "events",
    "dynamic_load_coefficient": "dynamic_load_coefficient",
    "min_contact_force": "wheel_min_contact_force_n",
    "untracked_fraction": "untracked_fraction",
}


def _array(value: Any) -> Optional[np.ndarray]:
    return None if value is None else np.asarray(value, dtype=np.float64)


class Result:
    """A finished study: its summary, its tables and, where the study has them, NumPy arrays.

    Attributes:
        summary: the full `summary.json` as a dict (`study`, `name`, `description`, `status`,
            `results`, `warnings`, `groups`, `elapsed_s` [s], then the study's own fields).
        out_dir: the output folder, or None when the run had no `out` (its files were removed).
        wavelength: the profile's base wavelength λ [m]; harmonic j has wavelength λ/j.
        amplitudes: multipass: (K+1, H) road harmonic amplitudes A_j after k vehicles, row k,
            normalised by the initial base amplitude [-].
        phases: multipass: (K+1, H) phases φ_j [rad] of u(x) = Σ A_j cos(jΩ_w x + φ_j).
        road_x, road_u: multipass: the final road, positions x [m] and elevations u [m].
        per_pass: multipass: dict of (K,) arrays per vehicle: `V` [-] and `delta_eps` [rad] of
            the base measured each passage; `laps`, `residual` [-], `steps`, `events`,
            `dynamic_load_coefficient` [-], `min_contact_force` [N], `untracked_fraction` [-].
        waveform: steady_state: dict of (n,) arrays over one road period: `x` [m] and the
            normalised tyre force n = F/(c û) [-] of `numeric`, `hb1`, `mhb` and `linear`.
        grid: hb_validation: dict of (ny, nx) arrays, one per column of `validation.csv`
            (`num_a1`, `hb1_err_a1`, `mhb_err_force`, ...), row i at y[i], column j at x[j].
        values: map: (ny, nx) map values (V [-], Δε [rad] or sgn(V − 1)).
        x, y: map and hb_validation: the grid's axes (group values [-]).
    """

    def __init__(
        self,
        summary: Dict[str, Any],
        road_x: Any,
        road_u: Any,
        out_dir: Any,
        tables: Optional[Sequence[Optional[str]]] = None,
        wavelength: Optional[float] = None,
    ) -> None:
        self.summary: Dict[str, Any] = summary
        self.out_dir: Optional[str] = None if out_dir is None else os.fspath(out_dir)
        # The summary's base wavelength (written by the run) wins over one given by the caller.
        harmonics = summary.get("harmonics")
        if isinstance(harmonics, dict) and harmonics.get("base_wavelength_m") is not None:
            wavelength = float(harmonics["base_wavelength_m"])
        self.wavelength: Optional[float] = wavelength
        self.road_x: Optional[np.ndarray] = road_x
        self.road_u: Optional[np.ndarray] = road_u
        texts = list(tables or []) + [None] * len(TABLES)
        self._tables: Dict[str, Optional[_tables.Columns]] = {
            name: _tables.maybe(texts[i]) for i, name in enumerate(TABLES)
        }
        self.amplitudes: Optional[np.ndarray] = None
        self.phases: Optional[np.ndarray] = None
        self.per_pass: Dict[str, np.ndarray] = {}
        self.waveform: Dict[str, np.ndarray] = {}
        self.grid: Dict[str, np.ndarray] = {}
        self._multipass_arrays()
        study = summary.get("study")
        grid_study = study in ("map", "hb_validation")
        self.values: Optional[np.ndarray] = _array(summary.get("values")) if study == "map" else None
        self.x: Optional[np.ndarray] = _array(summary.get("x")) if grid_study else None
        self.y: Optional[np.ndarray] = _array(summary.get("y")) if grid_study else None
        force = self._tables["force.csv"]
        if force is not None:
            self.waveform = _tables.numbers(force)
        validation = self._tables["validation.csv"]
        if validation is not None and self.x is not None and self.y is not None:
            nx, ny = len(self.x), len(self.y)
            self.grid = {
                name: _tables.grid(column, nx, ny)
                for name, column in _tables.numbers(validation).items()
            }

    def _multipass_arrays(self) -> None:
        cascade, passes = self._tables["cascade.csv"], self._tables["passes.csv"]
        if cascade is not None:
            columns = _tables.numbers(cascade)
            h = self.harmonics
            self.amplitudes = np.column_stack([columns[f"A{j}"] for j in range(1, h + 1)])
            self.phases = np.column_stack([columns[f"phi{j}"] for j in range(1, h + 1)])
        if passes is not None:
            columns = _tables.numbers(passes)
            # row 0 of passes.csv is the initial road; the per-pass arrays start at vehicle 1
            for key, column in _PER_PASS.items():
                if column in columns:
                    self.per_pass[key] = columns[column][1:]

    @property
    def study(self) -> str:
        """The study type (`multipass`, `map`, `amplification`, ...)."""
        return str(self.summary["study"])

    @property
    def harmonics(self) -> int:
        """multipass: the number H of tracked harmonics (0 for other studies)."""
        harmonics = self.summary.get("harmonics")
        return int(harmonics["count"]) if isinstance(harmonics, dict) else 0

    @property
    def wavelengths(self) -> Optional[np.ndarray]:
        """multipass: (H,) wavelength λ/j [m] of harmonic j = 1 … H; None without them."""
        if self.wavelength is None or self.harmonics == 0:
            return None
        return self.wavelength / np.arange(1, self.harmonics + 1, dtype=np.float64)

    @property
    def amplitudes_mm(self) -> Optional[np.ndarray]:
        """multipass: (K + 1, H) absolute amplitudes [mm]: `amplitudes` (normalised by the
        initial road's base amplitude) times the summary's `harmonics.reference_amplitude_m`,
        as `cascade.csv`'s `A{j}_mm_at_…` columns; None without them."""
        harmonics = self.summary.get("harmonics")
        reference = harmonics.get("reference_amplitude_m") if isinstance(harmonics, dict) else None
        if self.amplitudes is None or reference is None:
            return None
        return self.amplitudes * float(reference) * 1e3

    def _frame(self, name: str) -> Any:
        columns = self._tables[name]
        return None if columns is None else _tables.frame(columns)

    @property
    def passes(self) -> Any:
        """multipass: `passes.csv` (row 0 the initial road, then one row per vehicle: IRI
        [m/km], RMS [m], settlement [m], forces [N], ...) as a pandas DataFrame, or a NumPy
        record array without pandas; numeric columns float64 (counts int64), `class` text.
        None for other studies."""
        return self._frame("passes.csv")

    @property
    def cascade(self) -> Any:
        """multipass: `cascade.csv` (per vehicle A_j [-], φ_j [rad] and each prediction's) as a
        DataFrame (record array without pandas); None for other studies."""
        return self._frame("cascade.csv")

    @property
    def spectrum(self) -> Any:
        """multipass: `spectrum.csv` (per road state the dominant and most unstable wavelength
        [m] and the third-octave band PSD [m³], columns `psd_<cycles/m>`) as a DataFrame
        (record array without pandas); None for other studies."""
        return self._frame("spectrum.csv")

    def to_xarray(self) -> Any:
        """multipass: an `xarray.Dataset` with dimensions `vehicle` (0 = the initial road …
        K) and `wavelength` [m] (harmonic j at λ/j): `amplitude` [-], `amplitude_mm` [mm] and
        `phase` [rad] of each harmonic, and every numeric column of `passes.csv` over
        `vehicle`.

        Raises:
            ImportError: xarray is not installed (the same data are in `cascade`/`passes`).
            ValueError: the study is not a multipass run.
        """
        try:
            import xarray
        except ImportError:
            raise ImportError(
                "Result.to_xarray() needs xarray, which is not installed: `pip install xarray`, "
                "or use Result.cascade / Result.passes (DataFrames) and Result.amplitudes"
            ) from None
        if self.amplitudes is None or self.phases is None or self.wavelengths is None:
            raise ValueError(f"to_xarray() is for multipass results, this is {self.study!r}")
        vehicles = _tables.numbers(self._tables["cascade.csv"])["vehicle"]  # type: ignore[arg-type]
        coords = {
            "vehicle": vehicles.astype(np.int64),
            "wavelength": self.wavelengths,
            "harmonic": ("wavelength", np.arange(1, self.harmonics + 1)),
        }
        data: Dict[str, Any] = {
            "amplitude": (("vehicle", "wavelength"), self.amplitudes),
            "phase": (("vehicle", "wavelength"), self.phases),
        }
        if self.amplitudes_mm is not None:
            data["amplitude_mm"] = (("vehicle", "wavelength"), self.amplitudes_mm)
        passes = self._tables["passes.csv"]
        if passes is not None:
            for name, column in _tables.numbers(passes).items():
                if name != "vehicle" and len(column) == len(vehicles):
                    data[name] = ("vehicle", column)
        dataset = xarray.Dataset(data, coords=coords)
        dataset["wavelength"].attrs["units"] = "m"
        dataset.attrs["name"] = str(self.summary.get("name"))
        return dataset

    def __repr__(self) -> str:
        where = f", out_dir={self.out_dir!r}" if self.out_dir else ""
        return f"<washboard.Result {self.study} {self.summary.get('name')!r}{where}>"


def _read(path: str) -> Optional[str]:
    try:
        with open(path, encoding="utf-8") as f:
            return f.read()
    except FileNotFoundError:
        return None


def _base_wavelength(scenario: Dict[str, Any]) -> Optional[float]:
    """The profile's base wavelength [m] of a resolved scenario tree: `road.profile.wavelength`,
    else `road.length` (the documented default where the ring is sized by its length)."""
    road = scenario.get("road", {})
    value = road.get("profile", {}).get("wavelength", road.get("length"))
    return None if value is None else float(value)


def read_folder(folder: str, wavelength: Optional[float] = None) -> Result:
    """The Result of a run's output folder (summary.json, the tables, road_final.csv)."""
    text = _read(os.path.join(folder, "summary.json"))
    if text is None:
        raise RunError(f"{folder}: no summary.json (the run did not finish)")
    road = _read(os.path.join(folder, "road_final.csv"))
    road_x = road_u = None
    if road is not None:
        columns = _tables.numbers(_tables.parse(road))
        road_x, road_u = columns["x"], columns["u"]
    tables = [_read(os.path.join(folder, name)) for name in TABLES]
    return Result(json.loads(text), road_x, road_u, folder, tables, wavelength)


class SweepResult:
    """A finished sweep.

    Attributes:
        dir: the sweep folder (`sweep.json`, `cases/<id>/`, `sweep.csv`, `sweep.svg`).
        table: the path of `sweep.csv`, or None for a shard (run `merge` when all are done).
        total: cases in the sweep; selected: cases of this shard; skipped: already finished;
        failed: cases that failed (recorded in the table, the others went on);
        missing: (merge) cases that never finished.
    """

    def __init__(self, info: Dict[str, Any]) -> None:
        self.dir: str = os.fspath(info["dir"])
        self.table: Optional[str] = info.get("table")
        self.total: int = int(info["total"])
        self.selected: int = int(info["selected"])
        self.skipped: int = int(info["skipped"])
        self.failed: int = int(info["failed"])
        self.missing: int = int(info.get("missing", 0))

    def _table_text(self) -> str:
        if self.table is None:
            raise RunError("a shard writes no table: call washboard.merge(dir) after all shards")
        with open(self.table, newline="", encoding="utf-8") as f:
            return f.read()

    def rows(self) -> List[Dict[str, str]]:
        """The rows of `sweep.csv` as dicts of strings (column header → cell)."""
        return list(csv.DictReader(self._table_text().splitlines()))

    def to_dataframe(self) -> Any:
        """`sweep.csv` as a pandas DataFrame (a NumPy record array without pandas): `case` and
        `status`/`error` text, the swept values and requested columns float64 (an empty cell,
        e.g. of a failed case, NaN), `exit_code` float64 (NaN where the case succeeded)."""
        return _tables.frame(_tables.parse(self._table_text()))

    def case(self, case_id: str) -> Result:
        """The Result of one case, read from `cases/<case_id>/` (the id is `sweep.csv`'s `case`
        column).

        Raises:
            KeyError: no case of that id in this sweep.
            RunError: the case has not finished (no summary.json).
        """
        folder = os.path.join(self.dir, "cases", str(case_id))
        spec = _read(os.path.join(folder, "case.json"))
        if os.sep in str(case_id) or spec is None:
            raise KeyError(f"no case {case_id!r} in {self.dir} (the ids are sweep.csv's `case` column)")
        scenario = json.loads(spec).get("scenario", {})
        return read_folder(folder, _base_wavelength(scenario))

    def __repr__(self) -> str:
        return (
            f"<washboard.SweepResult {self.dir!r}: {self.selected} of {self.total} cases, "
            f"{self.skipped} skipped, {self.failed} failed>"
        )
