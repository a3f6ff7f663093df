//! The explicit embedded Runge–Kutta pairs (Dormand–Prince 5(4) and 8(5,3)) with their dense
//! outputs, written here because `ode_solvers` 0.6.2 cannot serve an event-aware driver through
//! its public parts (see the crate docs).

// Index loops mirror the tableau notation a_ij, b_j, d_ij; iterator chains would hide it.
#![allow(clippy::needless_range_loop)]

use crate::dop853_tableau as t8;
use nalgebra::SVector;

/// The Runge–Kutta method used for every step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Dormand–Prince 5(4) (DOPRI5), 6 evaluations per step (FSAL), dense output of order 4.
    #[default]
    Dopri5,
    /// Dormand–Prince 8(5,3) (DOP853), 12 evaluations per step + 3 for the dense output of order 7.
    /// The better choice for tight tolerances (rtol ≲ 1e-9).
    Dop853,
}

impl Method {
    /// Classical order of the propagating formula (5 or 8).
    pub fn order(self) -> u32 {
        match self {
            Method::Dopri5 => 5,
            Method::Dop853 => 8,
        }
    }

    /// Where the method's stability region meets the negative real axis, as Hairer's codes use
    /// it for stiffness detection: `h·|λ|` above this means the step is held by stability, not
    /// accuracy (3.25 for DOPRI5, 6.1 for DOP853).
    pub fn stability_limit(self) -> f64 {
        match self {
            Method::Dopri5 => 3.25,
            Method::Dop853 => 6.1,
        }
    }
}

/// The dense output of one step: a polynomial in `θ = (t − t0)/h` (Hairer's form).
#[derive(Debug, Clone, Copy)]
pub struct DenseStep<const N: usize> {
    /// Step start t0 [s].
    pub t0: f64,
    /// Step length h [s].
    pub h: f64,
    r: [SVector<f64, N>; 8],
    n: usize,
}

impl<const N: usize> DenseStep<N> {
    /// State at time `t` (meant for `t ∈ [t0, t0 + h]`).
    #[inline]
    pub fn eval(&self, t: f64) -> SVector<f64, N> {
        let th = (t - self.t0) / self.h;
        let th1 = 1.0 - th;
        let mut res = self.r[self.n - 1];
        for i in (0..self.n - 1).rev() {
            let m = if i % 2 == 0 { th } else { th1 };
            res = self.r[i] + res * m;
        }
        res
    }
}

/// Result of one attempted step.
pub(crate) struct Attempt<const N: usize> {
    pub y_new: SVector<f64, N>,
    /// Scaled error norm (accept when ≤ 1).
    pub err: f64,
    /// Right-hand side evaluations used.
    pub evals: usize,
}

/// Stage storage of one stepper (16 stages is what DOP853's dense output needs).
pub(crate) struct Stages<const N: usize> {
    pub k: [SVector<f64, N>; 16],
    /// The argument of the last stage evaluated at `t + h` before the new solution (DOPRI5:
    /// stage 6, DOP853: stage 12), for Hairer's stiffness test (see [`Stages::h_lambda`]).
    pub y_probe: SVector<f64, N>,
}

impl<const N: usize> Stages<N> {
    pub fn new() -> Self {
        Self {
            k: [SVector::zeros(); 16],
            y_probe: SVector::zeros(),
        }
    }

    /// Hairer's estimate of `h·|λ|` for the dominant eigenvalue λ of the Jacobian, from two
    /// evaluations at `t + h`: `h ‖f(y_new) − f(y_probe)‖ / ‖y_new − y_probe‖` (Hairer & Wanner,
    /// *Solving ODEs II*, §IV.2, and their codes DOPRI5/DOP853). Needs an accepted step whose
    /// `f(t + h, y_new)` is in place (DOPRI5: `k[6]`, DOP853: `k[12]`). `None` when the two
    /// arguments coincide.
    pub fn h_lambda(&self, method: Method, y_new: &SVector<f64, N>, h: f64) -> Option<f64> {
        let (f_new, f_probe) = match method {
            Method::Dopri5 => (&self.k[6], &self.k[5]),
            Method::Dop853 => (&self.k[12], &self.k[11]),
        };
        let den = (y_new - self.y_probe).norm_squared();
        (den > 0.0).then(|| h.abs() * ((f_new - f_probe).norm_squared() / den).sqrt())
    }
}

// DOPRI5 coefficients (Dormand & Prince 1980; dense output of Shampine 1986 as in Hairer's DOPRI5).
const C5: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A5: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const E5: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
const D5: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

#[inline]
fn scale(atol: f64, rtol: f64, a: f64, b: f64) -> f64 {
    atol + rtol * a.abs().max(b.abs())
}

/// Evaluates stage `s` of a tableau with row `a` (`a_sj`, j < s) and node `c` (`c_s`):
/// `k_s = f(t + c h, y + h Σ_j a_sj k_j)` (zero coefficients skipped) into `st.k[s]`, and
/// returns the stage's argument.
#[inline(always)]
fn stage<const N: usize, F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>>(
    f: &mut F,
    st: &mut Stages<N>,
    (t, y, h): (f64, &SVector<f64, N>, f64),
    s: usize,
    a: &[f64],
    c: f64,
) -> SVector<f64, N> {
    let mut ys = *y;
    for j in 0..s {
        if a[j] != 0.0 {
            ys += st.k[j] * (h * a[j]);
        }
    }
    st.k[s] = f(t + c * h, &ys);
    ys
}

/// `Σ_j w_j k_j` over the stages `k` (zero weights skipped).
#[inline(always)]
fn weighted<const N: usize>(k: &[SVector<f64, N>; 16], w: &[f64]) -> SVector<f64, N> {
    let mut acc = SVector::zeros();
    for j in 0..w.len() {
        if w[j] != 0.0 {
            acc += k[j] * w[j];
        }
    }
    acc
}

/// One DOPRI5 attempt from `(t, y)` with `k[0] = f(t, y)`; leaves `k[6] = f(t + h, y_new)`.
pub(crate) fn attempt_dopri5<const N: usize, F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>>(
    f: &mut F,
    st: &mut Stages<N>,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
    rtol: f64,
    atol: f64,
) -> Attempt<N> {
    for s in 1..7 {
        let ys = stage(f, st, (t, y, h), s, &A5[s], C5[s]);
        if s == 5 {
            st.y_probe = ys;
        }
        if s == 6 {
            st.k[7] = ys; // y_new (stage 7 is evaluated at the new solution: FSAL)
        }
    }
    let y_new = st.k[7];
    let mut err = 0.0;
    for i in 0..N {
        let mut e = 0.0;
        for j in 0..7 {
            e += E5[j] * st.k[j][i];
        }
        let sc = scale(atol, rtol, y[i], y_new[i]);
        err += (h * e / sc).powi(2);
    }
    Attempt {
        y_new,
        err: (err / N as f64).sqrt(),
        evals: 6,
    }
}

/// Dense output of an accepted DOPRI5 step (no extra evaluations).
pub(crate) fn dense_dopri5<const N: usize>(
    st: &Stages<N>,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
) -> DenseStep<N> {
    let y_new = st.k[7];
    let ydiff = y_new - y;
    let bspl = st.k[0] * h - ydiff;
    let mut r = [SVector::zeros(); 8];
    r[0] = *y;
    r[1] = ydiff;
    r[2] = bspl;
    r[3] = ydiff - st.k[6] * h - bspl;
    r[4] = weighted(&st.k, &D5) * h;
    DenseStep { t0: t, h, r, n: 5 }
}

/// One DOP853 attempt from `(t, y)` with `k[0] = f(t, y)`. Stages 1–12 are filled; the caller
/// evaluates stage 13 (`f(t + h, y_new)`) on acceptance.
pub(crate) fn attempt_dop853<const N: usize, F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>>(
    f: &mut F,
    st: &mut Stages<N>,
    t: f64,
    y: &SVector<f64, N>,
    h: f64,
    rtol: f64,
    atol: f64,
) -> Attempt<N> {
    for s in 1..12 {
        let ys = stage(f, st, (t, y, h), s, &t8::A[s], t8::C[s]);
        if s == 11 {
            st.y_probe = ys;
        }
    }
    let bsum = weighted(&st.k, &t8::B);
    let y_new = y + bsum * h;
    let (mut err5, mut err3) = (0.0, 0.0);
    for i in 0..N {
        let mut e5 = 0.0;
        for j in 0..12 {
            e5 += t8::E[j] * st.k[j][i];
        }
        let e3 =
            bsum[i] - t8::BHH[0] * st.k[0][i] - t8::BHH[1] * st.k[8][i] - t8::BHH[2] * st.k[11][i];
        let sc = scale(atol, rtol, y[i], y_new[i]);
        err5 += (e5 / sc).powi(2);
        err3 += (e3 / sc).powi(2);
    }
    let mut deno = err5 + 0.01 * err3;
    if deno <= 0.0 {
        deno = 1.0;
    }
    let err = h.abs() * err5 * (1.0 / (deno * N as f64)).sqrt();
    Attempt {
        y_new,
        err,
        evals: 11,
    }
}

/// Dense output of an accepted DOP853 step; needs `k[12] = f(t + h, y_new)` already set and
/// makes the 3 extra evaluations (stages 14–16).
pub(crate) fn dense_dop853<const N: usize, F: FnMut(f64, &SVector<f64, N>) -> SVector<f64, N>>(
    f: &mut F,
    st: &mut Stages<N>,
    t: f64,
    y: &SVector<f64, N>,
    y_new: &SVector<f64, N>,
    h: f64,
) -> DenseStep<N> {
    for s in 13..16 {
        stage(f, st, (t, y, h), s, &t8::A[s], t8::C[s]);
    }
    let ydiff = y_new - y;
    let bspl = st.k[0] * h - ydiff;
    let mut r = [SVector::zeros(); 8];
    r[0] = *y;
    r[1] = ydiff;
    r[2] = bspl;
    r[3] = ydiff - st.k[12] * h - bspl;
    for (i, d) in t8::D.iter().enumerate() {
        r[4 + i] = weighted(&st.k, d) * h;
    }
    DenseStep { t0: t, h, r, n: 8 }
}

impl<const N: usize> DenseStep<N> {
    /// A constant "interpolant" (zero-length intervals).
    pub(crate) fn constant(t: f64, y: SVector<f64, N>) -> Self {
        let mut r = [SVector::zeros(); 8];
        r[0] = y;
        Self {
            t0: t,
            h: 1.0,
            r,
            n: 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::dop853_tableau as t8;

    #[test]
    fn dop853_rows_sum_to_nodes() {
        // consistency condition Σ_j a_ij = c_i of any Runge–Kutta tableau; the coefficients carry
        // ~17 digits, so 1e-13 (well above 16 terms of round-off) catches any transcription error
        for i in 0..16 {
            if i == 12 {
                continue; // stage 13 is the FSAL evaluation at t + h (its row is empty by design)
            }
            let s: f64 = t8::A[i].iter().sum();
            assert!((s - t8::C[i]).abs() < 1e-13, "row {i}: {s} vs {}", t8::C[i]);
        }
        let b: f64 = t8::B.iter().sum();
        assert!((b - 1.0).abs() < 1e-13);
    }
}
