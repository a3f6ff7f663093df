"""washboard: vehicle-road interaction in which every passing vehicle leaves a permanent imprint.

Run the CLI's scenarios and sweeps from Python; the numbers are the CLI's, bit for bit (the same
Rust code runs, with the GIL released).

    import washboard
    r = washboard.run("scenarios/fig7-bilinear.json", overrides={"study.vehicles": 10})
    r.amplitudes[-1, 0]      # base amplitude after 10 vehicles (normalised by the initial one)

Units are SI throughout (m, s, kg, N, rad); see the README's scenario table.
"""

from __future__ import annotations

import json
import math
import os
import uuid
import warnings
from typing import Any, Dict, List, Mapping, Optional, Union

import numpy as np

from . import _native
from ._native import RunError, ScenarioError
from ._result import Result, SweepResult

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


def _bad(path: str, message: str) -> ScenarioError:
    """A ScenarioError naming `path` (its `.path`), as the native layer raises them."""
    error = ScenarioError(f"{path}: {message}" if path else message)
    error.path = path
    return error


def _plain(value: Any, path: str) -> Any:
    """A scenario tree with NumPy scalars and arrays as the Python numbers and lists they hold
    (a road as `{"type": "samples", "x": np.array, "u": np.array}`); a NaN or infinity, or a
    value JSON cannot hold, is a ScenarioError naming its path (`road.profile.u[3]`)."""
    if isinstance(value, Mapping):
        return {k: _plain(v, f"{path}.{k}" if path else str(k)) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v, f"{path}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        raise _bad(path, f"must be a finite number, got {value}")
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise _bad(path, f"a {type(value).__name__} is not a JSON value (a number, string, bool, list or dict)")


def _source(scenario: Source) -> "tuple[str, bool]":
    """(text or path, is_file) for the native layer: a mapping is sent as JSON text."""
    if isinstance(scenario, Mapping):
        return json.dumps(_plain(scenario, ""), allow_nan=False), False
    if isinstance(scenario, (str, os.PathLike)):
        return os.fspath(scenario), True
    raise TypeError(
        f"a scenario is a dict or a path (str or os.PathLike), got {type(scenario).__name__}"
    )


def _json_value(path: str, value: Any) -> str:
    """An override's value as JSON: NumPy scalars (``np.int64``, ``np.float32``, ``np.bool_``)
    as the Python numbers they hold, NumPy arrays as lists; anything else that JSON cannot hold
    is a ``ScenarioError`` naming the path."""

    return json.dumps(_plain(value, path), allow_nan=False)


def _assignments(overrides: Optional[Mapping[str, Any]]) -> List[str]:
    """`{path: value}` as the CLI's `--set PATH=VALUE` strings (VALUE as JSON)."""
    if overrides is None:
        return []
    return [f"{path}={_json_value(path, value)}" for path, value in overrides.items()]


def run(
    scenario: Source,
    out: Optional[Union[str, "os.PathLike[str]"]] = None,
    *,
    overrides: Optional[Mapping[str, Any]] = None,
    allow_outside_paths: bool = False,
) -> Result:
    """Runs a scenario, like `washboard run FILE [--out OUT] [--set PATH=VALUE ...]`.

    Args:
        scenario: a scenario dict (relative profile paths resolve against the working folder;
            NumPy scalars and arrays stand for the numbers and lists they hold, so a measured
            road is `{"type": "samples", "x": x, "u": u}` with x [m], u [m] arrays), or the
            path of a scenario JSON file.
        out: the output folder for summary.json and the study's files; None runs into a
            temporary folder that is removed afterwards.
        overrides: `{field path: value}`, e.g. `{"speed": 20.0}` [SI units], as `--set`.
        allow_outside_paths: accept a profile file outside the scenario's folder (the working
            folder for a dict), as `--allow-outside-paths`; refused by default.

    Returns:
        The Result: the summary dict, the tables (`passes`, `cascade`, `spectrum` as pandas
        DataFrames, NumPy record arrays without pandas) and NumPy arrays; the same numbers
        bit for bit with or without `out`.

    Raises:
        ScenarioError: a bad scenario; the message names the field path like the CLI.
        RunError: the study failed while running.
    """
    text, is_file = _source(scenario)
    out_path = None if out is None else os.fspath(out)
    summary, road_x, road_u, out_dir, tables, wavelength = _native.run(
        text, is_file, _assignments(overrides), out_path, allow_outside_paths
    )
    return Result(json.loads(summary), road_x, road_u, out_dir, tables, wavelength)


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
