//! # washboard-integrator
//!
//! Event-aware integration of piecewise-smooth ODEs `y' = f_mode(t, y)`. Knows nothing of
//! vehicles: a system ([`PiecewiseSmooth`]) exposes its modes, the vector field of each, switching
//! functions with the direction in which they fire, and what a crossing does (new mode, optional
//! state jump). [`integrate`] steps with DOPRI5 or DOP853 ([`Method`]), checks the switching
//! functions after every accepted step (at the end and at interior points of the dense output),
//! locates a crossing on the dense output to ~1e-13 s (Illinois) and restarts there: it never
//! steps across a switching surface. Output comes from the interpolant through an [`Observer`]
//! (e.g. [`Sampler`] at requested times), so steps are never shortened for output.
//!
//! Units: the independent variable is called time `t` [s]; states are in the system's units;
//! `atol` is in state units.
//!
//! ## Why not `ode_solvers` directly
//! The workspace pins `ode_solvers` 0.6.2. Read from its source (`src/dopri5.rs`,
//! `src/dop853.rs`, `src/continuous_output_model.rs`):
//! - `Dop853` has no continuous output model at all (no `integrate_with_continuous_output_model`);
//!   its `Dense` mode only writes a fixed grid, so it cannot locate events nor sample at given
//!   times; its node `c₁₂` is stored as 0 (Hairer: 1), which evaluates stage 12 at `t` instead of
//!   `t + h` for non-autonomous systems.
//! - `Dopri5::solout` cannot see the step's dense output (it is borrowed by the integrator), the
//!   last step size is private, every restart rebuilds the stepper, and each step pushes to an
//!   ever-growing result vector and allocates its dense coefficients.
//!
//! So the steppers are written here (same tableaux, Hairer's controller) and `ode_solvers` stays
//! as the reference in tests and benches (`tests/ode_solvers_reference.rs`, `benches/steps.rs`).
//!
//! ## References
//! - Dormand & Prince, J. Comput. Appl. Math. 6 (1980); Hairer, Nørsett & Wanner, *Solving
//!   Ordinary Differential Equations I*, 2nd ed., §II.4–II.6 (DOPRI5, DOP853, dense output).
//! - Dowell & Jarratt, BIT 11 (1971): the Illinois method.

mod detect;
mod dop853_tableau;
mod error;
mod method;
mod options;
mod output;
mod roots;
mod solver;
mod system;

pub use error::IntegratorError;
pub use method::{DenseStep, Method};
pub use options::{Options, STIFF_CHECKS};
pub use output::{EventRecord, Observer, Sampler, Segment, Solution, Start, Stats};
pub use roots::{gauss_legendre, illinois};
pub use solver::integrate;
pub use system::{Direction, PiecewiseSmooth, Transition};

/// Sampled states: one vector per requested list of times, in the lists' order.
pub type Samples<const N: usize> = Vec<Vec<nalgebra::SVector<f64, N>>>;

/// Integrates `sys` from `start` to `t_end` and samples the state at each sorted list of times in
/// `samples` (all inside `[start.t, t_end]`). Returns the solution's end and one vector of states
/// per list.
///
/// # Errors
/// As [`integrate`], and [`IntegratorError::InvalidInput`] for unsorted or out-of-range times.
pub fn integrate_sampled<S, const N: usize>(
    sys: &S,
    start: Start<S::Mode, N>,
    t_end: f64,
    opts: &Options,
    samples: &[&[f64]],
) -> Result<(Solution<S::Mode, N>, Samples<N>), IntegratorError>
where
    S: PiecewiseSmooth<N> + ?Sized,
{
    let mut sampler = Sampler::new(samples)?;
    sampler.check_range(start.t, t_end)?;
    let sol = integrate(sys, start, t_end, opts, &mut sampler)?;
    Ok((sol, sampler.values))
}
