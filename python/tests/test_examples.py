"""examples/researcher.py, the researcher's notebook as a script, on its small case: it runs,
and the numbers it prints are the results' own (summary.json, sweep.csv)."""

import csv
import json
import subprocess
import sys

import numpy as np


def test_the_researcher_script_runs_and_prints_the_results(root, tmp_path):
    done = subprocess.run(
        [sys.executable, str(root / "examples" / "researcher.py"), "--out", str(tmp_path), "--small"],
        capture_output=True, text=True, timeout=300,
    )
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    # HB validation: the largest HB1 a1 error printed is the summary's
    summary = json.loads((tmp_path / "hb" / "summary.json").read_text())
    errors = [p["errors"]["hb1"]["a1"] for p in summary["points"] if p["errors"]["hb1"]["a1"] is not None]
    assert len(summary["points"]) == 4 * 3
    assert any(f"largest HB1 a1 error {max(errors):.6g}," in line for line in lines), lines
    # The sweep: one line per speed with the base amplitude of sweep.csv
    with open(tmp_path / "sweep" / "sweep.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["ok", "ok"]
    for r in rows:
        amplitude = float(r["harmonics.final.amplitudes[0]"])
        assert f"sweep: speed {float(r['speed']):g} m/s: base amplitude {amplitude:.6g} (initial 1)" in lines
    assert np.isfinite([float(r["results.iri_m_per_km.final"]) for r in rows]).all()
    # a figure where matplotlib is installed, a line saying why not elsewhere
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        assert "plot: matplotlib is not installed, no figures" in lines
    else:
        assert (tmp_path / "researcher.png").stat().st_size > 0
