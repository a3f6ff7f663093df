//! Multi-harmonic balance with alternating frequency–time (AFT) and Newton.
//!
//! Same dimensionless quarter car as [`crate::hb1`] (paper §3, eq. 1), with a general periodic
//! road `u(θ) = Re Σ_{j=1}^{H} U_j e^{ijθ}`, θ = ητ (normalised by the initial road amplitude):
//!
//! ```text
//! x'' + βx' + ζβ|x'| + r·sgn(x') + x = −u'',     −u'' has harmonics (jη)² U_j.
//! ```
//!
//! Ansatz `x(θ) = Re Σ_{j=0}^{H} X_j e^{ijθ}` (X_0 real). The residual of harmonic j,
//!
//! ```text
//! R_0 = X_0 + G_0,     R_j = (1 − (jη)² + i jηβ) X_j + G_j − (jη)² U_j,   j = 1..H,
//! ```
//!
//! where `G_j` are the harmonics of the nonlinear part `g(x, x') = ζβ|x'| + r·sgn(x') + κ₃x³`
//! (κ₃ the cubic spring, [`QuarterCarGroups::cubic`]), computed by
//! AFT: synthesise `x'` (and x) on N equally spaced θ (inverse FFT), evaluate g, forward FFT. The
//! unknowns `(X_0, Re X_1, Im X_1, …)` are found by Newton with an analytic Jacobian (also by
//! AFT: the harmonics of `g'(x')` form a Toeplitz-plus-Hankel matrix) and LU (nalgebra).
//! All harmonic vectors are one-sided: index j is harmonic j, `f(θ) = Re Σ_j F_j e^{ijθ}`.
//!
//! ## Time grid (why N ≫ H)
//! `|x'|` has kinks and `sgn(x')` jumps where `x' = 0`: their spectra decay only like `1/k²` and
//! `1/k`, and the N-point DFT folds the harmonics above N/2 back onto the ones kept (aliasing).
//! For the kink the folded error of every coefficient is `O(1/N²)` — e.g. the mean of `|sin|`
//! sampled at N points deviates from 2/π by at most `(2π/3)/N²`. The default is therefore
//! `N = next_pow2(max(64 H, 256))` (power of two: fastest FFT), a few parts in 10⁵ at worst
//! for the mean and far less for the rest; set [`MhbConfig::time_samples`] to go finer.
//!
//! ## Coulomb friction
//! `sgn` is discontinuous: sampled on the grid, its AFT coefficients jump whenever a sample of
//! `x'` changes sign, and Newton cannot converge on them. Two treatments ([`FrictionModel`]):
//!
//! **Exact (default).** `x'(θ)` is a trigonometric polynomial: its zeros θ_z are bracketed on
//! the grid and refined by safeguarded Newton to round-off, and the harmonics of `sgn(x')`
//! follow in closed form from the jumps, `ŝ_k = Σ_z Δ_z e^{−ikθ_z}/(2πik)`. The Jacobian comes
//! from the moving zeros, `∂ sgn(x')/∂p = 2δ(x') ∂x'/∂p`, `δ(x'(θ)) = Σ_z δ(θ − θ_z)/|x''_z|`.
//! No regularisation and no aliasing: at H = 1 this is hb1 to round-off. It describes non-stop
//! motion (simple zeros of x'); near a double zero the Jacobian grows like `1/|x''_z|`, and where
//! the true motion sticks Newton may fail — the solver then falls back to the regularised model
//! (and polishes with the exact one when it can), and reports which in
//! [`NewtonStats::exact_friction`].
//!
//! **Regularised.** `sgn(v)` is replaced by `tanh(v/δ)` with continuation in δ:
//! `δ = δ_rel · V`, V the largest grid value of `|x'|` of the starting guess (hb1, or the
//! frictionless linear response where hb1 sticks; a warm start's own x'), with `δ_rel` halved
//! from [`MhbConfig::friction_start`] down to [`MhbConfig::friction_width`] (default `8π/N`:
//! four grid cells across the transition, so that tanh stays resolved by the grid). V is fixed
//! for the whole continuation so that δ cannot shrink with a creeping x' (that made Newton fail
//! in most stick-slip cases). **The result is the solution of the regularised problem, not of
//! the exact one**: for a sinusoidal `x'` the first harmonic of `tanh(v/δ)` is that of `sgn`
//! times `1 − (π²/24) δ'² + O(δ'⁴)`, `δ' = δ/max|x'|` (from `∫₀^∞ (1 − tanh s) s ds = π²/24`),
//! and harmonic j is perturbed by roughly `j² δ'²`. It cannot represent sticking (`x' ≡ 0` on
//! an interval): in stick-slip regimes (`4r/π ≳ η²`) the MHB gives a smooth "creep"
//! approximation; where the friction holds the whole period (`r ≥ η²`, locked: the exact steady
//! state is not even unique) the regularised problem is ill-conditioned and Newton may end in
//! [`HarmonicError::NewtonDidNotConverge`] (tests/hb_sweep.rs: 21 of 1200 sweep points, all
//! locked; every non-stop point converges). The δ used is reported in [`NewtonStats::delta`].
//!
//! ## The cubic spring
//! `κ₃x³` is smooth: its harmonics and those of its derivative `3κ₃x²` (the Jacobian's
//! displacement kernel, entering like the velocity kernel with `∂x/∂X_m = e^{imθ}` in place of
//! `imη e^{imθ}`) come from the same AFT on the synthesised x. x³ of H harmonics has 3H, so the
//! grid (N > 5H) resolves every coefficient up to 2H without folding: exact to round-off.
//! With κ₃ = 0 none of this is evaluated, so results without a cubic spring are unchanged.
//!
//! The bilinear term needs no regularisation: `|v|` is continuous, its derivative `sgn(v)`
//! (taken as 0 at v = 0) is a valid generalised Jacobian, and Newton converges (the residual is
//! piecewise smooth in the unknowns).
//!
//! ## Measured accuracy (tests/hb_mhb_time_domain.rs, against RK4 steady states of the same ODE)
//! - Bilinear damper (β = 0.3, ζ = 0.5, η = 1.3): relative error of a1 5e-3, 2e-4, 6e-5, 1e-5,
//!   1.8e-6, 2.3e-7 for H = 1, 2, 4, 8, 16, 32 — algebraic, about H^(−2.8) (x has jumps in x'''),
//!   limited by truncation, not by the default grid (a 16× finer grid changes it by < 30 %).
//! - Exact Coulomb friction (β = 0.3, r = 0.15, η = 1.2, non-stop) against an event-located
//!   RK4: a1 error 1.4e-3, 7.3e-4, 3.7e-4, 1.8e-4, 9.2e-5 for H = 1, 3, 7, 15, 31 — only
//!   O(1/H): x'' jumps at the zeros of x', so the truncated x' misplaces the zeros by ~1/H and
//!   the sgn harmonics follow at first order. (hb1 = H = 1 is thus good to ~1e-3 here.)
//! - tanh-regularised friction (δ_rel = 0.3): geometric, 1.8e-6 (H = 8), 1.3e-9 (16),
//!   3e-13 (32), because tanh is analytic. With the default width `8π/N` the transition is
//!   much sharper and the convergence correspondingly slower; and relative to the exact `sgn`
//!   the regularised answer is biased by `O(δ_rel²)` (1.6e-6 in a1 at N = 4096, H = 1).
//!
//! ## References
//! - T. M. Cameron, J. H. Griffin, *An alternating frequency/time domain method for calculating
//!   the steady-state response of nonlinear dynamic systems*, J. Appl. Mech. 56 (1989) 149–154.
//! - M. Krack, J. Gross, *Harmonic Balance for Nonlinear Vibration Problems*, Springer 2019
//!   (AFT, aliasing, regularisation of friction).

use std::f64::consts::PI;
use std::sync::Arc;

use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};

use crate::HarmonicError;
use crate::hb1::{QuarterCarGroups, solve_hb1};

mod aft;
mod cascade;
mod newton;
#[cfg(test)]
mod tests;

pub use cascade::{CascadeConfig, CascadeResult, HbOrder, predict_cascade};

/// Settings of the multi-harmonic balance.
#[derive(Debug, Clone, PartialEq)]
pub struct MhbConfig {
    /// Number of harmonics H ≥ 1 of x (and of the force returned).
    pub harmonics: usize,
    /// AFT time samples N per period; `None`: `next_pow2(max(64 H, 256))` (module docs).
    /// Must exceed `4H` (the Jacobian needs harmonics up to 2H without folding).
    pub time_samples: Option<usize>,
    /// Newton stops when the max-norm of the residual is below `tolerance · scale`, scale the
    /// largest forcing harmonic `(jη)²|U_j|` (floor 1e-300) [-]. Default 1e-12.
    pub tolerance: f64,
    /// Newton iterations allowed per continuation step. Default 50.
    pub max_iterations: usize,
    /// Final friction regularisation width δ_rel (relative to max|x'|) [-]; `None`: `8π/N`.
    pub friction_width: Option<f64>,
    /// First δ_rel of the continuation when no initial guess is given [-]. Default 0.2.
    pub friction_start: f64,
    /// How `sgn(x')` is balanced. Default [`FrictionModel::Exact`].
    pub friction: FrictionModel,
}

/// Treatment of the Coulomb term `r·sgn(x')` in the AFT (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FrictionModel {
    /// Exact harmonics of `sgn(x')` from the located zeros of the trigonometric polynomial
    /// `x'(θ)` (non-stop motion), Jacobian from the moving zeros. Where it does not converge
    /// (stick-slip, locked) the solver falls back to [`FrictionModel::Regularised`] and says so
    /// in [`NewtonStats::exact_friction`].
    Exact,
    /// `tanh(x'/δ)` with continuation in δ down to [`MhbConfig::friction_width`].
    Regularised,
}

impl MhbConfig {
    /// Defaults for H harmonics (documented on each field).
    pub fn new(harmonics: usize) -> Self {
        Self {
            harmonics,
            time_samples: None,
            tolerance: 1e-12,
            max_iterations: 50,
            friction_width: None,
            friction_start: 0.2,
            friction: FrictionModel::Exact,
        }
    }
}

/// Newton statistics of one [`MhbSolver::solve`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonStats {
    /// Newton iterations, summed over the continuation steps.
    pub iterations: usize,
    /// Continuation steps in δ (1 without friction).
    pub continuation_steps: usize,
    /// Final residual, max-norm [-].
    pub residual: f64,
    /// Final absolute regularisation width δ of `tanh(x'/δ)` [-] (0 when r = 0 or when the
    /// friction was balanced exactly).
    pub delta: f64,
    /// True when the returned solution balances the exact `sgn(x')` (r > 0, model `Exact`, and
    /// Newton converged on it); false for r = 0 or a regularised answer.
    pub exact_friction: bool,
}

/// The periodic steady state found by the multi-harmonic balance.
#[derive(Debug, Clone, PartialEq)]
pub struct MhbSolution {
    /// Harmonics `X_0..=X_H` of the relative displacement x [-] (one-sided; X_0 real).
    pub displacement: Vec<Complex64>,
    /// Harmonics `N_0..=N_H` of the normalised force `n = x + βx' + ζβ|x'| + r·sgn_δ(x') + κ₃x³` [-],
    /// built from that x (AFT), one-sided like the road.
    pub force: Vec<Complex64>,
    /// How Newton went.
    pub stats: NewtonStats,
}

/// A reusable MHB solver: FFT plans (made once) and scratch buffers for a fixed H and N.
pub struct MhbSolver {
    config: MhbConfig,
    n: usize,
    inverse: Arc<dyn Fft<f64>>,
    forward: Arc<dyn Fft<f64>>,
    buf: Vec<Complex64>,
    scratch: Vec<Complex64>,
    /// Two-sided harmonics 0..=2H of g (index k: (1/N) Σ g e^{−ikθ}).
    g_hat: Vec<Complex64>,
    /// Two-sided harmonics 0..=2H of ∂g/∂x' (velocity kernel).
    dg_hat: Vec<Complex64>,
    /// Two-sided harmonics 0..=2H of ∂g/∂x = 3κ₃x² (displacement kernel; unused for κ₃ = 0).
    dx_hat: Vec<Complex64>,
    /// Second FFT buffer: x(θ_n) for the cubic spring.
    xbuf: Vec<Complex64>,
    /// x'(θ_n) on the grid (kept for the exact friction).
    vel: Vec<f64>,
    /// Zeros of x' in [0, 2π) with the slope dx'/dθ there.
    zeros: Vec<(f64, f64)>,
    /// The bits of the last AFT's inputs (η, κ₃, the law, X_0..=X_H), whose harmonics
    /// `g_hat`, `dg_hat`, `dx_hat` hold; empty before the first (see `aft`).
    aft_key: Vec<u64>,
    /// The key being built (kept to reuse its storage).
    aft_key_next: Vec<u64>,
}

impl std::fmt::Debug for MhbSolver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MhbSolver")
            .field("config", &self.config)
            .field("n", &self.n)
            .finish()
    }
}

/// The nonsmooth law evaluated by AFT: `g(v) = ζβ|v| + r·s(v)`, s = sgn or tanh(v/δ).
#[derive(Debug, Clone, Copy)]
struct Law {
    zb: f64,
    r: f64,
    delta: f64,
    /// Friction handled exactly from the zeros of x' (not sampled): the FFT part skips it.
    exact: bool,
}

impl Law {
    fn eval(&self, v: f64) -> (f64, f64) {
        let sgn = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        let (s, ds) = if self.r == 0.0 || self.exact {
            (0.0, 0.0)
        } else {
            let t = (v / self.delta).tanh();
            (t, (1.0 - t * t) / self.delta)
        };
        (self.zb * v.abs() + self.r * s, self.zb * sgn + self.r * ds)
    }
}

impl MhbSolver {
    /// Plans the FFTs for `config.harmonics` harmonics.
    ///
    /// Errors: [`HarmonicError::InvalidParameter`] for H = 0, N ≤ 4H, or a non-positive
    /// tolerance / regularisation width.
    pub fn new(config: MhbConfig) -> Result<Self, HarmonicError> {
        let h = config.harmonics;
        if h == 0 {
            return Err(invalid("harmonics", 0.0, "must be >= 1"));
        }
        let n = config
            .time_samples
            .unwrap_or_else(|| (64 * h).max(256).next_power_of_two());
        if n <= 4 * h {
            return Err(invalid(
                "time_samples",
                n as f64,
                "must exceed 4 * harmonics",
            ));
        }
        if !(config.tolerance.is_finite() && config.tolerance > 0.0) {
            return Err(invalid(
                "tolerance",
                config.tolerance,
                "must be finite and > 0",
            ));
        }
        if let Some(w) = config.friction_width
            && !(w.is_finite() && w > 0.0)
        {
            return Err(invalid("friction_width", w, "must be finite and > 0"));
        }
        if !(config.friction_start.is_finite() && config.friction_start > 0.0) {
            return Err(invalid(
                "friction_start",
                config.friction_start,
                "must be finite and > 0",
            ));
        }
        let mut planner = FftPlanner::new();
        let inverse = planner.plan_fft_inverse(n);
        let forward = planner.plan_fft_forward(n);
        let scratch_len = inverse
            .get_inplace_scratch_len()
            .max(forward.get_inplace_scratch_len());
        Ok(Self {
            config,
            n,
            inverse,
            forward,
            buf: vec![Complex64::new(0.0, 0.0); n],
            scratch: vec![Complex64::new(0.0, 0.0); scratch_len],
            g_hat: vec![Complex64::new(0.0, 0.0); 2 * h + 1],
            dg_hat: vec![Complex64::new(0.0, 0.0); 2 * h + 1],
            dx_hat: vec![Complex64::new(0.0, 0.0); 2 * h + 1],
            xbuf: vec![Complex64::new(0.0, 0.0); n],
            vel: vec![0.0; n],
            zeros: Vec::new(),
            aft_key: Vec::new(),
            aft_key_next: Vec::new(),
        })
    }

    /// The settings.
    pub fn config(&self) -> &MhbConfig {
        &self.config
    }

    /// AFT time samples N per period.
    pub fn time_samples(&self) -> usize {
        self.n
    }

    /// The final friction width δ_rel used (relative to max|x'|) [-].
    pub fn friction_width(&self) -> f64 {
        self.config
            .friction_width
            .unwrap_or(8.0 * PI / self.n as f64)
    }
}

fn pack(x: &[Complex64]) -> DVector<f64> {
    let h = x.len() - 1;
    let mut z = DVector::zeros(2 * h + 1);
    z[0] = x[0].re;
    for j in 1..=h {
        z[2 * j - 1] = x[j].re;
        z[2 * j] = x[j].im;
    }
    z
}

fn unpack(z: &DVector<f64>, h: usize) -> Vec<Complex64> {
    (0..=h)
        .map(|j| {
            if j == 0 {
                Complex64::new(z[0], 0.0)
            } else {
                Complex64::new(z[2 * j - 1], z[2 * j])
            }
        })
        .collect()
}

fn check_len(what: &'static str, got: usize, expected: usize) -> Result<(), HarmonicError> {
    if got == expected {
        Ok(())
    } else {
        Err(HarmonicError::LengthMismatch {
            what,
            expected,
            got,
        })
    }
}

fn invalid(name: &'static str, value: f64, reason: &'static str) -> HarmonicError {
    HarmonicError::InvalidParameter {
        name,
        value,
        reason,
    }
}
