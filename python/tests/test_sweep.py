"""washboard.sweep on threads and on a real Dask cluster against `washboard sweep`."""

import csv
import json

import pytest

import washboard
from conftest import run_cli


def small_sweep(root):
    """fig7's bilinear car over 2 speeds × 2 dampings, 3 vehicles on a 2-wavelength ring."""
    return {
        "base": str(root / "scenarios" / "fig7-bilinear.json"),
        "axes": [
            {"path": "speed", "values": [0.8, 1.5]},
            {"path": "vehicle.suspension.damping", "from": 0.1, "to": 0.3, "n": 2},
            {"path": "study.vehicles", "values": [3]},
            {"path": "road.ring_wavelengths", "values": [2]},
        ],
        "columns": [
            "harmonics.final.amplitudes[0]",
            "harmonics.final.amplitudes[2]",
            "first_pass.delta_eps",
            "results.iri_m_per_km.final",
        ],
    }


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture()
def cli_table(cli, root, tmp_path):
    file = tmp_path / "sweep.json"
    file.write_text(json.dumps(small_sweep(root)))
    done = run_cli(cli, "sweep", str(file), "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    return file, tmp_path / "cli" / "sweep.csv"


def test_threaded_sweep_equals_the_cli(cli_table, tmp_path):
    file, table = cli_table
    result = washboard.sweep(file, out=tmp_path / "py", jobs=2)
    assert (result.total, result.selected, result.failed, result.skipped) == (4, 4, 0, 0)
    assert open(result.table, "rb").read() == table.read_bytes()
    # A rerun skips every finished case.
    assert washboard.sweep(file, out=tmp_path / "py").skipped == 4


def test_dask_local_cluster_sweep_equals_the_cli_case_for_case(cli_table, tmp_path):
    distributed = pytest.importorskip("distributed")
    file, table = cli_table
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        assert len(client.scheduler_info()["workers"]) == 2
        sweep = json.loads(file.read_text())
        result = washboard.sweep(sweep, out=tmp_path / "dask", client=client)
        # The workers are other processes: the cases ran there, one task per case.
        pids = set(client.run(lambda: __import__("os").getpid()).values())
        assert len(pids) == 2 and __import__("os").getpid() not in pids
    assert (result.total, result.selected, result.failed) == (4, 4, 0)
    dask_rows, cli_rows = rows(result.table), rows(table)
    assert [r["case"] for r in dask_rows] == [r["case"] for r in cli_rows]
    for d, c in zip(dask_rows, cli_rows):
        assert d == c
        assert d["status"] == "ok"
    assert open(result.table, "rb").read() == table.read_bytes()


def test_shards_and_merge_from_python(cli_table, tmp_path):
    file, table = cli_table
    out = tmp_path / "sharded"
    for i in range(2):
        part = washboard.sweep(file, out=out, shard=f"{i}/2")
        assert part.table is None and part.selected == 2
    merged = washboard.merge(out)
    assert merged.missing == 0 and merged.failed == 0
    assert open(merged.table, "rb").read() == table.read_bytes()


def test_bad_sweeps_raise_scenario_error_naming_the_field(root, tmp_path):
    cases = [
        ({"path": "speed", "from": 1, "to": 2, "n": 0}, "axes[0].n"),
        ({"path": "speed", "values": []}, "axes[0].values"),
        ({"path": "speed", "from": -1, "to": 2, "n": 3, "scale": "log"}, "axes[0].from"),
        ({"path": "vehicle.suspension.dampin", "values": [1]}, "axes[0].path"),
    ]
    for axis, field in cases:
        sweep = {"base": str(root / "scenarios" / "fig7-bilinear.json"), "axes": [axis]}
        with pytest.raises(washboard.ScenarioError) as e:
            washboard.sweep(sweep, out=tmp_path / "never")
        assert e.value.path == field, str(e.value)
        assert not (tmp_path / "never").exists()
    with pytest.raises(washboard.ScenarioError):
        washboard.sweep(small_sweep(root), out=tmp_path / "never", shard="2/2")
    assert not (tmp_path / "never").exists()


def test_to_dataframe_is_numeric_and_case_gives_that_cases_result(cli_table, root, tmp_path):
    import numpy as np

    file, table = cli_table
    result = washboard.sweep(file, out=tmp_path / "py", jobs=2)
    frame = result.to_dataframe()
    text = rows(table)
    columns = list(text[0])
    for name in columns:
        values = np.asarray(frame[name])
        if name in ("case", "status"):
            assert values.dtype.kind in "OU", name
            continue
        # every other column numeric (`error` too while no case failed: all empty, NaN)
        assert values.dtype == np.float64, (name, values.dtype)
        # each cell the float its text holds (empty: NaN), bit for bit
        expected = np.array([float(r[name]) if r[name] else np.nan for r in text])
        assert values.tobytes() == expected.tobytes(), name
    assert list(np.asarray(frame["speed"])) == [0.8, 0.8, 1.5, 1.5]

    # case(id): the run of the base with that case's overrides
    row = text[2]
    case = result.case(row["case"])
    overrides = {"speed": float(row["speed"]),
                 "vehicle.suspension.damping": float(row["vehicle.suspension.damping"]),
                 "study.vehicles": 3, "road.ring_wavelengths": 2}
    direct = washboard.run(root / "scenarios" / "fig7-bilinear.json", overrides=overrides)
    assert case.out_dir.endswith(row["case"])
    assert case.amplitudes.tobytes() == direct.amplitudes.tobytes()
    assert case.road_u.tobytes() == direct.road_u.tobytes()
    assert case.wavelength == direct.wavelength
    assert float(row["results.iri_m_per_km.final"]) == case.passes["iri_m_per_km"].iloc[-1]
    with pytest.raises(KeyError, match="no case"):
        result.case("0123456789abcdef")
