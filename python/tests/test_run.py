"""washboard.run / check against the CLI: the same numbers bit for bit, the same errors."""

import json
import threading
import time

import numpy as np
import pytest

import washboard
from conftest import run_cli

# fig7 shrunk: 5 vehicles on a 2-wavelength ring (the physics as in the full scenario).
FIG7_SETS = {"study.vehicles": 5, "road.ring_wavelengths": 2}
# fig4 shrunk: a 21 × 11 map instead of 201 × 201.
FIG4_SETS = {"study.x.n": 21, "study.y.n": 11}


def sets(overrides):
    args = []
    for path, value in overrides.items():
        args += ["--set", f"{path}={json.dumps(value)}"]
    return args


def summary(path):
    s = json.loads(path.read_text())
    s.pop("elapsed_s")
    return s


def csv_columns(path):
    """A CSV table as {header: float64 array}, every cell parsed exactly."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = np.array([[float(c) for c in line.split(",")] for line in lines[1:]])
    return {h: rows[:, i] for i, h in enumerate(header)}


def csv_numbers(path):
    """A CSV table as {header: float64 array} of its numeric columns (empty cells NaN)."""
    lines = [line.split(",") for line in path.read_text().splitlines()]
    out = {}
    for i, h in enumerate(lines[0]):
        try:
            out[h] = np.array([float(r[i]) if r[i] else np.nan for r in lines[1:]])
        except ValueError:
            pass
    return out


def bits_equal(a, b):
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return a.shape == b.shape and a.tobytes() == b.tobytes()


def test_fig7_run_equals_the_cli_bit_for_bit(cli, root, tmp_path):
    scenario = root / "scenarios" / "fig7-bilinear.json"
    done = run_cli(cli, "run", str(scenario), *sets(FIG7_SETS), "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    cli_summary = summary(tmp_path / "cli" / "summary.json")

    r = washboard.run(scenario, out=tmp_path / "py", overrides=FIG7_SETS)
    py_summary = dict(r.summary)
    assert py_summary.pop("elapsed_s") > 0
    assert py_summary == cli_summary
    for name in ("cascade.csv", "road_final.csv", "checkpoint.json"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name

    # The arrays against the CLI's own files.
    cascade = csv_columns(tmp_path / "cli" / "cascade.csv")
    harmonics = r.amplitudes.shape[1]
    assert r.amplitudes.shape == (6, 10) and r.phases.shape == (6, 10)
    for j in range(harmonics):
        assert bits_equal(r.amplitudes[:, j], cascade[f"A{j + 1}"])
        assert bits_equal(r.phases[:, j], cascade[f"phi{j + 1}"])
    road = csv_columns(tmp_path / "cli" / "road_final.csv")
    assert bits_equal(r.road_x, road["x"]) and bits_equal(r.road_u, road["u"])
    assert r.road_u.shape == (2 * 256,)
    # per pass: passes.csv from row 1 (row 0 is the initial road)
    passes = csv_numbers(tmp_path / "cli" / "passes.csv")
    assert bits_equal(r.per_pass["V"], passes["base_growth_v"][1:])
    assert bits_equal(r.per_pass["delta_eps"], passes["base_phase_change_rad"][1:])
    assert bits_equal(r.per_pass["min_contact_force"], passes["wheel_min_contact_force_n"][1:])
    assert r.per_pass["V"].shape == (5,)

    # A dict and no output folder: the same numbers, nothing left behind.
    tree = json.loads(scenario.read_text())
    again = washboard.run(tree, overrides=FIG7_SETS)
    assert again.out_dir is None
    assert bits_equal(again.amplitudes, r.amplitudes) and bits_equal(again.road_u, r.road_u)


def test_fig4_map_equals_the_cli_bit_for_bit(cli, root, tmp_path):
    scenario = root / "scenarios" / "fig4-amplification.json"
    done = run_cli(cli, "run", str(scenario), *sets(FIG4_SETS), "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    cli_summary = summary(tmp_path / "cli" / "summary.json")
    r = washboard.run(str(scenario), out=str(tmp_path / "py"), overrides=FIG4_SETS)
    py_summary = dict(r.summary)
    py_summary.pop("elapsed_s")
    assert py_summary == cli_summary
    assert (tmp_path / "py" / "map.csv").read_bytes() == (tmp_path / "cli" / "map.csv").read_bytes()
    assert r.values.shape == (11, 21)
    assert bits_equal(r.values, cli_summary["values"])
    assert bits_equal(r.x, cli_summary["x"]) and bits_equal(r.y, cli_summary["y"])
    assert r.amplitudes is None and r.road_u is None


def test_a_bad_field_raises_scenario_error_naming_it(cli, root, tmp_path):
    tree = json.loads((root / "scenarios" / "fig7-bilinear.json").read_text())
    tree["vehicle"]["suspension"]["stiffness"] = -4.0
    with pytest.raises(washboard.ScenarioError) as e:
        washboard.run(tree)
    assert e.value.path == "vehicle.suspension.stiffness"
    assert "vehicle.suspension.stiffness: must be > 0, got -4" in str(e.value)
    assert isinstance(e.value, ValueError)

    # From a file: the same message as the CLI's error line.
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(tree))
    done = run_cli(cli, "run", str(bad), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    with pytest.raises(washboard.ScenarioError) as e:
        washboard.run(bad, out=tmp_path / "out")
    assert done.stderr.strip() == f"error: {e.value}"
    assert not (tmp_path / "out").exists()

    with pytest.raises(washboard.ScenarioError) as e:
        washboard.check(root / "scenarios" / "fig7-bilinear.json", overrides={"speed": 0})
    assert e.value.path == "speed"
    with pytest.raises(washboard.ScenarioError) as e:
        washboard.run(root / "scenarios" / "fig7-bilinear.json", overrides={"vehicle.suspension.dampin": 1})
    assert e.value.path == "vehicle.suspension.dampin"
    # One lap cannot reach the periodic state: under the periodic passage (the default `auto`
    # would record a transient one instead) the run fails.
    with pytest.raises(washboard.RunError):
        washboard.run(
            root / "scenarios" / "fig7-bilinear.json",
            overrides={"solver.max_laps": 1, "study.vehicles": 1, "solver.passage": "periodic"},
        )


def test_check_gives_the_cli_groups(cli, root):
    scenario = root / "scenarios" / "fig4-amplification.json"
    info = washboard.check(scenario)
    assert info["study"] == "map" and info["name"] == "fig4-amplification"
    done = run_cli(cli, "check", str(scenario))
    assert done.returncode == 0
    printed = json.loads(done.stdout.split("\n", 1)[1])
    assert info["groups"] == printed


def test_the_gil_is_released_while_a_study_runs(root):
    """A thread runs a study; the main thread keeps ticking. With the GIL held the longest gap
    between two ticks would be the whole run."""
    scenario = root / "scenarios" / "fig7-bilinear.json"
    done = threading.Event()
    elapsed = []

    def work():
        start = time.perf_counter()
        washboard.run(scenario, overrides={"study.vehicles": 300})
        elapsed.append(time.perf_counter() - start)
        done.set()

    thread = threading.Thread(target=work)
    last = time.perf_counter()
    longest = 0.0
    thread.start()
    while not done.is_set():
        time.sleep(0.001)
        now = time.perf_counter()
        longest = max(longest, now - last)
        last = now
    thread.join()
    assert elapsed[0] > 0.02, "the study must take long enough to tell"
    assert longest < 0.5 * elapsed[0], (longest, elapsed[0])


def test_numpy_overrides_are_their_python_values(root):
    # np.int64 / np.float32 / np.bool_ and arrays are what they hold; the run is the same bit
    # for bit (float32(0.5) is exactly 0.5).
    path = str(root / "scenarios" / "fig7-bilinear.json")
    plain = washboard.run(path, overrides={"study.vehicles": 3, "road.ring_wavelengths": 2, "speed": 0.5})
    numpy = washboard.run(
        path,
        overrides={
            "study.vehicles": np.int64(3),
            "road.ring_wavelengths": np.int32(2),
            "speed": np.float32(0.5),
        },
    )
    assert np.array_equal(plain.amplitudes, numpy.amplitudes)
    with pytest.raises(washboard.ScenarioError, match="speed"):
        washboard.run(path, overrides={"speed": object()})


def test_the_version_is_the_workspace_version(root):
    cargo = (root / "Cargo.toml").read_text()
    version = next(l.split('"')[1] for l in cargo.splitlines() if l.startswith("version = "))
    assert washboard.__version__ == version
