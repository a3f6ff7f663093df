//! The quarter car's steady state on the harmonic road, computed three ways (the time domain,
//! the first-order and the multi-harmonic balance), and the numerical force trace: what the
//! `steady_state` study shows and `hb_validation` repeats over a grid.
//!
//! The numerical steady state is the event-aware integrator (DOPRI5, or DOP853 on request) on
//! the analytic road: periods `T = λ/v` from the first-order HB orbit (or `x = 0, w = 0` where
//! HB1 has no non-stop solution) until the state at a period start repeats, then one recorded
//! period whose Fourier coefficients are integrated on the dense output.

use nalgebra::Vector2;
use num_complex::Complex64;
use washboard_error::Error;
use washboard_harmonic::HarmonicError;
use washboard_harmonic::hb1::{Hb1Solution, QuarterCarGroups, solve_hb1};
use washboard_harmonic::linear::LinearQuarterCar;
use washboard_harmonic::mhb::{MhbConfig, MhbSolution, MhbSolver};
use washboard_integrator::{Observer, Segment, Start, integrate};
pub use washboard_plan::solver::{
    integrator_options, quarter_car_on_harmonic_road, steady_settings,
};
use washboard_road::HarmonicRoad;
use washboard_scenario::{Scenario, SolverSpec, StudySpec};
use washboard_vehicle::hybrid::{
    HarmonicSteadyState, QuarterCarModel, WheelMode, harmonic_steady_state,
};
use washboard_vehicle::{QuarterCar, Suspension};

/// Wavelengths shown in `force.csv` / `force.svg`.
pub const PLOT_WAVELENGTHS: usize = 4;
/// Force samples per wavelength in `force.csv`.
pub const PLOT_SAMPLES_PER_WAVELENGTH: usize = 200;

fn failed(what: &'static str, e: impl Into<Error>) -> Error {
    Error::study(what, e)
}

/// Samples the normalised force at sorted times from every smooth piece (the mode is known on
/// each piece, so a sticking element gives `F = −m ü`).
struct ForceSampler<'m, 'r> {
    model: &'m QuarterCarModel<'r, HarmonicRoad>,
    times: &'m [f64],
    next: usize,
    scale: f64,
    out: Vec<f64>,
}

impl Observer<WheelMode, 2> for ForceSampler<'_, '_> {
    fn segment(&mut self, seg: &Segment<'_, WheelMode, 2>) {
        while self.next < self.times.len() && self.times[self.next] <= seg.t_end {
            let t = self.times[self.next];
            let y = seg.eval(t);
            self.out
                .push(self.model.force(*seg.mode, t, &y) * self.scale);
            self.next += 1;
        }
    }
}

/// The numerical normalised force over [`PLOT_WAVELENGTHS`] wavelengths from the recorded
/// period's start, [`PLOT_SAMPLES_PER_WAVELENGTH`] per wavelength: `(times [s], n)`.
fn force_trace(
    car: &QuarterCar,
    road: &HarmonicRoad,
    speed: f64,
    num: &HarmonicSteadyState,
    solver: &SolverSpec,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let model = QuarterCarModel::new(*car, road, speed).map_err(|e| failed("model", e))?;
    let period = road.wavelength / speed;
    let n_plot = PLOT_WAVELENGTHS * PLOT_SAMPLES_PER_WAVELENGTH;
    let t0 = num.start.t;
    let times: Vec<f64> = (0..=n_plot)
        .map(|i| t0 + period * i as f64 / PLOT_SAMPLES_PER_WAVELENGTH as f64)
        .collect();
    let mut sampler = ForceSampler {
        model: &model,
        times: &times,
        next: 0,
        scale: 1.0 / (car.suspension.stiffness * road.amplitude),
        out: Vec::with_capacity(times.len()),
    };
    integrate(
        &model,
        num.start,
        t0 + PLOT_WAVELENGTHS as f64 * period,
        &integrator_options(solver),
        &mut sampler,
    )
    .map_err(|e| failed("force trace", e))?;
    let force = std::mem::take(&mut sampler.out);
    drop(sampler);
    Ok((times, force))
}

/// Everything the study computes, for reuse by `hb_validation`.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// Dimensionless groups.
    pub groups: QuarterCarGroups,
    /// Time-domain steady state.
    pub numeric: HarmonicSteadyState,
    /// First-order HB, or why there is none.
    pub hb1: Result<Hb1Solution, HarmonicError>,
    /// Multi-harmonic balance, or why it failed.
    pub mhb: Result<MhbSolution, HarmonicError>,
}

/// Runs the time domain, HB1 and MHB for one quarter car on one harmonic road.
pub fn compare(
    car: &QuarterCar,
    road: &HarmonicRoad,
    speed: f64,
    harmonics: usize,
    mhb_harmonics: usize,
    solver: &SolverSpec,
) -> Result<Comparison, Error> {
    let groups = QuarterCarGroups::from_physical(car, speed, road.wavenumber(), road.amplitude)
        .map_err(|e| failed("groups", e))?;
    let hb1 = solve_hb1(&groups);
    // Start on the first-order HB orbit where it exists, so that few periods are needed:
    // x = û(a0 + a1 cos(θ − ε)), θ = Ωt + φ, at t = 0.
    let warm = hb1.as_ref().ok().map(|h| {
        let (amp, phi) = (road.amplitude, road.phase);
        let omega = speed * road.wavenumber();
        let y = amp * (phi.cos() + h.a0 + h.a1 * (phi - h.eps).cos());
        let ydot = -amp * omega * (phi.sin() + h.a1 * (phi - h.eps).sin());
        Start::new(0.0, Vector2::new(y, ydot))
    });
    let numeric = harmonic_steady_state(
        car,
        road,
        speed,
        harmonics,
        &integrator_options(solver),
        &steady_settings(solver),
        warm,
    )
    .map_err(|e| failed("time-domain steady state", e))?;
    let mhb = MhbSolver::new(MhbConfig::new(mhb_harmonics)).and_then(|mut solver| {
        let mut unit_road = vec![Complex64::new(0.0, 0.0); mhb_harmonics + 1];
        unit_road[1] = Complex64::new(1.0, 0.0);
        solver.solve(&groups, &unit_road, None)
    });
    Ok(Comparison {
        groups,
        numeric,
        hb1,
        mhb,
    })
}

/// The result of the `steady_state` study: the comparison and the numerical force trace.
#[derive(Debug, Clone)]
pub struct SteadyStateResult {
    /// The car.
    pub car: QuarterCar,
    /// The road.
    pub road: HarmonicRoad,
    /// Speed v [m/s].
    pub speed: f64,
    /// Force harmonics 0..H reported.
    pub harmonics: usize,
    /// Harmonics of the MHB.
    pub mhb_harmonics: usize,
    /// Time domain, HB1 and MHB.
    pub comparison: Comparison,
    /// Times of the force trace [s] (from the recorded period's start).
    pub times: Vec<f64>,
    /// The numerical normalised force `n = F/(c û)` at `times`.
    pub force: Vec<f64>,
    /// The linear car's normalised force response per unit road (ζ = r = 0), if it exists.
    pub linear: Option<Complex64>,
}

/// Computes the study for the plan's quarter car on the harmonic road.
pub fn compute(
    s: &Scenario,
    car: &QuarterCar,
    road: &HarmonicRoad,
) -> Result<SteadyStateResult, Error> {
    let StudySpec::SteadyState {
        harmonics,
        mhb_harmonics,
    } = s.study
    else {
        return Err(Error::WrongStudy {
            study: "steady_state",
        });
    };
    let (car, road) = (*car, *road);
    let cmp = compare(&car, &road, s.speed, harmonics, mhb_harmonics, &s.solver)?;
    let (times, force) = force_trace(&car, &road, s.speed, &cmp.numeric, &s.solver)?;
    let linear = LinearQuarterCar::new(&QuarterCar {
        mass: car.mass,
        suspension: Suspension::linear(car.suspension.stiffness, car.suspension.damping),
    })
    .and_then(|l| l.response(cmp.numeric.omega))
    .map(|h| h / car.suspension.stiffness)
    .ok();
    Ok(SteadyStateResult {
        car,
        road,
        speed: s.speed,
        harmonics,
        mhb_harmonics,
        comparison: cmp,
        times,
        force,
        linear,
    })
}
