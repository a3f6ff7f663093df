//! The `hb_validation` study: the first-order harmonic balance (HB1, paper §3) and the
//! multi-harmonic balance (MHB) against the exact time-domain steady state of the quarter car,
//! over a grid of two of the dimensionless groups (η, β, ζ, r).
//!
//! ## The grid
//! Each grid point is the scenario's quarter car and speed with the two groups set
//! ([`set_quarter_group`]): `eta` sets the speed `v = η ω0/Ω_w`, `beta` the damping
//! `d = β m ω0`, `zeta` the bilinear ratio, `r` the friction `R = r c û`. No group changes m, c,
//! λ or û, so the two settings commute. Every point is an independent pure function of its two
//! values ([`validate_point`], which calls [`super::steady_state::compare`]); the points are
//! computed in parallel (rayon) and collected in index order, so the result is bit-identical at
//! any thread count.
//!
//! ## What is compared (normalisation of the `steady_state` study, docs/scenarios.md)
//! `x = (y − u)/û ≈ a0 + a1 cos(θ − ε)` for the road `û cos θ`, and the amplitudes `|n_j|` of the
//! harmonics of the normalised force `n = F/(c û)` (the time domain reports amplitudes only, so
//! force phases are not compared). Per method (HB1, MHB) and point:
//! - `err_a0 = |a0 − a0_num| / a1_num`: relative to the numeric amplitude, since a0 itself
//!   vanishes for ζ = 0 (and its sign is what the paper discusses);
//! - `err_a1 = |a1 − a1_num| / a1_num`;
//! - `err_eps = |ε − ε_num|` [rad], the difference wrapped into [−π, π];
//! - `err_force = max_{j=1..H} | |n_j| − |n_j^num| | / |n_1^num|` (harmonics an MHB with fewer
//!   than H harmonics does not have count as 0).
//!
//! ## Regimes
//! `status` is the time domain's regime: `non_stop`, `stick_phases` (the friction element
//! sticks some part of each period), `locked` (η² ≤ r: it never slips, a0 is not unique, no
//! error is computed) or `failed` (no periodic state, with the reason). HB1 has no non-stop
//! solution when `4r/π ≥ η²` (`hb1_status = "no_non_stop_solution"`); the MHB regularises
//! `sgn` and cannot stick, so where the motion sticks it is an approximation. None of these is a
//! failure of the study: the values are NaN (`null` in `summary.json`) and the points counted.
//! The summary's max/median errors are over the `non_stop` points where the method has a
//! solution; stick-phase errors are in `validation.csv`.
//!
//! ## Outputs
//! `validation.csv` (one row per point, y-major; columns in [`CSV_COLUMNS`]); `validation.svg`
//! and `validation_mhb.svg`: heat maps of `log10(err_a1)` of HB1 and of MHB with contours, over
//! the `non_stop` points (every other point in the colour of its category, named in a legend:
//! time domain failed, locked, the method without a solution, stick phases), each also as PNG.
//! Summary fields: `x_group`, `y_group`, `x`, `y`, `harmonics`, `mhb_harmonics`,
//! `points` (one object per point, y-major), `errors` (`hb1`/`mhb` → `a0`/`a1`/`eps`/`force` →
//! `{max, median, count, max_at}`), `counts` (by regime, HB1 without solution, MHB failures).
//!
//! ## References
//! - H. Vogt, H. Hetzler, W. Seemann, PAMM 11 (2011) 343–344, §3.
//! - J. P. Den Hartog, Trans. ASME 53 (1931) 107–115 (the non-stop / stick boundary).

use super::StudyOutput;
use crate::output::{Csv, OutputFile};
use serde_json::{Map, Value, json};
pub use washboard_compute::validation::{
    BasePoint, Errors, MethodFailure, MethodResult, PointStatus, ValidationGrid, ValidationPoint,
    compute, compute_study, compute_with_progress, group_key, group_symbol, set_quarter_group,
    validate_point,
};
use washboard_error::Error;
use washboard_plot::RGBColor;
use washboard_plot::heatmap::{self, HeatMap, Mask, Palette, Scale};

/// Column names of `validation.csv`, in order.
pub const CSV_COLUMNS: [&str; 26] = [
    "x",
    "y",
    "beta",
    "zeta",
    "r",
    "eta",
    "num_a0",
    "num_a1",
    "num_eps",
    "hb1_a0",
    "hb1_a1",
    "hb1_eps",
    "mhb_a0",
    "mhb_a1",
    "mhb_eps",
    "hb1_err_a0",
    "hb1_err_a1",
    "hb1_err_eps",
    "hb1_err_force",
    "mhb_err_a0",
    "mhb_err_a1",
    "mhb_err_eps",
    "mhb_err_force",
    "regime",
    "stick_phases",
    "hb1_non_stop",
];

/// Smallest error drawn on the log10 heat maps: an error of exactly 0 (round-off agreement) is
/// drawn as 1e-16, the relative resolution of f64.
pub const LOG_FLOOR: f64 = 1e-16;

fn method_json(m: &Result<MethodResult, MethodFailure>) -> Value {
    match m {
        Ok(m) => json!({ "a0": m.a0, "a1": m.a1, "eps": m.eps }),
        Err(reason) => json!({ "error": reason.to_string() }),
    }
}

fn errors_json(e: &Errors) -> Value {
    json!({ "a0": e.a0, "a1": e.a1, "eps": e.eps, "force": e.force })
}

fn hb1_status(p: &ValidationPoint) -> &'static str {
    match (&p.hb1, p.hb1_non_stop) {
        (Ok(_), _) => "ok",
        (Err(_), false) => "no_non_stop_solution",
        (Err(_), true) => "failed",
    }
}

/// Max, median (of the sorted values; mean of the middle two for an even count), count and
/// place of the max of `values` (pairs of value and (x, y)); NaN values are left out.
fn stats(values: impl Iterator<Item = (f64, (f64, f64))>) -> Value {
    let mut v: Vec<(f64, (f64, f64))> = values.filter(|(e, _)| !e.is_nan()).collect();
    if v.is_empty() {
        return json!({ "max": null, "median": null, "count": 0, "max_at": null });
    }
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2].0
    } else {
        0.5 * (v[n / 2 - 1].0 + v[n / 2].0)
    };
    let (max, (mx, my)) = v[n - 1];
    json!({ "max": max, "median": median, "count": n, "max_at": { "x": mx, "y": my } })
}

/// Indices that put `v` in increasing order (the heat map needs increasing axes).
fn increasing(v: &[f64]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    idx
}

/// Why a point of an error map has no value (a relative error against a sticking motion of
/// near-zero amplitude says nothing about the method), in legend order. A point takes the first
/// that applies: no time-domain steady state, locked, the method's own failure (`unsolved`),
/// stick phases.
const MASKS: [(&str, RGBColor); 6] = [
    ("time domain failed", RGBColor(214, 96, 196)),
    ("locked (η² ≤ r)", RGBColor(105, 105, 105)),
    ("stick phases", RGBColor(195, 195, 195)),
    (
        "no HB1 non-stop solution (4r/π ≥ η²)",
        RGBColor(250, 205, 170),
    ),
    ("HB1 failed", RGBColor(240, 150, 120)),
    ("MHB failed", RGBColor(240, 150, 120)),
];

/// The masked category of a point (an index into [`MASKS`]), or `None` when it has a value.
fn mask_of(
    p: &ValidationPoint,
    unsolved: &dyn Fn(&ValidationPoint) -> Option<usize>,
) -> Option<usize> {
    match p.status {
        PointStatus::Failed { .. } => Some(0),
        PointStatus::Locked => Some(1),
        PointStatus::StickPhases { .. } => unsolved(p).or(Some(2)),
        PointStatus::NonStop => unsolved(p),
    }
}

/// Heat map of `log10` of `pick` over the non-stop points; every other point is painted in the
/// colour of its category in [`MASKS`] (from `unsolved` for the method's failures).
fn error_map(
    grid: &ValidationGrid,
    pick: &dyn Fn(&ValidationPoint) -> f64,
    unsolved: &dyn Fn(&ValidationPoint) -> Option<usize>,
    title: &str,
) -> Result<String, Error> {
    let nx = grid.x.len();
    let (ix, iy) = (increasing(&grid.x), increasing(&grid.y));
    let xs: Vec<f64> = ix.iter().map(|&i| grid.x[i]).collect();
    let ys: Vec<f64> = iy.iter().map(|&j| grid.y[j]).collect();
    let order: Vec<usize> = iy
        .iter()
        .flat_map(|&j| ix.iter().map(move |&i| j * nx + i))
        .collect();
    let masked: Vec<Option<usize>> = order
        .iter()
        .map(|&k| mask_of(&grid.points[k], unsolved))
        .collect();
    let values: Vec<f64> = order
        .iter()
        .zip(&masked)
        .map(|(&k, m)| {
            let e = pick(&grid.points[k]);
            if m.is_some() || e.is_nan() {
                f64::NAN
            } else {
                e.max(LOG_FLOOR).log10()
            }
        })
        .collect();
    let cells: Vec<Vec<bool>> = (0..MASKS.len())
        .map(|c| masked.iter().map(|m| *m == Some(c)).collect())
        .collect();
    let masks: Vec<Mask> = MASKS
        .iter()
        .zip(&cells)
        .map(|(&(label, color), cells)| Mask {
            label,
            color,
            cells,
        })
        .collect();
    let (lo, hi) = values
        .iter()
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let levels = heatmap::nice_levels(lo, hi, 6);
    Ok(heatmap::render_svg(&HeatMap {
        x: &xs,
        y: &ys,
        values: &values,
        contour_values: &values,
        levels: &levels,
        label_every: 1,
        label_prefix: "",
        x_label: group_symbol(grid.x_group),
        y_label: group_symbol(grid.y_group),
        title,
        scale: Scale::Continuous {
            label: "log10 err a1",
            palette: Palette::Sequential,
        },
        masks: &masks,
        nan_label: "error not defined",
        marker: None,
    })?)
}

/// The summary fields and files of a computed grid (see the module docs).
pub fn outputs(grid: &ValidationGrid, name: &str) -> Result<StudyOutput, Error> {
    let nx = grid.x.len();
    let at = |k: usize| (grid.x[k % nx], grid.y[k / nx]);
    let mut csv = Csv::new(CSV_COLUMNS);
    let mut points = Vec::with_capacity(grid.points.len());
    for (k, p) in grid.points.iter().enumerate() {
        let (xv, yv) = at(k);
        csv.push(point_row(xv, yv, p));
        points.push(point_json(xv, yv, p));
    }
    let counts = counts_json(grid);
    let mut summary = Map::new();
    summary.insert("x_group".into(), group_key(grid.x_group).into());
    summary.insert("y_group".into(), group_key(grid.y_group).into());
    summary.insert("x".into(), grid.x.clone().into());
    summary.insert("y".into(), grid.y.clone().into());
    summary.insert("harmonics".into(), grid.harmonics.into());
    summary.insert("mhb_harmonics".into(), grid.mhb_harmonics.into());
    summary.insert("errors".into(), error_statistics(grid));
    summary.insert("counts".into(), counts.clone());
    summary.insert("points".into(), Value::Array(points));
    let warnings = grid_warnings(grid, &counts);
    let [hb1_svg, hb1_png, mhb_svg, mhb_png] = error_maps(grid, name)?;
    Ok(StudyOutput {
        summary,
        files: vec![
            csv.into_file("validation.csv"),
            hb1_svg,
            hb1_png,
            mhb_svg,
            mhb_png,
        ],
        warnings,
    })
}

/// `(a0, a1, ε)` of a method's result, NaN where it has none.
fn triple(m: Option<&MethodResult>) -> [f64; 3] {
    m.map_or([f64::NAN; 3], |m| [m.a0, m.a1, m.eps])
}

/// One row of `validation.csv` (the columns of [`CSV_COLUMNS`]) for the point at `(xv, yv)`.
fn point_row(xv: f64, yv: f64, p: &ValidationPoint) -> Vec<f64> {
    let g = &p.groups;
    let (e1, e2) = (&p.hb1_errors, &p.mhb_errors);
    let sticks = match p.status {
        PointStatus::StickPhases { per_period } => per_period as f64,
        _ => 0.0,
    };
    let mut row = vec![xv, yv, g.beta, g.zeta, g.r, g.eta];
    row.extend(triple(p.numeric.as_ref()));
    row.extend(triple(p.hb1.as_ref().ok()));
    row.extend(triple(p.mhb.as_ref().ok()));
    row.extend([
        e1.a0, e1.a1, e1.eps, e1.force, e2.a0, e2.a1, e2.eps, e2.force,
    ]);
    row.extend([p.status.code(), sticks, f64::from(u8::from(p.hb1_non_stop))]);
    row
}

/// The summary's entry of the point at `(xv, yv)`: groups, status, the three methods' results
/// and the two balances' errors.
fn point_json(xv: f64, yv: f64, p: &ValidationPoint) -> Value {
    let g = &p.groups;
    let num = triple(p.numeric.as_ref());
    let mut obj = Map::new();
    obj.insert("x".into(), xv.into());
    obj.insert("y".into(), yv.into());
    obj.insert(
        "groups".into(),
        json!({ "beta": g.beta, "zeta": g.zeta, "r": g.r, "eta": g.eta }),
    );
    obj.insert("status".into(), p.status.key().into());
    match &p.status {
        PointStatus::StickPhases { per_period } => {
            obj.insert("stick_phases_per_period".into(), (*per_period).into());
        }
        PointStatus::Failed { reason } => {
            obj.insert("reason".into(), reason.clone().into());
        }
        _ => {}
    }
    obj.insert("hb1_status".into(), hb1_status(p).into());
    obj.insert(
        "numeric".into(),
        json!({ "a0": num[0], "a1": num[1], "eps": num[2] }),
    );
    obj.insert("hb1".into(), method_json(&p.hb1));
    obj.insert("mhb".into(), method_json(&p.mhb));
    obj.insert(
        "errors".into(),
        json!({ "hb1": errors_json(&p.hb1_errors), "mhb": errors_json(&p.mhb_errors) }),
    );
    Value::Object(obj)
}

/// Each balance's error statistics per quantity over the non-stop points.
fn error_statistics(grid: &ValidationGrid) -> Value {
    let nx = grid.x.len();
    let at = |k: usize| (grid.x[k % nx], grid.y[k / nx]);
    let non_stop = |k: &usize| grid.points[*k].status == PointStatus::NonStop;
    let method_stats = |pick: &dyn Fn(&ValidationPoint) -> &Errors| {
        let mut m = Map::new();
        for key in ["a0", "a1", "eps", "force"] {
            let it = (0..grid.points.len())
                .filter(non_stop)
                .map(|k| (pick(&grid.points[k]).get(key), at(k)));
            m.insert(key.into(), stats(it));
        }
        Value::Object(m)
    };
    json!({
        "over": "non_stop points where the method has a solution",
        "hb1": method_stats(&|p| &p.hb1_errors),
        "mhb": method_stats(&|p| &p.mhb_errors),
    })
}

/// The points per status, and where HB1 has no non-stop solution or the MHB failed.
fn counts_json(grid: &ValidationGrid) -> Value {
    let count = |f: &dyn Fn(&ValidationPoint) -> bool| grid.points.iter().filter(|p| f(p)).count();
    json!({
        "points": grid.points.len(),
        "non_stop": count(&|p| p.status == PointStatus::NonStop),
        "stick_phases": count(&|p| matches!(p.status, PointStatus::StickPhases { .. })),
        "locked": count(&|p| p.status == PointStatus::Locked),
        "failed": count(&|p| matches!(p.status, PointStatus::Failed { .. })),
        "hb1_no_non_stop_solution": count(&|p| !p.hb1_non_stop),
        "mhb_failed": count(&|p| p.mhb.is_err() && p.numeric.is_some()),
    })
}

/// The grid's warnings: points with no time-domain steady state, HB1 withheld where it has a
/// non-stop solution in principle (e.g. several amplitudes: a cubic spring's fold: say where,
/// so that no map of its errors hides it), and MHB failures.
fn grid_warnings(grid: &ValidationGrid, counts: &Value) -> Vec<String> {
    let mut warnings = Vec::new();
    let failed_n = counts["failed"].as_u64().unwrap_or(0);
    if failed_n > 0 {
        warnings.push(format!(
            "{failed_n} grid points have no time-domain steady state (status `failed`)"
        ));
    }
    let hb1_withheld: Vec<&MethodFailure> = grid
        .points
        .iter()
        .filter_map(|p| match (&p.hb1, p.hb1_non_stop) {
            (Err(reason), true) => Some(reason),
            _ => None,
        })
        .collect();
    if let Some(first) = hb1_withheld.first() {
        warnings.push(format!(
            "first-order harmonic balance withheld at {} grid points (hb1_status `failed`), e.g.: {first}",
            hb1_withheld.len()
        ));
    }
    let mhb_failed = counts["mhb_failed"].as_u64().unwrap_or(0);
    if mhb_failed > 0 {
        warnings.push(format!(
            "the multi-harmonic balance failed at {mhb_failed} grid points"
        ));
    }
    warnings
}

/// The two error maps (HB1's and the MHB's log10 relative a1 error) as SVG and PNG files.
fn error_maps(grid: &ValidationGrid, name: &str) -> Result<[OutputFile; 4], Error> {
    let hb1_unsolved = |p: &ValidationPoint| match (&p.hb1, p.hb1_non_stop) {
        (Ok(_), _) => None,
        (Err(_), false) => Some(3),
        (Err(_), true) => Some(4),
    };
    let hb1_svg = error_map(
        grid,
        &|p| p.hb1_errors.a1,
        &hb1_unsolved,
        &format!("{name}: first-order HB, log10 |a1 − a1_num|/a1_num"),
    )?;
    let mhb_svg = error_map(
        grid,
        &|p| p.mhb_errors.a1,
        &|p| p.mhb.is_err().then_some(5),
        &format!(
            "{name}: MHB (H = {}), log10 |a1 − a1_num|/a1_num",
            grid.mhb_harmonics
        ),
    )?;
    let [hb1_svg, hb1_png] = crate::output::svg_and_png("validation", hb1_svg)?;
    let [mhb_svg, mhb_png] = crate::output::svg_and_png("validation_mhb", mhb_svg)?;
    Ok([hb1_svg, hb1_png, mhb_svg, mhb_png])
}

#[cfg(test)]
mod tests {
    use super::*;
    use washboard_compute::Execution;
    use washboard_compute::steady::quarter_car_on_harmonic_road;
    use washboard_harmonic::hb1::QuarterCarGroups;
    use washboard_scenario::{QuarterGroup, Scenario, StudySpec, from_value};

    fn scenario() -> Scenario {
        from_value(
            json!({
                "vehicle": { "type": "quarter_car", "mass": 2.0,
                    "suspension": { "stiffness": 8.0, "damping": 0.8, "friction": 0.0 } },
                "road": { "profile": { "type": "harmonic", "wavelength": 3.0, "amplitude": 0.5 },
                          "ring_wavelengths": 1, "samples_per_wavelength": 64 },
                "speed": 1.0,
                "study": { "type": "hb_validation",
                           "x": { "group": "eta", "from": 2.0, "to": 0.4, "n": 4 },
                           "y": { "group": "r", "from": 0.0, "to": 0.3, "n": 3 } }
            }),
            "t",
        )
        .unwrap()
    }

    /// Setting the groups on a car with m ≠ 1, c ≠ 1, û ≠ 1 gives back exactly those groups (to
    /// round-off of the divisions: 1e-14 relative).
    #[test]
    fn set_groups_round_trip() {
        let s = scenario();
        let (car, road) = quarter_car_on_harmonic_road(&s).unwrap();
        let (mut c, mut v) = (car, s.speed);
        for (g, val) in [
            (QuarterGroup::Eta, 1.3),
            (QuarterGroup::Beta, 0.35),
            (QuarterGroup::Zeta, -0.4),
            (QuarterGroup::R, 0.2),
        ] {
            set_quarter_group(&mut c, &mut v, &road, g, val).unwrap();
        }
        let groups =
            QuarterCarGroups::from_physical(&c, v, road.wavenumber(), road.amplitude).unwrap();
        for (got, want) in [
            (groups.eta, 1.3),
            (groups.beta, 0.35),
            (groups.zeta, -0.4),
            (groups.r, 0.2),
        ] {
            assert!((got - want).abs() <= 1e-14 * want.abs(), "{got} vs {want}");
        }
        assert!(set_quarter_group(&mut c, &mut v, &road, QuarterGroup::Eta, 0.0).is_err());
        assert!(set_quarter_group(&mut c, &mut v, &road, QuarterGroup::Zeta, 1.5).is_err());
        assert!(set_quarter_group(&mut c, &mut v, &road, QuarterGroup::R, f64::NAN).is_err());
    }

    /// Same bytes serially and on pools of 1 and 3 threads (points collected in index order).
    #[test]
    fn bit_identical_at_any_thread_count() {
        let s = scenario();
        let StudySpec::HbValidation { x, y, .. } = &s.study else {
            unreachable!()
        };
        let csv = |grid: &ValidationGrid| outputs(grid, "t").unwrap().files[0].contents.clone();
        let serial =
            csv(&compute(&BasePoint::of(&s).unwrap(), x, y, 4, 4, Execution::Serial).unwrap());
        for threads in [1, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let par = pool.install(|| {
                compute(&BasePoint::of(&s).unwrap(), x, y, 4, 4, Execution::Parallel).unwrap()
            });
            assert_eq!(csv(&par), serial, "{threads} threads");
        }
    }

    /// A progressive spring (c₃ = 40 N/m³, û = 0.5 m, c = 8 N/m: κ₃ = c₃û²/c = 1.25) over η × ζ:
    /// every grid point's MHB (H = 16) matches the time domain to 1e-5 (its bilinear truncation
    /// error, README) and HB1 to the Duffing first-order error (< 5 %) — before the cubic term was
    /// balanced these were the answers for the linear spring (errors of tens of per cent).
    #[test]
    fn a_cubic_spring_is_validated_against_the_time_domain() {
        let mut v = serde_json::to_value(json!({
            "vehicle": { "type": "quarter_car", "mass": 2.0,
                "suspension": { "stiffness": 8.0, "damping": 0.8, "cubic_stiffness": 40.0 } },
            "road": { "profile": { "type": "harmonic", "wavelength": 3.0, "amplitude": 0.5 },
                      "ring_wavelengths": 1, "samples_per_wavelength": 64 },
            "speed": 1.0,
            "study": { "type": "hb_validation",
                       "x": { "group": "eta", "from": 0.6, "to": 2.0, "n": 3 },
                       "y": { "group": "zeta", "from": 0.0, "to": 0.5, "n": 2 } }
        }))
        .unwrap();
        v["solver"] = json!({ "rtol": 1e-11, "atol": 1e-13 });
        let s = from_value(v, "t").unwrap();
        let StudySpec::HbValidation { x, y, .. } = &s.study else {
            unreachable!()
        };
        let grid = compute(&BasePoint::of(&s).unwrap(), x, y, 4, 16, Execution::Serial).unwrap();
        for p in &grid.points {
            assert!(p.groups.cubic > 0.1, "{:?}", p.groups);
            assert_eq!(p.status, PointStatus::NonStop, "{:?}", p.groups);
            assert!(
                p.mhb_errors.a1 < 1e-5,
                "{:?}: MHB {:?}",
                p.groups,
                p.mhb_errors
            );
            assert!(
                p.hb1_errors.a1 < 5e-2,
                "{:?}: HB1 {:?}",
                p.groups,
                p.hb1_errors
            );
        }
    }

    /// A decreasing axis is drawn (the heat map needs increasing nodes) and equal groups are an
    /// error.
    #[test]
    fn decreasing_axis_and_equal_groups() {
        let s = scenario();
        let StudySpec::HbValidation { x, .. } = &s.study else {
            unreachable!()
        };
        assert!(compute(&BasePoint::of(&s).unwrap(), x, x, 2, 2, Execution::Serial).is_err());
        let base = BasePoint::of(&s).unwrap();
        let out = outputs(&compute_study(&s, base.car, base.road, false).unwrap(), "t").unwrap();
        assert_eq!(
            out.files.len(),
            5,
            "the CSV and two maps, each as SVG and PNG"
        );
        assert_eq!(out.summary["counts"]["points"], 12);
    }
}
