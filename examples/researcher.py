"""A researcher's notebook as a script: harmonic balance against the exact numerics, a speed
sweep on a Dask cluster, and plots from the DataFrames.

    python examples/researcher.py --out out/researcher           # the full grid and sweep
    python examples/researcher.py --out /tmp/r --small           # seconds (the test suite's)

Needs the washboard package (`pip install ./python`) and numpy; uses pandas, dask[distributed]
and matplotlib where they are installed (without Dask the sweep runs on threads, without
matplotlib no figure is drawn). Prints one line per result; writes its figures into `--out`.
"""

from __future__ import annotations

import argparse
import pathlib

import numpy as np

import washboard

ROOT = pathlib.Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


def hb_validation(out: pathlib.Path, small: bool) -> washboard.Result:
    """First-order and multi-harmonic balance against the exact steady state over η and ζ."""
    n = {"study.x.n": 4, "study.y.n": 3} if small else {}
    r = washboard.run(SCENARIOS / "hb-validation-bilinear.json", out=out / "hb", overrides=n)
    hb1, mhb = r.grid["hb1_err_a1"], r.grid["mhb_err_a1"]
    print(f"hb_validation: {hb1.shape[1]} x {hb1.shape[0]} points (eta x zeta)")
    print(f"hb_validation: largest HB1 a1 error {np.nanmax(hb1):.6g}, MHB {np.nanmax(mhb):.6g}")
    return r


def speed_sweep(out: pathlib.Path, small: bool) -> washboard.SweepResult:
    """fig7's bilinear car at several speeds: the base amplitude and the IRI after K vehicles,
    one Dask task per case (threads without Dask)."""
    speeds = [0.8, 1.5] if small else [0.6, 0.8, 1.0, 1.2, 1.5, 2.0]
    spec = {
        "base": str(SCENARIOS / "fig7-bilinear.json"),
        "axes": [
            {"path": "speed", "values": speeds},
            {"path": "study.vehicles", "values": [3 if small else 100]},
            {"path": "road.ring_wavelengths", "values": [2 if small else 8]},
        ],
        "columns": ["harmonics.final.amplitudes[0]", "results.iri_m_per_km.final"],
    }
    try:
        import distributed
    except ImportError:
        result = washboard.sweep(spec, out=out / "sweep")
        how = "threads"
    else:
        with distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster, distributed.Client(cluster) as client:
            result = washboard.sweep(spec, out=out / "sweep", client=client)
        how = "a Dask cluster of 2 workers"
    print(f"sweep: {result.total} cases on {how}, {result.failed} failed")
    table = result.to_dataframe()
    for speed, amplitude in zip(table["speed"], table["harmonics.final.amplitudes[0]"]):
        print(f"sweep: speed {speed:g} m/s: base amplitude {amplitude:.6g} (initial 1)")
    return result


def plot(out: pathlib.Path, hb: washboard.Result, sweep: washboard.SweepResult) -> None:
    """The HB1 error map and the sweep's IRI against speed (skipped without matplotlib)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot: matplotlib is not installed, no figures")
        return
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    mesh = left.pcolormesh(hb.x, hb.y, np.log10(hb.grid["hb1_err_a1"]), shading="nearest")
    fig.colorbar(mesh, ax=left, label="log10 HB1 a1 error")
    left.set(xlabel="eta", ylabel="zeta", title="HB1 against the exact steady state")
    table = sweep.to_dataframe()
    right.plot(table["speed"], table["results.iri_m_per_km.final"], "o-")
    right.set(xlabel="speed [m/s]", ylabel="IRI after the last vehicle [m/km]", title="sweep")
    fig.tight_layout()
    fig.savefig(out / "researcher.png", dpi=100)
    print(f"plot: {out / 'researcher.png'}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out/researcher"))
    parser.add_argument("--small", action="store_true", help="a small grid and sweep (seconds)")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    hb = hb_validation(args.out, args.small)
    sweep = speed_sweep(args.out, args.small)
    plot(args.out, hb, sweep)


if __name__ == "__main__":
    main()
