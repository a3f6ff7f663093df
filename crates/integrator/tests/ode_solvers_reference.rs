//! Our DOPRI5 ([`washboard_integrator::integrate`], one mode, no switching functions,
//! [`Options::default`]) against `ode_solvers` 0.6.2's `Dopri5` (the reference the crate docs
//! name) on a smooth problem with a closed-form solution: the damped, harmonically forced
//! oscillator
//!
//! `ẍ + 2δ ẋ + ω0² x = cos(Ω t)`, `x(0) = 1`, `ẋ(0) = 0`,
//!
//! with ω0 = 1, δ = 0.1, Ω = 1.3 over [0, 40] (about 8 forcing periods: the transient has decayed
//! by e^{-4}, so both the homogeneous and the particular part are tested).
//!
//! Exact solution (any textbook on forced vibrations, e.g. Meirovitch, *Elements of Vibration
//! Analysis*, §3): `x = x_h + x_p` with the particular part `x_p = A cos Ωt + B sin Ωt`,
//! `A = (ω0² − Ω²)/D`, `B = 2δΩ/D`, `D = (ω0² − Ω²)² + (2δΩ)²`, and the homogeneous part
//! `x_h = e^{−δt}(C1 cos ω_d t + C2 sin ω_d t)`, `ω_d = √(ω0² − δ²)`, fixed by the initial values:
//! `C1 = 1 − A`, `C2 = (δ C1 − Ω B)/ω_d`.
//!
//! Why the error bound below holds: with ω0 = 1 the Euclidean norm of (x, ẋ) is the oscillator's
//! energy norm, which the free damped motion never increases (d/dt (x² + ẋ²) = −4δẋ² ≤ 0), so a
//! local error made at one step is carried to later times without growth. The global error is
//! then at most the sum of the local errors. Both solvers accept a step when Hairer's RMS error
//! norm `√(mean_i (le_i / sc_i)²) ≤ 1`, `sc_i = atol + rtol·|y_i|`, so each accepted local error
//! obeys `|le|₂ ≤ √2·√2·max_i sc_i` (two components). This assumes that the embedded estimate
//! bounds the true local error of the propagated 5th-order solution — the standard heuristic of
//! error-per-step control (the estimate measures the 4th-order solution's error, which is the
//! larger one).
//!
//! Of each other: both implement the same tableau, the same step-size controller and the same
//! initial-step formula, so they take the same steps and differ by rounding only (bound in
//! [`rounding_bound`]). Measured: 948 steps each, max error 1.04e-9 at the step ends and
//! 1.33e-9 on the dense grid (both), distance between the two 6.3e-14 (grid).
//!
//! `ode_solvers` caveat found here: in `Dense` mode its final point (x_end) is pushed as soon
//! as the grid counter reaches x_end, from the step in progress, i.e. extrapolated past that
//! step's end (2.6e-5 error at t = 40 with dx = 0.25); see the grid choice below.

use nalgebra::{SVector, Vector2};
use ode_solvers::{Dopri5, OutputType, System};
use washboard_integrator::{
    Direction, Observer, Options, PiecewiseSmooth, Segment, Start, Transition, integrate,
    integrate_sampled,
};

/// ω0 [rad/s]: 1 makes the Euclidean norm the energy norm (see the module doc).
const OMEGA0: f64 = 1.0;
/// Decay rate δ [1/s] (damping ratio 0.1).
const DELTA: f64 = 0.1;
/// Forcing frequency Ω [rad/s], off resonance.
const OMEGA: f64 = 1.3;
/// End of the interval [s].
const T_END: f64 = 40.0;

/// The damped forced oscillator as a first-order system in (x, ẋ).
#[derive(Clone, Copy)]
struct DampedForced;

impl DampedForced {
    fn field(t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        Vector2::new(
            y[1],
            -2.0 * DELTA * y[1] - OMEGA0 * OMEGA0 * y[0] + (OMEGA * t).cos(),
        )
    }

    /// The closed-form solution (module doc) at `t`.
    fn exact(t: f64) -> SVector<f64, 2> {
        let det = OMEGA0 * OMEGA0 - OMEGA * OMEGA;
        let d = det * det + (2.0 * DELTA * OMEGA).powi(2);
        let a = det / d;
        let b = 2.0 * DELTA * OMEGA / d;
        let wd = (OMEGA0 * OMEGA0 - DELTA * DELTA).sqrt();
        let c1 = 1.0 - a;
        let c2 = (DELTA * c1 - OMEGA * b) / wd;
        let e = (-DELTA * t).exp();
        let (s, c) = (wd * t).sin_cos();
        let (sf, cf) = (OMEGA * t).sin_cos();
        let x = e * (c1 * c + c2 * s) + a * cf + b * sf;
        let v = e * (-DELTA * (c1 * c + c2 * s) + wd * (-c1 * s + c2 * c)) - a * OMEGA * sf
            + b * OMEGA * cf;
        Vector2::new(x, v)
    }

    fn start() -> SVector<f64, 2> {
        Vector2::new(1.0, 0.0)
    }
}

impl PiecewiseSmooth<2> for DampedForced {
    type Mode = ();
    fn num_switching(&self) -> usize {
        0
    }
    fn rhs(&self, _: &(), t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        Self::field(t, y)
    }
    fn switching(&self, _: &(), _: f64, _: &SVector<f64, 2>, _: &mut [f64]) {}
    fn direction(&self, _: &(), _: usize) -> Direction {
        Direction::Inactive
    }
    fn event(&self, m: &(), _: usize, _: f64, _: &SVector<f64, 2>) -> Transition<(), 2> {
        Transition {
            mode: *m,
            state: None,
        }
    }
    fn initial_mode(&self, _: f64, _: &SVector<f64, 2>) {}
}

impl System<f64, SVector<f64, 2>> for DampedForced {
    fn system(&self, t: f64, y: &SVector<f64, 2>, dy: &mut SVector<f64, 2>) {
        *dy = Self::field(t, y);
    }
}

/// Collects the state at the end of every accepted step of our integrator.
#[derive(Default)]
struct StepEnds(Vec<(f64, SVector<f64, 2>)>);

impl Observer<(), 2> for StepEnds {
    fn segment(&mut self, seg: &Segment<'_, (), 2>) {
        self.0.push((seg.t_end, seg.eval(seg.t_end)));
    }
}

/// Largest max-norm distance to the exact solution over `(t, y)` pairs.
fn max_error(points: &[(f64, SVector<f64, 2>)]) -> f64 {
    points
        .iter()
        .map(|(t, y)| (y - DampedForced::exact(*t)).amax())
        .fold(0.0, f64::max)
}

/// Largest |y_i| of the exact solution on a fine grid (the scale of `rtol`).
fn max_magnitude() -> f64 {
    (0..=4000)
        .map(|k| DampedForced::exact(T_END * k as f64 / 4000.0).amax())
        .fold(0.0, f64::max)
}

/// Runs `ode_solvers::Dopri5` with the same tolerances in the given output mode.
fn reference(out: OutputType, dx: f64, opts: &Options) -> (Vec<(f64, SVector<f64, 2>)>, usize) {
    let mut solver = Dopri5::new(
        DampedForced,
        0.0,
        T_END,
        dx,
        DampedForced::start(),
        opts.rtol,
        opts.atol,
    );
    solver.set_output(out);
    let stats = solver.integrate().expect("ode_solvers Dopri5 failed");
    let points = solver
        .x_out()
        .iter()
        .copied()
        .zip(solver.y_out().iter().copied())
        .collect();
    (points, stats.accepted_steps as usize)
}

/// Error bound of the module doc: `N` accepted steps, each contributing at most
/// `2·(atol + rtol·max|y|)` in the Euclidean (energy) norm, which also bounds the max norm.
fn derived_bound(steps: usize, opts: &Options) -> f64 {
    2.0 * steps as f64 * (opts.atol + opts.rtol * max_magnitude())
}

#[test]
fn exact_solution_satisfies_the_ode_and_initial_values() {
    // The oracle itself, checked independently: initial values, and the residual of the ODE
    // from a central difference of ẋ (step 1e-4: truncation ~h²·|x⁗|/6 ≈ 2e-9, round-off
    // ~eps/h ≈ 2e-12; 1e-7 leaves a margin of 50 over both).
    let y0 = DampedForced::exact(0.0);
    assert!((y0 - DampedForced::start()).amax() <= 4.0 * f64::EPSILON);
    let h = 1e-4;
    for k in 1..40 {
        let t = k as f64;
        let dx = (DampedForced::exact(t + h)[0] - DampedForced::exact(t - h)[0]) / (2.0 * h);
        let dv = (DampedForced::exact(t + h)[1] - DampedForced::exact(t - h)[1]) / (2.0 * h);
        let f = DampedForced::field(t, &DampedForced::exact(t));
        assert!((dx - f[0]).abs() <= 1e-7, "x' residual at t = {t}");
        assert!((dv - f[1]).abs() <= 1e-7, "v' residual at t = {t}");
    }
}

#[test]
fn both_dopri5_meet_their_tolerance_at_every_step() {
    let opts = Options::default();
    let mut ends = StepEnds::default();
    let ours = integrate(
        &DampedForced,
        Start::new(0.0, DampedForced::start()),
        T_END,
        &opts,
        &mut ends,
    )
    .unwrap();
    let (theirs, their_steps) = reference(OutputType::Sparse, 0.0, &opts);

    let e_ours = max_error(&ends.0);
    let e_theirs = max_error(&theirs);
    let b_ours = derived_bound(ours.stats.steps, &opts);
    let b_theirs = derived_bound(their_steps, &opts);
    eprintln!(
        "ours: {} steps, max error {e_ours:.3e} (bound {b_ours:.3e}); ode_solvers: {their_steps} steps, max error {e_theirs:.3e} (bound {b_theirs:.3e})",
        ours.stats.steps
    );
    assert!(e_ours <= b_ours, "ours: {e_ours:e} > {b_ours:e}");
    assert!(
        e_theirs <= b_theirs,
        "ode_solvers: {e_theirs:e} > {b_theirs:e}"
    );
    // The project's stated claim for the defaults (Options::rtol's doc): ≥ 8 correct digits,
    // i.e. an error below 1e-8 of the solution's scale.
    let scale = max_magnitude();
    assert!(e_ours <= 1e-8 * scale, "ours: {e_ours:e}");
    assert!(e_theirs <= 1e-8 * scale, "ode_solvers: {e_theirs:e}");

    // Last step ends exactly at T_END for both.
    assert_eq!(ends.0.last().map(|p| p.0), Some(T_END));
    assert_eq!(theirs.last().map(|p| p.0), Some(T_END));

    // Of each other: same tableau, same controller (Hairer's DOPRI5 defaults β = 0.04,
    // safe = 0.9, fac ∈ [0.2, 10] in both), same initial-step formula, so the same steps; the
    // states then differ only by rounding (different summation orders).
    assert_eq!(ours.stats.steps, their_steps, "same step sequence");
    let distance = (ours.y - theirs.last().unwrap().1).amax();
    let rounding = rounding_bound(ours.stats.steps);
    eprintln!("end states differ by {distance:.3e} (rounding bound {rounding:.3e})");
    assert!(distance <= rounding, "{distance:e} > {rounding:e}");
}

/// What two implementations of the same steps may differ by from rounding alone: a few ulps
/// (8) of the solution's scale per step, summed over `steps` without growth (the energy norm
/// does not grow, module doc).
fn rounding_bound(steps: usize) -> f64 {
    8.0 * f64::EPSILON * steps as f64 * max_magnitude()
}

#[test]
fn dense_outputs_agree_with_the_exact_solution_and_each_other() {
    let opts = Options::default();
    // A grid step that does not divide T_END: ode_solvers 0.6.2 pushes its final Dense point
    // (x_end) as soon as the grid counter reaches x_end, from the step in progress, i.e. by
    // extrapolating that step's interpolant past its end (measured: 2.6e-5 error at t = 40
    // with dx = 0.25). With dx = 0.3 the grid never reaches x_end and every point lies inside
    // the step that reports it.
    let dx = 0.3;
    let (theirs, their_steps) = reference(OutputType::Dense, dx, &opts);
    // Sample ours at exactly the times ode_solvers reported (its grid k·dx).
    let times: Vec<f64> = theirs.iter().map(|p| p.0).collect();
    // The grid 0, dx, 2dx, … ≤ T_END, each point once.
    assert_eq!(times.len(), (T_END / dx).floor() as usize + 1);
    let (sol, samples) = integrate_sampled(
        &DampedForced,
        Start::new(0.0, DampedForced::start()),
        T_END,
        &opts,
        &[&times],
    )
    .unwrap();
    let ours: Vec<(f64, SVector<f64, 2>)> = times
        .iter()
        .copied()
        .zip(samples[0].iter().copied())
        .collect();

    // Both interpolants are DOPRI5's 4th-order dense output (Hairer's coefficients), whose
    // error is of the size of the step error: the same bound applies.
    let e_ours = max_error(&ours);
    let e_theirs = max_error(&theirs);
    assert!(
        e_ours <= derived_bound(sol.stats.steps, &opts),
        "ours: {e_ours:e}"
    );
    assert!(
        e_theirs <= derived_bound(their_steps, &opts),
        "ode_solvers: {e_theirs:e}"
    );
    assert!(e_ours <= 1e-8 * max_magnitude(), "ours: {e_ours:e}");
    assert!(
        e_theirs <= 1e-8 * max_magnitude(),
        "ode_solvers: {e_theirs:e}"
    );

    // Of each other: the same steps (asserted in the test above) and the same interpolant
    // coefficients, so only rounding separates them.
    assert_eq!(sol.stats.steps, their_steps, "same step sequence");
    let diff = ours
        .iter()
        .zip(&theirs)
        .map(|(a, b)| (a.1 - b.1).amax())
        .fold(0.0, f64::max);
    eprintln!("dense: ours {e_ours:.3e}, ode_solvers {e_theirs:.3e}, distance {diff:.3e}");
    let rounding = rounding_bound(sol.stats.steps);
    assert!(diff <= rounding, "distance {diff:e} > {rounding:e}");
}
