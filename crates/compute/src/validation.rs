//! The `hb_validation` grid: first-order and multi-harmonic balance against the time domain at
//! every point of a grid over two quarter-car groups (each point one
//! [`crate::steady::compare`]), points independent and collected in index order, so the
//! result is bit-identical at any thread count.

use super::Execution;
use super::steady::{compare, quarter_car_on_harmonic_road};
use num_complex::Complex64;
use rayon::prelude::*;
use std::f64::consts::{PI, TAU};
use washboard_error::Error;
use washboard_harmonic::HarmonicError;
use washboard_harmonic::hb1::{Hb1Solution, QuarterCarGroups, solve_hb1};
use washboard_harmonic::mhb::MhbSolution;
use washboard_road::HarmonicRoad;
use washboard_scenario::{Axis, QuarterGroup, Scenario, SolverSpec, StudySpec};
use washboard_vehicle::QuarterCar;
use washboard_vehicle::hybrid::Regime;

fn failed(message: impl Into<String>) -> Error {
    Error::study_value("hb_validation", message)
}

/// The steady state of one method in the paper's normalisation (NaN where unavailable).
#[derive(Debug, Clone, PartialEq)]
pub struct MethodResult {
    /// Mean `a0` of `x = (y − u)/û` [-].
    pub a0: f64,
    /// First-harmonic amplitude `a1` of x [-].
    pub a1: f64,
    /// Phase lag ε [rad] of x behind the road.
    pub eps: f64,
    /// Force harmonics 0..=H of `n = F/(c û)` [-]: entry 0 the signed mean, then amplitudes.
    pub force: Vec<f64>,
}

/// Errors of one method against the time domain (definitions in the module docs; NaN where
/// either side has no value).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// `|a0 − a0_num| / a1_num` [-].
    pub a0: f64,
    /// `|a1 − a1_num| / a1_num` [-].
    pub a1: f64,
    /// `|ε − ε_num|` wrapped into [0, π] [rad].
    pub eps: f64,
    /// `max_{j=1..H} ||n_j| − |n_j^num|| / |n_1^num|` [-].
    pub force: f64,
}

impl Errors {
    /// All NaN (no comparison possible).
    pub const NONE: Errors = Errors {
        a0: f64::NAN,
        a1: f64::NAN,
        eps: f64::NAN,
        force: f64::NAN,
    };

    /// The errors of `method` against `numeric` over force harmonics 1..=`harmonics`.
    pub fn between(method: &MethodResult, numeric: &MethodResult, harmonics: usize) -> Self {
        let d = method.eps - numeric.eps;
        let wrapped = d - TAU * (d / TAU).round();
        let base = numeric.force.get(1).copied().unwrap_or(f64::NAN);
        let force = (1..=harmonics)
            .map(|j| {
                let a = method.force.get(j).copied().unwrap_or(0.0);
                let b = numeric.force.get(j).copied().unwrap_or(f64::NAN);
                (a - b).abs() / base
            })
            .fold(f64::NEG_INFINITY, f64::max);
        Errors {
            a0: (method.a0 - numeric.a0).abs() / numeric.a1,
            a1: (method.a1 - numeric.a1).abs() / numeric.a1,
            eps: wrapped.abs(),
            force: if harmonics == 0 { f64::NAN } else { force },
        }
    }

    /// The error named `key` (`a0`, `a1`, `eps`, `force`).
    pub fn get(&self, key: &str) -> f64 {
        match key {
            "a0" => self.a0,
            "a1" => self.a1,
            "eps" => self.eps,
            _ => self.force,
        }
    }
}

/// The time domain's regime at a grid point.
#[derive(Debug, Clone, PartialEq)]
pub enum PointStatus {
    /// The element never sticks.
    NonStop,
    /// The friction element sticks `per_period` times per period.
    StickPhases {
        /// Stick phases per period.
        per_period: usize,
    },
    /// η² ≤ r: the suspension never slips (a0 not unique; no errors computed).
    Locked,
    /// The time domain found no steady state.
    Failed {
        /// Why.
        reason: String,
    },
}

impl PointStatus {
    /// The status string of `summary.json` (`non_stop`, `stick_phases`, `locked`, `failed`).
    pub fn key(&self) -> &'static str {
        match self {
            PointStatus::NonStop => "non_stop",
            PointStatus::StickPhases { .. } => "stick_phases",
            PointStatus::Locked => "locked",
            PointStatus::Failed { .. } => "failed",
        }
    }

    /// The `regime` code of `validation.csv`: 0 non-stop, 1 stick phases, 2 locked, 3 failed.
    pub fn code(&self) -> f64 {
        match self {
            PointStatus::NonStop => 0.0,
            PointStatus::StickPhases { .. } => 1.0,
            PointStatus::Locked => 2.0,
            PointStatus::Failed { .. } => 3.0,
        }
    }
}

/// Why a balance has no result at a grid point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MethodFailure {
    /// The balance itself has no solution there, or did not converge.
    #[error(transparent)]
    Balance(#[from] HarmonicError),
    /// Not computed, because the time domain it is compared with failed.
    #[error("not computed: the time domain failed")]
    NotComputed,
}

/// One grid point: the groups, the three steady states and the errors.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationPoint {
    /// The dimensionless groups at this point.
    pub groups: QuarterCarGroups,
    /// The time domain's regime.
    pub status: PointStatus,
    /// `4r/π < η²`: the bound under which HB1 has a non-stop solution.
    pub hb1_non_stop: bool,
    /// Time-domain steady state (`None` when it failed).
    pub numeric: Option<MethodResult>,
    /// First-order HB, or why there is none.
    pub hb1: Result<MethodResult, MethodFailure>,
    /// Multi-harmonic balance, or why it failed.
    pub mhb: Result<MethodResult, MethodFailure>,
    /// HB1 against the time domain.
    pub hb1_errors: Errors,
    /// MHB against the time domain.
    pub mhb_errors: Errors,
}

fn amplitudes(harmonics: &[Complex64], n: usize) -> Vec<f64> {
    harmonics
        .iter()
        .take(n + 1)
        .enumerate()
        .map(|(j, c)| if j == 0 { c.re } else { c.norm() })
        .collect()
}

fn hb1_result(h: &Hb1Solution, harmonics: usize) -> MethodResult {
    MethodResult {
        a0: h.a0,
        a1: h.a1,
        eps: h.eps,
        force: amplitudes(&h.force_harmonics(harmonics), harmonics),
    }
}

fn mhb_result(m: &MhbSolution, harmonics: usize) -> MethodResult {
    let x1 = m.displacement.get(1).copied().unwrap_or_default();
    MethodResult {
        a0: m.displacement.first().map_or(f64::NAN, |c| c.re),
        a1: x1.norm(),
        eps: -x1.arg(),
        force: amplitudes(&m.force, harmonics),
    }
}

/// Sets dimensionless `group` to `value` on a quarter car at `speed` v [m/s] on `road` (see
/// [`washboard_scenario::groups::set_quarter_group`]).
///
/// # Errors
/// A value outside the group's domain, or a car without positive mass and stiffness.
pub fn set_quarter_group(
    car: &mut QuarterCar,
    speed: &mut f64,
    road: &HarmonicRoad,
    group: QuarterGroup,
    value: f64,
) -> Result<(), Error> {
    washboard_scenario::groups::set_quarter_group(car, speed, road, group, value)
        .map_err(|e| failed(e.message))
}

pub use washboard_scenario::groups::{quarter_key as group_key, quarter_symbol as group_symbol};

/// HB1, MHB (with `mhb_harmonics` harmonics) and the time domain for one quarter car at `speed`
/// v [m/s] on `road`, compared over force harmonics 1..=`harmonics`. Never fails for a valid car:
/// a failed time domain is [`PointStatus::Failed`].
pub fn validate_point(
    car: &QuarterCar,
    road: &HarmonicRoad,
    speed: f64,
    harmonics: usize,
    mhb_harmonics: usize,
    solver: &SolverSpec,
) -> Result<ValidationPoint, Error> {
    let groups = QuarterCarGroups::from_physical(car, speed, road.wavenumber(), road.amplitude)
        .map_err(|e| Error::study("hb_validation", e))?;
    let hb1_non_stop = 4.0 * groups.r / PI < groups.eta * groups.eta;
    let cmp = match compare(car, road, speed, harmonics, mhb_harmonics, solver) {
        Ok(cmp) => cmp,
        Err(e) => {
            return Ok(ValidationPoint {
                groups,
                status: PointStatus::Failed {
                    reason: e.to_string(),
                },
                hb1_non_stop,
                numeric: None,
                hb1: solve_hb1(&groups)
                    .map(|h| hb1_result(&h, harmonics))
                    .map_err(MethodFailure::Balance),
                mhb: Err(MethodFailure::NotComputed),
                hb1_errors: Errors::NONE,
                mhb_errors: Errors::NONE,
            });
        }
    };
    let num = &cmp.numeric;
    let status = match num.regime {
        Regime::NonStop => PointStatus::NonStop,
        Regime::StickPhases { per_period } => PointStatus::StickPhases { per_period },
        Regime::Locked => PointStatus::Locked,
    };
    let numeric = MethodResult {
        a0: num.a0,
        a1: num.a1,
        eps: num.eps,
        force: num.force_harmonics.clone(),
    };
    let hb1 = cmp
        .hb1
        .map(|h| hb1_result(&h, harmonics))
        .map_err(MethodFailure::Balance);
    let mhb = cmp
        .mhb
        .map(|m| mhb_result(&m, harmonics))
        .map_err(MethodFailure::Balance);
    let errors = |m: &Result<MethodResult, MethodFailure>| match (m, &status) {
        (Ok(m), PointStatus::NonStop | PointStatus::StickPhases { .. }) => {
            Errors::between(m, &numeric, harmonics)
        }
        _ => Errors::NONE,
    };
    let (hb1_errors, mhb_errors) = (errors(&hb1), errors(&mhb));
    Ok(ValidationPoint {
        groups,
        status,
        hb1_non_stop,
        numeric: Some(numeric),
        hb1,
        mhb,
        hb1_errors,
        mhb_errors,
    })
}

/// A computed validation grid: axis values and the points, row-major with one row per y value.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationGrid {
    /// Group of the horizontal axis.
    pub x_group: QuarterGroup,
    /// Group of the vertical axis.
    pub y_group: QuarterGroup,
    /// Values of the x group.
    pub x: Vec<f64>,
    /// Values of the y group.
    pub y: Vec<f64>,
    /// `points[iy · x.len() + ix]`.
    pub points: Vec<ValidationPoint>,
    /// Force harmonics 1..=H compared.
    pub harmonics: usize,
    /// Harmonics of the MHB.
    pub mhb_harmonics: usize,
}

/// The base point of a validation grid as the plan resolved it: the lumped quarter car, the
/// harmonic road, the speed v [m/s] and the solver settings.
#[derive(Debug, Clone, Copy)]
pub struct BasePoint<'a> {
    /// The lumped quarter car.
    pub car: QuarterCar,
    /// The harmonic road.
    pub road: HarmonicRoad,
    /// Speed v [m/s].
    pub speed: f64,
    /// Integrator and steady-state settings.
    pub solver: &'a SolverSpec,
}

impl<'a> BasePoint<'a> {
    /// The scenario's quarter car on its harmonic road (an error for any other vehicle or road).
    pub fn of(scenario: &'a Scenario) -> Result<Self, Error> {
        let (car, road) = quarter_car_on_harmonic_road(scenario)?;
        Ok(Self {
            car,
            road,
            speed: scenario.speed,
            solver: &scenario.solver,
        })
    }
}

/// Computes the grid `x` × `y` about the base point (a scenario's `study` is not read).
///
/// # Errors
/// Equal groups on both axes, or an axis value outside its group's domain (checked before any
/// work).
pub fn compute(
    base: &BasePoint,
    x: &Axis<QuarterGroup>,
    y: &Axis<QuarterGroup>,
    harmonics: usize,
    mhb_harmonics: usize,
    execution: Execution,
) -> Result<ValidationGrid, Error> {
    let hidden = indicatif::ProgressBar::hidden();
    compute_with_progress(base, x, y, harmonics, mhb_harmonics, execution, &hidden)
}

/// [`compute`], advancing `progress` by one per finished grid point.
pub fn compute_with_progress(
    base: &BasePoint,
    x: &Axis<QuarterGroup>,
    y: &Axis<QuarterGroup>,
    harmonics: usize,
    mhb_harmonics: usize,
    execution: Execution,
    progress: &indicatif::ProgressBar,
) -> Result<ValidationGrid, Error> {
    if x.group == y.group {
        return Err(failed("the two axes must vary different groups"));
    }
    let (car, road, speed) = (base.car, base.road, base.speed);
    let (xs, ys) = (x.values(), y.values());
    for (axis, values, path) in [(x, &xs, "study.x"), (y, &ys, "study.y")] {
        for &v in values.iter() {
            set_quarter_group(&mut car.clone(), &mut speed.clone(), &road, axis.group, v)
                .map_err(|e| failed(format!("{path}: {e}")))?;
        }
    }
    let nx = xs.len();
    let point = |i: usize| -> Result<ValidationPoint, Error> {
        let (mut c, mut v) = (car, speed);
        set_quarter_group(&mut c, &mut v, &road, y.group, ys[i / nx])?;
        set_quarter_group(&mut c, &mut v, &road, x.group, xs[i % nx])?;
        let result = validate_point(&c, &road, v, harmonics, mhb_harmonics, base.solver);
        progress.inc(1);
        result
    };
    let n = nx * ys.len();
    let points: Vec<ValidationPoint> = match execution {
        Execution::Serial => (0..n).map(point).collect::<Result<_, _>>()?,
        Execution::Parallel => (0..n)
            .into_par_iter()
            .map(point)
            .collect::<Result<_, _>>()?,
    };
    Ok(ValidationGrid {
        x_group: x.group,
        y_group: y.group,
        x: xs,
        y: ys,
        points,
        harmonics,
        mhb_harmonics,
    })
}

/// Computes the scenario's `hb_validation` grid about the planned quarter car `car` on the
/// harmonic road `road` (points in parallel on rayon's global pool), with a progress bar over
/// the points when `progress`. Of the scenario it reads the study, the name, the speed and the
/// solver settings.
pub fn compute_study(
    scenario: &Scenario,
    car: QuarterCar,
    road: HarmonicRoad,
    progress: bool,
) -> Result<ValidationGrid, Error> {
    let StudySpec::HbValidation {
        x,
        y,
        harmonics,
        mhb_harmonics,
    } = &scenario.study
    else {
        return Err(Error::WrongStudy {
            study: "hb_validation",
        });
    };
    let points = (x.n * y.n) as u64;
    let bar = if progress {
        indicatif::ProgressBar::new(points)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} points, eta {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    bar.set_message(scenario.name.clone());
    let base = BasePoint {
        car,
        road,
        speed: scenario.speed,
        solver: &scenario.solver,
    };
    let grid = compute_with_progress(
        &base,
        x,
        y,
        *harmonics,
        *mhb_harmonics,
        Execution::Parallel,
        &bar,
    );
    bar.finish_and_clear();
    grid
}
