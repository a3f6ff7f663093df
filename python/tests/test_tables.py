"""Result tables (DataFrames, record arrays), steady-state and HB-validation arrays, an inline
road from NumPy arrays: against the CLI's own files, bit for bit, with and without `out`."""

import json
import sys

import numpy as np
import pytest

import washboard
from washboard import _tables
from conftest import run_cli
from test_run import FIG7_SETS, bits_equal, csv_numbers, sets

TABLES = ("passes", "cascade", "spectrum")


def column(table, name):
    """One column of a DataFrame or a record array as a NumPy array."""
    return np.asarray(table[name])


def names(table):
    return list(table.columns) if hasattr(table, "columns") else list(table.dtype.names)


def assert_table_is_the_csv(table, path):
    """Every numeric column of `path` equals the table's bit for bit; the table's only
    non-numeric columns are the CSV's text columns (passes.csv's `class`)."""
    expected = csv_numbers(path)
    header = path.read_text().splitlines()[0].split(",")
    assert names(table) == header
    for name in header:
        values = column(table, name)
        if name in expected:
            assert values.dtype.kind in "if", (path.name, name, values.dtype)
            assert bits_equal(values, expected[name]), (path.name, name)
        else:
            assert name == "class" and values.dtype.kind in "OU", (name, values.dtype)


def test_tables_equal_the_cli_bit_for_bit_with_and_without_out(cli, root, tmp_path):
    pandas = pytest.importorskip("pandas")
    scenario = root / "scenarios" / "fig7-bilinear.json"
    done = run_cli(cli, "run", str(scenario), *sets(FIG7_SETS), "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    with_out = washboard.run(scenario, out=tmp_path / "py", overrides=FIG7_SETS)
    without = washboard.run(scenario, overrides=FIG7_SETS)
    assert without.out_dir is None
    for name in TABLES:
        for result in (with_out, without):
            table = getattr(result, name)
            assert isinstance(table, pandas.DataFrame), name
            assert_table_is_the_csv(table, tmp_path / "cli" / f"{name}.csv")
        assert getattr(with_out, name).equals(getattr(without, name)), name
    # counts are integers, every other number float64 (a speed of 0.8 in every row stays float)
    passes = with_out.passes
    assert passes["vehicle"].dtype == np.int64 and passes["speed"].dtype == np.float64
    assert list(passes["vehicle"]) == list(range(6))
    assert passes["class"].iloc[0] == "initial"
    # harmonic j's wavelength is λ/j of the profile's λ = 2π m
    assert bits_equal(with_out.wavelengths, 2 * np.pi / np.arange(1, 11))
    # absolute amplitudes [mm]: the normalised ones times the profile's amplitude û = 1 m (the
    # initial road is û cos(2πx/λ), so its base harmonic is û; 1e-9 allows the DFT's round-off),
    # equal to cascade.csv's mm columns (1e-12: the same product, rounded once more)
    mm = with_out.amplitudes_mm
    assert np.isclose(mm[0, 0], 1000.0, rtol=1e-9, atol=0)
    assert np.allclose(mm, with_out.amplitudes * 1000.0, rtol=1e-9, atol=0)
    cascade = with_out.cascade
    for j in range(1, 11):
        (name,) = [c for c in cascade.columns if c.startswith(f"A{j}_mm_at_")]
        assert np.allclose(cascade[name], mm[:, j - 1], rtol=1e-12, atol=0), name


def test_without_out_nothing_is_written(root, tmp_path, monkeypatch):
    """Without `out` the study runs in memory: no folder appears, not even a temporary one."""
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    monkeypatch.chdir(tmp_path)
    r = washboard.run(root / "scenarios" / "fig7-bilinear.json", overrides=FIG7_SETS)
    assert r.out_dir is None and r.summary["status"] == "completed"
    assert list(tmp_path.iterdir()) == []


def test_without_pandas_the_tables_are_record_arrays(root, monkeypatch):
    scenario = root / "scenarios" / "fig7-bilinear.json"
    framed = washboard.run(scenario, overrides=FIG7_SETS)
    monkeypatch.setattr(_tables, "_pandas", lambda: None)
    plain = washboard.run(scenario, overrides=FIG7_SETS)
    for name in TABLES:
        table = getattr(plain, name)
        assert isinstance(table, np.recarray), name
        assert names(table) == names(getattr(framed, name))
        for field in table.dtype.names:
            if field != "class":
                assert table.dtype[field].kind in "if", (name, field)
    assert bits_equal(plain.cascade["A1"], plain.amplitudes[:, 0])
    assert bits_equal(plain.passes["base_growth_v"][1:], plain.per_pass["V"])


def test_to_xarray_without_xarray_is_a_clear_import_error(root, monkeypatch):
    r = washboard.run(root / "scenarios" / "fig7-bilinear.json", overrides=FIG7_SETS)
    monkeypatch.setitem(sys.modules, "xarray", None)  # `import xarray` now raises ImportError
    with pytest.raises(ImportError, match=r"to_xarray\(\) needs xarray.*pip install xarray"):
        r.to_xarray()


def test_to_xarray_has_vehicle_and_wavelength_coordinates(root):
    pytest.importorskip("xarray")  # not a test dependency: runs where xarray is installed
    r = washboard.run(root / "scenarios" / "fig7-bilinear.json", overrides=FIG7_SETS)
    ds = r.to_xarray()
    assert list(ds["vehicle"].values) == list(range(6))
    assert bits_equal(ds["wavelength"].values, 2 * np.pi / np.arange(1, 11))
    assert bits_equal(ds["amplitude"].values, r.amplitudes)
    assert bits_equal(ds["iri_m_per_km"].values, r.passes["iri_m_per_km"])


def test_steady_state_waveform_equals_the_cli_force_table(cli, root, tmp_path):
    scenario = root / "scenarios" / "fig5-bilinear-force.json"
    done = run_cli(cli, "run", str(scenario), "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    r = washboard.run(scenario)
    force = csv_numbers(tmp_path / "cli" / "force.csv")
    assert sorted(r.waveform) == sorted(force) == sorted(["x", "numeric", "hb1", "mhb", "linear"])
    for name, values in force.items():
        assert bits_equal(r.waveform[name], values), name
    # whole road periods of λ = 2π m from x = 0, evenly spaced
    x = r.waveform["x"]
    periods = x[-1] / (2 * np.pi)
    assert x[0] == 0 and periods >= 1 and abs(periods - round(periods)) < 1e-12
    assert np.allclose(np.diff(x), x[1], rtol=1e-9)


def test_hb_validation_grid_is_the_summary_points(root):
    sets_ = {"study.x.n": 3, "study.y.n": 2}
    r = washboard.run(root / "scenarios" / "hb-validation-bilinear.json", overrides=sets_)
    assert r.x.shape == (3,) and r.y.shape == (2,)
    assert r.grid["num_a1"].shape == (2, 3)
    # Each point of the summary, placed by its own x and y, is that cell of the grid.
    for point in r.summary["points"]:
        i = int(np.flatnonzero(r.y == point["y"])[0])
        j = int(np.flatnonzero(r.x == point["x"])[0])
        assert r.grid["num_a1"][i, j] == point["numeric"]["a1"]
        assert r.grid["hb1_err_a1"][i, j] == point["errors"]["hb1"]["a1"]
        assert r.grid["eta"][i, j] == point["groups"]["eta"]


def inline_scenario(profile):
    return {
        "name": "inline",
        "vehicle": {"type": "quarter_car", "mass": 300.0,
                    "suspension": {"stiffness": 20000.0, "damping": 1500.0},
                    "contact_length": 0.2},
        "road": {"profile": profile, "length": 19.2, "spacing": 0.05},
        "speed": 10.0,
        "deformation": {"law": "linear", "p": 1e-9},
        "study": {"type": "multipass", "vehicles": 2, "harmonics": 4},
    }


def test_a_road_from_numpy_arrays_is_the_same_road_from_a_file(cli, tmp_path):
    k = np.arange(200)
    x = 0.1 * k + 0.02 * np.sin(k)
    u = 0.002 * np.sin(1.3 * x + 0.5) + 0.0005 * np.cos(4.1 * x)
    # repr() of a float64 is its shortest round trip: the file holds the same bits
    (tmp_path / "road.csv").write_text("".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(x, u)))
    file = tmp_path / "file.json"
    file.write_text(json.dumps(inline_scenario({"type": "file", "path": "road.csv"})))
    done = run_cli(cli, "run", str(file), "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    r = washboard.run(inline_scenario({"type": "samples", "x": x, "u": u}))
    cascade = csv_numbers(tmp_path / "cli" / "cascade.csv")
    assert bits_equal(r.amplitudes[:, 0], cascade["A1"])
    assert bits_equal(r.road_u, csv_numbers(tmp_path / "cli" / "road_final.csv")["u"])


def test_a_bad_numpy_road_names_the_field():
    x = np.linspace(0.0, 19.9, 200)
    u = np.zeros(200)
    bad_u = u.copy()
    bad_u[3] = np.nan
    cases = [
        ({"x": x, "u": bad_u}, "road.profile.u[3]"),
        ({"x": x, "u": u[:150]}, "road.profile.u"),
        ({"x": x[::-1].copy(), "u": u}, "road.profile.x[1]"),
        ({"x": x.astype(np.float32), "u": u, "unit": "km"}, "road.profile.unit"),
    ]
    for arrays, path in cases:
        with pytest.raises(washboard.ScenarioError) as e:
            washboard.run(inline_scenario({"type": "samples", **arrays}))
        assert e.value.path == path, str(e.value)
