//! The `map` study: V, sgn(V − 1) or Δε of one passage over two dimensionless groups (the paper's
//! Figs 2–4).
//!
//! Each grid point is the scenario with the two groups set ([`washboard_scenario::groups::set_group`]), its
//! linear passage gain `G` and `V e^{iΔε} = 1 + p G f²` (see [`super::amplification`]). Points are
//! independent pure functions of their two group values, computed row by row (rayon over rows),
//! so the result is bit-identical at any thread count. A point where the undamped response is
//! singular (exact resonance) holds NaN (`null` in `summary.json`) and is counted.
//!
//! Summary fields: `quantity`, `x_group`, `y_group`, `x`, `y`, `values` (one row per y value, one
//! column per x value), `min`, `max` (of the finite values), `p_hat` (= p·c_ref·f², the effective
//! p̂), `counts` (`V > 1`, `V < 1`, `V = 1`, singular), `p_hat_critical` (the largest
//! `−2 Re Ĝ/|Ĝ|²` over the points where both groups are > 0, with its place: above it `V > 1` at
//! every such point), and `zero_edges` (V's range along each axis value 0, where it lies on the
//! map).
//!
//! Files: `map.csv`, long format, one row per grid point, rows ordered y-major (every x for the
//! first y, then the next y), columns `<x group>,<y group>,V,delta_eps,growth_sign`; and `map.svg`
//! ([`washboard_plot::heatmap`]).

use super::StudyOutput;
use crate::output::Csv;
use serde_json::{Map, Value, json};
pub use washboard_compute::Execution;
pub use washboard_compute::map::{
    MapGrid, MapPoint, MapResult, compute, compute_result, growth_sign,
};
use washboard_error::Error;
use washboard_plot::RGBColor;
use washboard_plot::heatmap::{self, Class, HeatMap, Palette, Scale};
use washboard_scenario::groups;
use washboard_scenario::{Axis, MapGroup, MapQuantity, Scenario};

fn quantity_key(q: MapQuantity) -> &'static str {
    match q {
        MapQuantity::Amplification => "V",
        MapQuantity::GrowthSign => "growth_sign",
        MapQuantity::DeltaEps => "delta_eps",
    }
}

/// The summary fields and files of a computed map (see the module docs).
pub fn outputs(
    grid: &MapGrid,
    quantity: MapQuantity,
    x: &Axis<MapGroup>,
    y: &Axis<MapGroup>,
    title: &str,
) -> Result<StudyOutput, Error> {
    let nx = grid.x.len();
    let values = grid.values(quantity);
    let (lo, hi) = finite_range(values.iter().copied());
    let mut summary = Map::new();
    summary.insert("quantity".into(), quantity_key(quantity).into());
    summary.insert("x_group".into(), groups::key(x.group).into());
    summary.insert("y_group".into(), groups::key(y.group).into());
    summary.insert("x".into(), grid.x.clone().into());
    summary.insert("y".into(), grid.y.clone().into());
    let rows: Vec<Value> = values.chunks(nx).map(|r| Value::from(r.to_vec())).collect();
    summary.insert("values".into(), Value::Array(rows));
    summary.insert("min".into(), Value::from(lo));
    summary.insert("max".into(), Value::from(hi));
    summary.insert("p_hat".into(), Value::from(grid.p_hat));
    let count = |f: &dyn Fn(f64) -> bool| grid.points.iter().filter(|p| f(p.v)).count();
    summary.insert(
        "counts".into(),
        json!({
            "above_one": count(&|v| v > 1.0),
            "below_one": count(&|v| v < 1.0),
            "equal_one": count(&|v| v == 1.0),
            "singular": count(&|v| v.is_nan()),
        }),
    );
    summary.insert("p_hat_critical".into(), p_hat_critical(grid));
    summary.insert("zero_edges".into(), zero_edges(grid, x, y));
    let svg = map_svg(grid, quantity, &values, (lo, hi), x, y, title)?;
    let [svg, png] = crate::output::svg_and_png("map", svg)?;
    Ok(StudyOutput {
        summary,
        files: vec![map_csv(grid, x, y).into_file("map.csv"), svg, png],
        warnings: Vec::new(),
    })
}

/// The least and the greatest finite value (∞ and −∞ when there is none).
fn finite_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        })
}

/// The largest critical p̂ over the points where both groups are > 0, and where it is (null
/// when no point has one).
fn p_hat_critical(grid: &MapGrid) -> Value {
    let mut crit: Option<(f64, f64, f64)> = None;
    for (iy, &yv) in grid.y.iter().enumerate() {
        for (ix, &xv) in grid.x.iter().enumerate() {
            let c = grid.at(ix, iy).p_hat_critical;
            if xv > 0.0 && yv > 0.0 && c.is_finite() && crit.is_none_or(|(best, _, _)| c > best) {
                crit = Some((c, xv, yv));
            }
        }
    }
    crit.map_or(
        Value::Null,
        |(c, xv, yv)| json!({ "value": c, "x": xv, "y": yv }),
    )
}

/// The range of V along the grid's edges where a group is zero, keyed by the group that
/// varies along that edge.
fn zero_edges(grid: &MapGrid, x: &Axis<MapGroup>, y: &Axis<MapGroup>) -> Value {
    let nx = grid.x.len();
    let range = |vs: &mut dyn Iterator<Item = f64>| {
        let (a, b) = finite_range(vs);
        json!({ "V_min": a, "V_max": b })
    };
    let mut edges = Map::new();
    if let Some(iy) = grid.y.iter().position(|&v| v == 0.0) {
        let mut it = (0..nx).map(|ix| grid.at(ix, iy).v);
        edges.insert(groups::key(y.group).into(), range(&mut it));
    }
    if let Some(ix) = grid.x.iter().position(|&v| v == 0.0) {
        let mut it = (0..grid.y.len()).map(|iy| grid.at(ix, iy).v);
        edges.insert(groups::key(x.group).into(), range(&mut it));
    }
    Value::Object(edges)
}

/// `map.csv`: both groups, V, Δε [rad] and sgn(V − 1) per grid point, row by row.
fn map_csv(grid: &MapGrid, x: &Axis<MapGroup>, y: &Axis<MapGroup>) -> Csv {
    let mut csv = Csv::new([
        groups::key(x.group),
        groups::key(y.group),
        "V",
        "delta_eps",
        "growth_sign",
    ]);
    for (iy, &yv) in grid.y.iter().enumerate() {
        for (ix, &xv) in grid.x.iter().enumerate() {
            let p = grid.at(ix, iy);
            csv.push(vec![xv, yv, p.v, p.delta_eps, growth_sign(p.v)]);
        }
    }
    csv
}

/// The heat map of `quantity` (its `values`, finite range `lo..hi`) with V's contours (Δε's
/// own for the phase map).
fn map_svg(
    grid: &MapGrid,
    quantity: MapQuantity,
    values: &[f64],
    (lo, hi): (f64, f64),
    x: &Axis<MapGroup>,
    y: &Axis<MapGroup>,
    title: &str,
) -> Result<String, Error> {
    let v_field = grid.values(MapQuantity::Amplification);
    let (levels, contour_field, prefix, scale) = match quantity {
        MapQuantity::Amplification => (
            heatmap::nice_levels(lo, hi, 8),
            &v_field[..],
            "",
            Scale::Continuous {
                label: "V",
                palette: Palette::Sequential,
            },
        ),
        MapQuantity::GrowthSign => (
            vec![1.0],
            &v_field[..],
            "V = ",
            Scale::Classes(&SIGN_CLASSES),
        ),
        MapQuantity::DeltaEps => (
            heatmap::nice_levels(lo, hi, 8),
            values,
            "",
            Scale::Continuous {
                label: "Δε [rad]",
                palette: Palette::Sequential,
            },
        ),
    };
    Ok(heatmap::render_svg(&HeatMap {
        x: &grid.x,
        y: &grid.y,
        values,
        contour_values: contour_field,
        levels: &levels,
        label_every: 1,
        label_prefix: prefix,
        x_label: groups::symbol(x.group),
        y_label: groups::symbol(y.group),
        title,
        scale,
        masks: &[],
        nan_label: "V = ∞ (undamped resonance)",
        marker: symmetric_point(x.group, y.group),
    })?)
}

/// The classes of the `growth_sign` map: sgn(V − 1) = +1, −1, 0.
const SIGN_CLASSES: [Class<'static>; 3] = [
    Class {
        value: 1.0,
        label: "V > 1: grows",
        color: RGBColor(228, 106, 86),
    },
    Class {
        value: -1.0,
        label: "V < 1: decays",
        color: RGBColor(92, 142, 214),
    },
    Class {
        value: 0.0,
        label: "V = 1",
        color: RGBColor(255, 255, 255),
    },
];

/// The symmetric car (ξ = γ = 1) where the axes are ξ and γ (the paper's Fig. 2 marks it).
fn symmetric_point(x: MapGroup, y: MapGroup) -> Option<(f64, f64, &'static str)> {
    match (x, y) {
        (MapGroup::Xi, MapGroup::Gamma) | (MapGroup::Gamma, MapGroup::Xi) => {
            Some((1.0, 1.0, " symmetry"))
        }
        _ => None,
    }
}

/// The summary fields and files of a map result, with a warning for singular points.
pub fn result_outputs(r: &MapResult, scenario: &Scenario) -> Result<StudyOutput, Error> {
    let mut out = outputs(&r.grid, r.quantity, &r.x, &r.y, &scenario.name)?;
    let singular = r.grid.points.iter().filter(|p| p.v.is_nan()).count();
    if singular > 0 {
        out.warnings.push(format!(
            "{singular} map points lie exactly on an undamped resonance (V = ∞): null in `values`"
        ));
    }
    Ok(out)
}
