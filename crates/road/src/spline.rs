//! Periodic C² cubic spline through equally spaced samples.
//!
//! # Choice
//! The ring's samples `u_i` at `x_i = i·Δx`, `i = 0..N−1`, are interpolated by the unique cubic
//! spline that is C² everywhere and periodic with period `L = N·Δx` (knot `N` is knot `0`). The knot
//! second derivatives `M_i` solve the cyclic tridiagonal system
//!
//! `M_{i−1} + 4 M_i + M_{i+1} = 6 (u_{i+1} − 2u_i + u_{i−1}) / Δx²`  (indices mod N),
//!
//! solved in O(N) by the Thomas algorithm plus a Sherman–Morrison correction for the two corner
//! entries (the matrix is strictly diagonally dominant, so no pivoting is needed). On interval `i`
//! the spline is stored as `u(x_i + s) = a + b s + c s² + d s³`, `s ∈ [0, Δx]`, with
//! `a = u_i`, `b = (u_{i+1} − u_i)/Δx − Δx (2M_i + M_{i+1})/6`, `c = M_i/2`,
//! `d = (M_{i+1} − M_i)/(6Δx)`. Evaluation wraps `x` into `[0, L)` and takes the interval index as
//! `floor(x/Δx)`: O(1), no search.
//!
//! A spline's knots are breakpoints: the third derivative jumps there. Integrators should treat
//! knots as stopping points (or propagate each knot interval exactly, as the vehicle's fast path
//! does with [`PeriodicCubicSpline::coefficients`]).
//!
//! # Error
//! For a smooth periodic road the error is O(Δx⁴) in `u` and O(Δx³) in `u'` (measured in
//! `tests/spline.rs` over 16, 32, 64, 128 samples per wavelength on a harmonic: orders 4 and 3
//! within ±0.3). For a harmonic `û cos(Ω_w x)` the maximum error in `u`, relative to `û`, is the
//! midpoint error of the uniform cubic spline, `Δx⁴ max|u⁗|/384 = (Ω_w Δx)⁴/384`. Measured at
//! **256 samples per wavelength: 9.4e-10 in `u` (relative to `û`) and 1.2e-7 in `u'` (relative to
//! `û Ω_w`)**; at 64 samples per wavelength about 2.4e-7 and 7.6e-6.
//!
//! ## References
//! - C. de Boor, *A Practical Guide to Splines*, rev. ed., Springer 2001, ch. IV–V (cubic spline
//!   interpolation, error bounds).
//! - W. H. Press et al., *Numerical Recipes*, 3rd ed., §2.7.2 (cyclic tridiagonal systems,
//!   Sherman–Morrison).

use crate::{RoadError, RoadProfile};

/// A periodic C² cubic spline through `N` equally spaced samples, period `L = N·Δx` [m].
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicCubicSpline {
    spacing: f64,
    inv_spacing: f64,
    period: f64,
    coefficients: Vec<[f64; 4]>,
    /// The cyclic solver's factorisation for the current N (see [`CyclicFactor`]).
    factor: CyclicFactor,
}

impl PeriodicCubicSpline {
    /// The minimum number of samples (knot intervals) a periodic spline is built from.
    pub const MIN_SAMPLES: usize = 3;

    /// Builds the spline through `samples` [m] at spacing `spacing` [m] (sample `i` at `i·spacing`;
    /// the sample after the last is the first).
    ///
    /// Errors: fewer than [`Self::MIN_SAMPLES`] samples, a non-finite sample, or a spacing that is
    /// not positive and finite.
    pub fn new(samples: &[f64], spacing: f64) -> Result<Self, RoadError> {
        if samples.len() < Self::MIN_SAMPLES {
            check_samples(samples)?;
        }
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(RoadError::InvalidParameter {
                name: "spacing",
                value: spacing,
                reason: "must be positive and finite",
            });
        }
        let mut spline = Self {
            spacing,
            inv_spacing: 1.0 / spacing,
            period: 0.0,
            coefficients: Vec::new(),
            factor: CyclicFactor::default(),
        };
        spline.refit(samples)?;
        Ok(spline)
    }

    /// Refits the spline in place through new `samples` [m] at the same spacing (the number of
    /// samples may change): the same coefficients as [`Self::new`], bit for bit, without
    /// allocating when the number of samples does not grow (the coefficient rows are the solver's
    /// workspace).
    ///
    /// Errors: fewer than [`Self::MIN_SAMPLES`] samples or a non-finite sample; the spline is
    /// unchanged then.
    pub fn refit(&mut self, samples: &[f64]) -> Result<(), RoadError> {
        check_samples(samples)?;
        let n = samples.len();
        let h = self.spacing;
        let scale = 6.0 / (h * h);
        let next = |i: usize| if i + 1 == n { 0 } else { i + 1 };
        let prev = |i: usize| if i == 0 { n - 1 } else { i - 1 };
        let rows = &mut self.coefficients;
        rows.resize(n, [0.0; 4]);
        // Column 2 holds the right-hand side, then the knot second derivatives M_i.
        for (i, row) in rows.iter_mut().enumerate() {
            row[2] = scale * (samples[next(i)] - 2.0 * samples[i] + samples[prev(i)]);
        }
        if self.factor.rows.len() != n {
            self.factor = CyclicFactor::new(n);
        }
        self.factor.solve_in_place(rows);
        let (inv_h, h_6) = (1.0 / h, h / 6.0);
        // Row i needs M_i and M_{i+1}: ascending, row i + 1 still holds its M when row i is
        // written, except for the last row, which needs M_0 (kept aside).
        let m_first = rows[0][2];
        for i in 0..n {
            let j = next(i);
            let (m0, m1) = (rows[i][2], if j == 0 { m_first } else { rows[j][2] });
            let (u0, u1) = (samples[i], samples[j]);
            rows[i] = [
                u0,
                (u1 - u0) * inv_h - h_6 * (2.0 * m0 + m1),
                0.5 * m0,
                (m1 - m0) * inv_h / 6.0,
            ];
        }
        self.period = n as f64 * h;
        Ok(())
    }

    /// Knot spacing Δx [m].
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Number of knot intervals N (= number of samples).
    pub fn len(&self) -> usize {
        self.coefficients.len()
    }

    /// Always `false`: a spline has at least [`Self::MIN_SAMPLES`] intervals.
    pub fn is_empty(&self) -> bool {
        self.coefficients.is_empty()
    }

    /// Period L = N·Δx [m].
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Per-interval polynomial coefficients: `coefficients()[i] = [a, b, c, d]` means
    /// `u(x_i + s) = a + b s + c s² + d s³` for `s ∈ [0, Δx]`, with `x_i = i·Δx`; units
    /// [m], [-], [1/m], [1/m²].
    pub fn coefficients(&self) -> &[[f64; 4]] {
        &self.coefficients
    }

    /// Interval index `i` and local coordinate `s ∈ [0, Δx]` [m] of position `x` [m], after
    /// wrapping `x` into `[0, L)`. A non-finite `x` gives `s = NaN` (and so NaN values).
    #[inline]
    pub fn locate(&self, x: f64) -> (usize, f64) {
        let xw = crate::wrap_onto_ring(x, self.period);
        // xw ≥ 0 (or NaN, which casts to 0); the `min` guards xw rounding up to L.
        let i = ((xw * self.inv_spacing) as usize).min(self.coefficients.len() - 1);
        (i, xw - i as f64 * self.spacing)
    }

    /// Elevation u [m] and slope du/dx [-] at `x` [m] in one lookup.
    #[inline]
    pub fn elevation_and_slope(&self, x: f64) -> (f64, f64) {
        let (i, s) = self.locate(x);
        let c = &self.coefficients[i];
        (value(c, s), slope(c, s))
    }

    /// Elevation u [m], slope du/dx [-] and curvature d²u/dx² [1/m] at `x` [m] in one lookup
    /// (the three single evaluations' polynomials, so the same bits).
    #[inline]
    pub fn elevation_slope_curvature(&self, x: f64) -> (f64, f64, f64) {
        let (i, s) = self.locate(x);
        let c = &self.coefficients[i];
        (value(c, s), slope(c, s), curvature(c, s))
    }

    /// Curvature d²u/dx² [1/m] at `x` [m] (continuous; its derivative jumps at the knots).
    #[inline]
    pub fn curvature(&self, x: f64) -> f64 {
        let (i, s) = self.locate(x);
        curvature(&self.coefficients[i], s)
    }
}

impl RoadProfile for PeriodicCubicSpline {
    #[inline]
    fn elevation(&self, x: f64) -> f64 {
        let (i, s) = self.locate(x);
        value(&self.coefficients[i], s)
    }

    #[inline]
    fn slope(&self, x: f64) -> f64 {
        let (i, s) = self.locate(x);
        slope(&self.coefficients[i], s)
    }
}

/// The interval's cubic `a + b s + c s² + d s³` at local coordinate `s` [m] (Horner).
#[inline(always)]
fn value(&[a, b, c, d]: &[f64; 4], s: f64) -> f64 {
    a + s * (b + s * (c + s * d))
}

/// Its first derivative at `s`.
#[inline(always)]
fn slope(&[_, b, c, d]: &[f64; 4], s: f64) -> f64 {
    b + s * (2.0 * c + s * 3.0 * d)
}

/// Its second derivative at `s`.
#[inline(always)]
fn curvature(&[_, _, c, d]: &[f64; 4], s: f64) -> f64 {
    2.0 * c + 6.0 * d * s
}

/// Checks the samples of a spline: at least [`PeriodicCubicSpline::MIN_SAMPLES`], all finite.
fn check_samples(samples: &[f64]) -> Result<(), RoadError> {
    let n = samples.len();
    if n < PeriodicCubicSpline::MIN_SAMPLES {
        return Err(RoadError::TooFewSamples {
            what: "periodic cubic spline",
            min: PeriodicCubicSpline::MIN_SAMPLES,
            got: n,
        });
    }
    if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(RoadError::NonFinite {
            what: "sample",
            index,
            value,
        });
    }
    Ok(())
}

/// Solves the cyclic system `x_{i−1} + 4 x_i + x_{i+1} = r_i` (indices mod N, N ≥ 3) by the
/// Thomas algorithm with a Sherman–Morrison correction (Numerical Recipes §2.7.2).
#[cfg(test)]
fn solve_cyclic_1_4_1(rhs: &[f64]) -> Vec<f64> {
    let mut rows: Vec<[f64; 4]> = rhs.iter().map(|&r| [0.0, 0.0, r, 0.0]).collect();
    CyclicFactor::new(rows.len()).solve_in_place(&mut rows);
    rows.iter().map(|row| row[2]).collect()
}

/// The part of [`solve_cyclic_1_4_1`] that depends on N only, kept by the spline so that a
/// refit through new samples of the same count does not repeat it (N serially dependent
/// divisions and a second tridiagonal solve): per row the forward elimination's pivot
/// `1/(diag'_i − c'_{i−1})` and the Sherman–Morrison vector `z = A'⁻¹ u`, and
/// `1 + vᵀz`. The solve then does the arithmetic of the unfactored one in the same order, so
/// its results are the same bit for bit.
#[derive(Debug, Clone, Default, PartialEq)]
struct CyclicFactor {
    /// `[pivot_i, z_i]` per row.
    rows: Vec<[f64; 2]>,
    /// `1 + z_0 + z_{N−1}/γ`.
    denominator: f64,
}

/// The Sherman–Morrison split `A = A' + u vᵀ`, `u = (γ, 0, …, 0, 1)`, `v = (1, 0, …, 0, 1/γ)`
/// (corners α = β = 1).
const GAMMA: f64 = -4.0;

impl CyclicFactor {
    /// The factorisation for N ≥ 3 rows.
    fn new(n: usize) -> Self {
        let mut rows = vec![[0.0; 2]; n];
        // Forward elimination of the tridiagonal A' (sub = super = 1), shared by both solves:
        // pivot_i = 1/(diag'_i − c'_{i−1}), and c'_i = pivot_i (super-diagonal 1).
        // The pivots of the rows of diagonal 4 converge to 2 − √3 (factor about 0.07 a row) and
        // reach a fixed point of the rounded recurrence after some twenty rows: from a repeat
        // on, every such row has the same pivot, copied instead of divided again (the same
        // values, bit for bit).
        rows[0][0] = 1.0 / (4.0 - GAMMA);
        let mut fixed = false;
        for i in 1..n - 1 {
            rows[i][0] = if fixed {
                rows[i - 1][0]
            } else {
                1.0 / (4.0 - rows[i - 1][0])
            };
            fixed = fixed || (i > 1 && rows[i][0] == rows[i - 1][0]);
        }
        rows[n - 1][0] = 1.0 / ((4.0 - 1.0 / GAMMA) - rows[n - 2][0]);
        rows[0][1] = GAMMA;
        rows[n - 1][1] = 1.0;
        rows[0][1] *= rows[0][0];
        for i in 1..n {
            rows[i][1] = (rows[i][1] - rows[i - 1][1]) * rows[i][0];
        }
        for i in (0..n - 1).rev() {
            rows[i][1] -= rows[i][0] * rows[i + 1][1];
        }
        let denominator = 1.0 + rows[0][1] + rows[n - 1][1] / GAMMA;
        Self { rows, denominator }
    }

    /// Solves in place on rows of four: `rows[i][2]` holds `r_i` on entry and `x_i` on exit;
    /// the other columns are left alone. `rows` has this factorisation's N rows.
    fn solve_in_place(&self, rows: &mut [[f64; 4]]) {
        const X: usize = 2;
        let f = &self.rows;
        let n = rows.len();
        debug_assert_eq!(f.len(), n);
        rows[0][X] *= f[0][0];
        for i in 1..n {
            rows[i][X] = (rows[i][X] - rows[i - 1][X]) * f[i][0];
        }
        for i in (0..n - 1).rev() {
            rows[i][X] -= f[i][0] * rows[i + 1][X];
        }
        let fact = (rows[0][X] + rows[n - 1][X] / GAMMA) / self.denominator;
        for (row, fi) in rows.iter_mut().zip(f) {
            row[X] -= fact * fi[1];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cyclic_solver_satisfies_the_system() {
        let rhs: Vec<f64> = (0..7).map(|i| (i as f64 * 1.3).sin() + 0.2).collect();
        let x = solve_cyclic_1_4_1(&rhs);
        let n = rhs.len();
        for i in 0..n {
            let lhs = x[(i + n - 1) % n] + 4.0 * x[i] + x[(i + 1) % n];
            // diagonally dominant system, condition number ≤ 3: residual at round-off
            assert!(
                (lhs - rhs[i]).abs() <= 1e-14 * 6.0,
                "row {i}: {lhs} vs {}",
                rhs[i]
            );
        }
    }

    #[test]
    fn the_factor_pivots_are_those_of_the_plain_recurrence_bit_for_bit() {
        // The copied fixed point changes no pivot: compare with the recurrence divided out on
        // every row, short rings (no fixed point reached) and long ones.
        for n in [3, 4, 5, 17, 40, 2048] {
            let f = CyclicFactor::new(n);
            let mut p = 1.0 / (4.0 - GAMMA);
            assert_eq!(f.rows[0][0].to_bits(), p.to_bits(), "n = {n}, row 0");
            for i in 1..n {
                let diag = if i == n - 1 { 4.0 - 1.0 / GAMMA } else { 4.0 };
                p = 1.0 / (diag - p);
                assert_eq!(f.rows[i][0].to_bits(), p.to_bits(), "n = {n}, row {i}");
            }
        }
    }

    #[test]
    fn interpolates_the_samples_and_is_c2_at_knots() {
        let samples: Vec<f64> = (0..11).map(|i| ((i * i) % 7) as f64 * 0.1).collect();
        let h = 0.3;
        let s = PeriodicCubicSpline::new(&samples, h).unwrap();
        let n = samples.len();
        for (i, &sample) in samples.iter().enumerate() {
            let [a, b, c, d] = s.coefficients()[i];
            let [a1, b1, c1, _] = s.coefficients()[(i + 1) % n];
            assert_eq!(a, sample);
            // continuity of u, u', u'' at the right end of interval i; values O(1), round-off 1e-12
            let tol = 1e-12 * (1.0 + a.abs().max(b.abs() * h).max(c.abs() * h * h));
            assert!((a + b * h + c * h * h + d * h * h * h - a1).abs() <= tol);
            assert!(((b + 2.0 * c * h + 3.0 * d * h * h) - b1).abs() * h <= tol);
            assert!(((2.0 * c + 6.0 * d * h) - 2.0 * c1).abs() * h * h <= tol);
        }
    }

    #[test]
    fn refit_gives_the_coefficients_of_a_new_spline_and_keeps_them_on_error() {
        let h = 0.25;
        let first: Vec<f64> = (0..13).map(|i| (i as f64 * 0.7).sin()).collect();
        let second: Vec<f64> = (0..13).map(|i| ((i * i) % 5) as f64 - 2.0).collect();
        let shorter: Vec<f64> = second[..9].to_vec();
        let mut s = PeriodicCubicSpline::new(&first, h).unwrap();
        // The same arithmetic in the same order: equal bit for bit, not within a tolerance.
        for samples in [&second, &shorter, &first] {
            s.refit(samples).unwrap();
            assert_eq!(s, PeriodicCubicSpline::new(samples, h).unwrap());
        }
        let before = s.clone();
        let mut bad = first.clone();
        bad[4] = f64::INFINITY;
        assert!(matches!(
            s.refit(&bad),
            Err(RoadError::NonFinite { index: 4, .. })
        ));
        assert!(matches!(
            s.refit(&first[..2]),
            Err(RoadError::TooFewSamples { got: 2, .. })
        ));
        assert_eq!(s, before);
    }

    #[test]
    fn rejects_bad_input() {
        assert!(matches!(
            PeriodicCubicSpline::new(&[1.0, 2.0], 1.0),
            Err(RoadError::TooFewSamples { got: 2, .. })
        ));
        assert!(matches!(
            PeriodicCubicSpline::new(&[1.0, 2.0, 3.0], -1.0),
            Err(RoadError::InvalidParameter {
                name: "spacing",
                ..
            })
        ));
        assert!(matches!(
            PeriodicCubicSpline::new(&[1.0, f64::NAN, 3.0], 1.0),
            Err(RoadError::NonFinite { index: 1, .. })
        ));
    }
}
