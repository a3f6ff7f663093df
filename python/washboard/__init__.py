"""washboard: vehicle-road interaction in which every passing vehicle leaves a permanent imprint.

Run the CLI's scenarios and sweeps from Python; the numbers are the CLI's, bit for bit (the same
Rust code runs, with the GIL released).

    import washboard
    r = washboard.run("scenarios/fig7-bilinear.json", overrides={"study.vehicles": 10})
    r.amplitudes[-1, 0]      # base amplitude after 10 vehicles (normalised by the initial one)

Units are SI throughout (m, s, kg, N, rad); see the README's scenario table.
"""

from __future__ import annotations

import csv
import json
import os
import uuid
import warnings
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _native
from ._native import RunError, ScenarioError

#: The package's version (the Rust workspace's).
__version__: str = _native.__version__

__all__ = [
    "__version__",
    "run",
    "check",
    "sweep",
    "merge",
    "Result",
    "SweepResult",
    "ScenarioError",
    "RunError",
]

Source = Union[Mapping[str, Any], str, "os.PathLike[str]"]


def _source(scenario: Source) -> "tuple[str, bool]":
    """(text or path, is_file) for the native layer: a mapping is sent as JSON text."""
    if isinstance(scenario, Mapping):
        return json.dumps(scenario, allow_nan=False), False
    if isinstance(scenario, (str, os.PathLike)):
        return os.fspath(scenario), True
    raise TypeError(
        f"a scenario is a dict or a path (str or os.PathLike), got {type(scenario).__name__}"
    )


def _json_value(path: str, value: Any) -> str:
    """An override's value as JSON: NumPy scalars (``np.int64``, ``np.float32``, ``np.bool_``)
    as the Python numbers they hold, NumPy arrays as lists; anything else that JSON cannot hold
    is a ``ScenarioError`` naming the path."""

    def plain(v: Any) -> Any:
        if isinstance(v, np.generic):
            return v.item()
        if isinstance(v, np.ndarray):
            return v.tolist()
        raise ScenarioError(
            f"{path}: a {type(v).__name__} is not a JSON value (a number, string, bool, list or dict)"
        )

    try:
        return json.dumps(value, allow_nan=False, default=plain)
    except ValueError as e:
        raise ScenarioError(f"{path}: {e}") from None


def _assignments(overrides: Optional[Mapping[str, Any]]) -> List[str]:
    """`{path: value}` as the CLI's `--set PATH=VALUE` strings (VALUE as JSON)."""
    if overrides is None:
        return []
    return [f"{path}={_json_value(path, value)}" for path, value in overrides.items()]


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


def _columns(text: str) -> Dict[str, np.ndarray]:
    """A CSV table's numeric columns by header name (empty cells NaN; text columns left out).
    Every number is written in its shortest round-trip form, so `float` gives the bits."""
    rows = list(csv.reader(text.splitlines()))
    out: Dict[str, np.ndarray] = {}
    for i, name in enumerate(rows[0]):
        try:
            out[name] = np.array(
                [float(r[i]) if r[i] != "" else np.nan for r in rows[1:]], dtype=np.float64
            )
        except ValueError:
            continue
    return out


def _array(value: Any) -> Optional[np.ndarray]:
    return None if value is None else np.asarray(value, dtype=np.float64)


class Result:
    """A finished study: its summary and, where the study has them, NumPy arrays.

    Attributes:
        summary: the full `summary.json` as a dict (`study`, `name`, `groups`, `elapsed_s` [s],
            `warnings`, then the study's own fields, as the README's table lists them).
        out_dir: the output folder, or None when the run had no `out` (its files were removed).
        amplitudes: multipass: (K+1, H) road harmonic amplitudes A_j after k vehicles, row k,
            normalised by the initial base amplitude [-].
        phases: multipass: (K+1, H) phases φ_j [rad] of u(x) = Σ A_j cos(jΩ_w x + φ_j).
        road_x, road_u: multipass: the final road, positions x [m] and elevations u [m].
        per_pass: multipass: dict of (K,) arrays per vehicle: `V` [-] and `delta_eps` [rad] of
            the base measured each passage; `laps`, `residual` [-], `steps`, `events`,
            `dynamic_load_coefficient` [-], `min_contact_force` [N], `untracked_fraction` [-].
        values: map: (ny, nx) map values (V [-], Δε [rad] or sgn(V − 1)); `x`, `y` its axes.
    """

    def __init__(
        self,
        summary: Dict[str, Any],
        road_x: Any,
        road_u: Any,
        out_dir: Any,
        tables: Optional[List[Optional[str]]] = None,
    ) -> None:
        self.summary: Dict[str, Any] = summary
        self.out_dir: Optional[str] = None if out_dir is None else os.fspath(out_dir)
        self.road_x: Optional[np.ndarray] = road_x
        self.road_u: Optional[np.ndarray] = road_u
        cascade, passes = (list(tables) + [None, None])[:2] if tables else (None, None)
        self.amplitudes: Optional[np.ndarray] = None
        self.phases: Optional[np.ndarray] = None
        if cascade is not None:
            columns = _columns(cascade)
            h = int(summary["harmonics"]["count"])
            self.amplitudes = np.column_stack([columns[f"A{j}"] for j in range(1, h + 1)])
            self.phases = np.column_stack([columns[f"phi{j}"] for j in range(1, h + 1)])
        self.per_pass: Dict[str, np.ndarray] = {}
        if passes is not None:
            columns = _columns(passes)
            # row 0 of passes.csv is the initial road; the per-pass arrays start at vehicle 1
            for key, column in _PER_PASS.items():
                self.per_pass[key] = columns[column][1:]
        is_map = summary.get("study") == "map"
        self.values: Optional[np.ndarray] = _array(summary.get("values")) if is_map else None
        self.x: Optional[np.ndarray] = _array(summary.get("x")) if is_map else None
        self.y: Optional[np.ndarray] = _array(summary.get("y")) if is_map else None

    @property
    def study(self) -> str:
        """The study type (`multipass`, `map`, `amplification`, ...)."""
        return str(self.summary["study"])

    def __repr__(self) -> str:
        where = f", out_dir={self.out_dir!r}" if self.out_dir else ""
        return f"<washboard.Result {self.study} {self.summary.get('name')!r}{where}>"


def run(
    scenario: Source,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    *,
    overrides: Optional[Mapping[str, Any]] = None,
    allow_outside_paths: bool = False,
) -> Result:
    """Runs a scenario, like `washboard run FILE [--out OUT] [--set PATH=VALUE ...]`.

    Args:
        scenario: a scenario dict (relative profile paths resolve against the working folder),
            or the path of a scenario JSON file.
        out: the output folder for summary.json and the study's files; None runs into a
            temporary folder that is removed afterwards.
        overrides: `{field path: value}`, e.g. `{"speed": 20.0}` [SI units], as `--set`.
        allow_outside_paths: accept a profile file outside the scenario's folder (the working
            folder for a dict), as `--allow-outside-paths`; refused by default.

    Returns:
        The Result (summary dict and NumPy arrays).

    Raises:
        ScenarioError: a bad scenario; the message names the field path like the CLI.
        RunError: the study failed while running.
    """
    text, is_file = _source(scenario)
    out_path = None if out is None else os.fspath(out)
    summary, road_x, road_u, out_dir, tables = _native.run(
        text, is_file, _assignments(overrides), out_path, allow_outside_paths
    )
    return Result(json.loads(summary), road_x, road_u, out_dir, tables)


def check(
    scenario: Source,
    *,
    overrides: Optional[Mapping[str, Any]] = None,
    allow_outside_paths: bool = False,
) -> Dict[str, Any]:
    """Validates a scenario without running it, like `washboard check` (`allow_outside_paths`
    as for `run`).

    Returns:
        `{"study": type, "name": output name, "groups": the dimensionless groups}`.

    Raises:
        ScenarioError: a bad scenario, naming the field path.
    """
    text, is_file = _source(scenario)
    return json.loads(_native.check(text, is_file, _assignments(overrides), allow_outside_paths))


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

    def rows(self) -> List[Dict[str, str]]:
        """The rows of `sweep.csv` as dicts of strings (column header → cell)."""
        if self.table is None:
            raise RunError("a shard writes no table: call washboard.merge(dir) after all shards")
        with open(self.table, newline="") as f:
            return list(csv.DictReader(f))

    def __repr__(self) -> str:
        return (
            f"<washboard.SweepResult {self.dir!r}: {self.selected} of {self.total} cases, "
            f"{self.skipped} skipped, {self.failed} failed>"
        )


def _run_case(
    directory: str, origin: str, case: str, allow_outside_paths: bool = False
) -> "tuple[str, Optional[int], Optional[str]]":
    """One Dask task: run one case of a planned sweep into `directory/cases/<id>/`."""
    from . import _native as native  # imported on the worker

    return native.sweep_case(directory, origin, case, allow_outside_paths)


def sweep(
    sweep: Source,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    *,
    jobs: Optional[int] = None,
    shard: Optional[str] = None,
    client: Any = None,
    allow_outside_paths: bool = False,
) -> SweepResult:
    """Runs a sweep, like `washboard sweep FILE [--out OUT] [--jobs N] [--shard I/N]`.

    Args:
        sweep: a sweep dict (a relative `base` path resolves against the working folder) or
            the path of a sweep JSON file.
        out: the sweep folder [default `out/<sweep file stem>/`, `out/sweep/` for a dict].
        jobs: cases run at once on this machine's threads [default: all cores]; ignored with a
            client.
        shard: `"I/N"`: run only every N-th case from I and write no table.
        client: a `dask.distributed.Client`: one task per case (keys `washboard-<case id>-...`),
            run by the cluster's workers, which must see `out` (a shared file system) and have
            this package installed. None runs on threads here.
        allow_outside_paths: accept profile files outside the base scenario's folder, as
            `--allow-outside-paths`; refused by default.

    Raises:
        ScenarioError: a bad sweep or case, naming the sweep field (`axes[0].n`); nothing is
            written.
        RunError: the sweep folder could not be written.
    """
    text, is_file = _source(sweep)
    out_path = None if out is None else os.fspath(out)
    if client is None:
        info = json.loads(_native.sweep_run(text, is_file, out_path, jobs, shard, allow_outside_paths))
        for warning in info.get("warnings", []):
            warnings.warn(warning, stacklevel=2)
        return SweepResult(info)
    plan = json.loads(_native.sweep_plan(text, is_file, out_path, shard, allow_outside_paths))
    directory, origin = plan["dir"], plan["origin"]
    cases = plan["cases"]
    token = uuid.uuid4().hex[:8]
    futures = client.map(
        _run_case,
        [directory] * len(cases),
        [origin] * len(cases),
        [json.dumps(c) for c in cases],
        [allow_outside_paths] * len(cases),
        key=[f"washboard-{c['id']}-{token}" for c in cases],
        pure=False,
    )
    outcomes = client.gather(futures)
    info: Dict[str, Any] = {
        "dir": directory,
        "table": None,
        "total": plan["total"],
        "selected": len(cases),
        "skipped": sum(1 for status, _, _ in outcomes if status == "skipped"),
        "failed": sum(1 for status, _, _ in outcomes if status == "failed"),
    }
    if shard is None:
        table, _total, _missing = _native.sweep_merge(directory)
        info["table"] = os.fspath(table)
    return SweepResult(info)


def merge(directory: Union[str, "os.PathLike[str]"]) -> SweepResult:
    """Builds `sweep.csv` and `sweep.svg` from a sweep folder's cases, like `washboard merge`.

    Cases that never finished appear with status `missing`.
    """
    table, total, missing = _native.sweep_merge(os.fspath(directory))
    result = SweepResult(
        {
            "dir": os.fspath(directory),
            "table": os.fspath(table),
            "total": total,
            "selected": total,
            "skipped": 0,
            "failed": 0,
        }
    )
    result.failed = sum(1 for row in result.rows() if row["status"] == "failed")
    result.missing = missing
    return result
