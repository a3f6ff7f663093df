//! The `map` grid: V, Δε and the critical p̂ of one passage at every point of a grid over two
//! dimensionless groups. Each point is the scenario with the two groups set
//! ([`washboard_scenario::groups::set_group`]), its linear passage gain `G` and `V e^{iΔε} = 1 + p G f²`;
//! points are independent pure functions of their two group values, computed row by row (rayon
//! over rows), so the result is bit-identical at any thread count. A point exactly on an
//! undamped resonance holds NaN.

use super::Execution;
use super::linear::{LinearPassagePlan, critical_p_hat, linear_vehicle};
use rayon::prelude::*;
use washboard_error::Error;
use washboard_harmonic::HarmonicError;
use washboard_harmonic::linear::amplification;
use washboard_scenario::groups::set_group;
use washboard_scenario::{Axis, MapGroup, MapQuantity, StudySpec};

/// One grid point's results (NaN where the response is singular).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MapPoint {
    /// Amplification V [-].
    pub v: f64,
    /// Phase shift Δε [rad].
    pub delta_eps: f64,
    /// `−2 Re Ĝ/|Ĝ|²` where `Re Ĝ < 0`, else 0: the p̂·f² above which this point amplifies.
    pub p_hat_critical: f64,
}

impl MapPoint {
    /// The value of `quantity` here: V, sgn(V − 1) (0 at V = 1 exactly) or Δε.
    pub fn value(&self, quantity: MapQuantity) -> f64 {
        match quantity {
            MapQuantity::Amplification => self.v,
            MapQuantity::DeltaEps => self.delta_eps,
            MapQuantity::GrowthSign => growth_sign(self.v),
        }
    }
}

/// sgn(V − 1), 0 at V = 1 exactly, NaN for NaN.
pub fn growth_sign(v: f64) -> f64 {
    if v.is_nan() {
        f64::NAN
    } else if v > 1.0 {
        1.0
    } else if v < 1.0 {
        -1.0
    } else {
        0.0
    }
}

/// A computed map: axis values and the points, row-major with one row per y value.
#[derive(Debug, Clone, PartialEq)]
pub struct MapGrid {
    /// Values of the x group.
    pub x: Vec<f64>,
    /// Values of the y group.
    pub y: Vec<f64>,
    /// `points[iy · x.len() + ix]`.
    pub points: Vec<MapPoint>,
    /// The effective p̂ = p·c_ref·f² [-] used.
    pub p_hat: f64,
}

impl MapGrid {
    /// The point at column `ix`, row `iy`.
    pub fn at(&self, ix: usize, iy: usize) -> &MapPoint {
        &self.points[iy * self.x.len() + ix]
    }

    /// All values of `quantity`, row-major.
    pub fn values(&self, quantity: MapQuantity) -> Vec<f64> {
        self.points.iter().map(|p| p.value(quantity)).collect()
    }
}

fn failed(e: impl Into<Error>) -> Error {
    Error::study("map", e)
}

/// Computes the map of one passage over `x` × `y` about the planned base passage (vehicle,
/// speed, wavenumber, the linear law's p, the patch factor; see [`LinearPassagePlan`]).
pub fn compute(
    passage: &LinearPassagePlan,
    x: &Axis<MapGroup>,
    y: &Axis<MapGroup>,
    execution: Execution,
) -> Result<MapGrid, Error> {
    if x.group == y.group {
        return Err(Error::study_value(
            "map",
            "the two axes must vary different groups",
        ));
    }
    let base = passage.base;
    linear_vehicle(&base.vehicle).map_err(failed)?;
    let patch = passage.patch_factor;
    let p_eff = passage.p * patch * patch;
    let c_ref = passage.reference_stiffness;
    let (xs, ys) = (x.values(), y.values());
    // Setting every axis value once up front reports a bad axis before any work.
    for (axis, values) in [(x, &xs), (y, &ys)] {
        for &v in values.iter() {
            set_group(&mut base.clone(), axis.group, v).map_err(|e| failed(Error::Invalid(e)))?;
        }
    }
    let row = |iy: usize| -> Result<Vec<MapPoint>, Error> {
        let mut row_point = base;
        set_group(&mut row_point, y.group, ys[iy]).map_err(|e| failed(Error::Invalid(e)))?;
        // η moves only the speed: the row's vehicle is validated once and reused.
        let row_vehicle = linear_vehicle(&row_point.vehicle).map_err(failed)?;
        xs.iter()
            .map(|&xv| {
                let mut point = row_point;
                set_group(&mut point, x.group, xv).map_err(|e| failed(Error::Invalid(e)))?;
                let vehicle = if x.group == MapGroup::Eta {
                    row_vehicle
                } else {
                    linear_vehicle(&point.vehicle).map_err(failed)?
                };
                match vehicle.passage_gain(point.speed, point.wavenumber) {
                    Ok(g) => {
                        let a = amplification(g, p_eff);
                        Ok(MapPoint {
                            v: a.v,
                            delta_eps: a.delta_eps,
                            p_hat_critical: critical_p_hat(g / c_ref),
                        })
                    }
                    Err(HarmonicError::Resonance { .. }) => Ok(MapPoint {
                        v: f64::NAN,
                        delta_eps: f64::NAN,
                        p_hat_critical: f64::NAN,
                    }),
                    Err(e) => Err(failed(e)),
                }
            })
            .collect()
    };
    let rows: Vec<Vec<MapPoint>> = match execution {
        Execution::Serial => (0..ys.len()).map(row).collect::<Result<_, _>>()?,
        Execution::Parallel => (0..ys.len())
            .into_par_iter()
            .map(row)
            .collect::<Result<_, _>>()?,
    };
    Ok(MapGrid {
        x: xs,
        y: ys,
        points: rows.into_iter().flatten().collect(),
        p_hat: p_eff * c_ref,
    })
}

/// The result of the `map` study: the grid and what it shows.
#[derive(Debug, Clone, PartialEq)]
pub struct MapResult {
    /// The computed grid.
    pub grid: MapGrid,
    /// The quantity shown.
    pub quantity: MapQuantity,
    /// Horizontal axis.
    pub x: Axis<MapGroup>,
    /// Vertical axis.
    pub y: Axis<MapGroup>,
}

/// Computes the `map` study `study` about the planned base passage (rows in parallel on rayon's
/// global pool).
pub fn compute_result(study: &StudySpec, passage: &LinearPassagePlan) -> Result<MapResult, Error> {
    let StudySpec::Map { quantity, x, y } = study else {
        return Err(Error::WrongStudy { study: "map" });
    };
    Ok(MapResult {
        grid: compute(passage, x, y, Execution::Parallel)?,
        quantity: *quantity,
        x: *x,
        y: *y,
    })
}
