//! Alternating frequency–time: the nonlinear forces' harmonics and their Jacobian kernels
//! (bilinear damper, cubic spring, exact Coulomb friction from the zeros of x').

use super::*;

impl MhbSolver {
    /// Fills `buf` with x'(θ_n), n = 0..N (real parts).
    pub(super) fn synthesise_velocity(&mut self, eta: f64, x: &[Complex64]) {
        self.buf.fill(Complex64::new(0.0, 0.0));
        let n = self.n;
        for (j, xj) in x.iter().enumerate().skip(1) {
            let s = Complex64::new(0.0, j as f64 * eta) * xj * 0.5;
            self.buf[j] += s;
            self.buf[n - j] += s.conj();
        }
        self.inverse
            .process_with_scratch(&mut self.buf, &mut self.scratch);
    }

    /// AFT: fills `g_hat`, `dg_hat` (two-sided, 0..=2H) for displacement harmonics x.
    ///
    /// The same inputs bit for bit as the last call leave the harmonics as they are (the AFT is
    /// a function of them alone): Newton's converged point is evaluated again for its forces.
    pub(super) fn aft(&mut self, groups: &QuarterCarGroups, x: &[Complex64], law: Law) {
        let key = &mut self.aft_key_next;
        key.clear();
        key.extend([groups.eta, groups.cubic, law.zb, law.r, law.delta].map(f64::to_bits));
        key.push(u64::from(law.exact));
        key.extend(x.iter().flat_map(|c| [c.re.to_bits(), c.im.to_bits()]));
        if *key == self.aft_key {
            return;
        }
        std::mem::swap(&mut self.aft_key, &mut self.aft_key_next);
        self.synthesise_velocity(groups.eta, x);
        for (c, v) in self.buf.iter_mut().zip(self.vel.iter_mut()) {
            *v = c.re;
            let (g, dg) = law.eval(c.re);
            *c = Complex64::new(g, dg);
        }
        self.forward
            .process_with_scratch(&mut self.buf, &mut self.scratch);
        // Two real signals packed as g + i g': split by Hermitian symmetry.
        let n = self.n;
        let inv = 1.0 / n as f64;
        for k in 0..=2 * self.config.harmonics {
            let a = self.buf[k];
            let b = self.buf[(n - k) % n].conj();
            self.g_hat[k] = (a + b) * (0.5 * inv);
            self.dg_hat[k] = (a - b) * Complex64::new(0.0, -0.5 * inv);
        }
        if groups.cubic != 0.0 {
            self.add_cubic(groups.cubic, x);
        }
        if law.exact && law.r > 0.0 {
            self.add_exact_friction(groups.eta, x, law.r);
        }
    }

    /// Adds the harmonics of the cubic spring `κ₃x³` to `g_hat` and fills `dx_hat` with those of
    /// `3κ₃x²` (module docs), x synthesised from X_0..=X_H.
    pub(super) fn add_cubic(&mut self, cubic: f64, x: &[Complex64]) {
        let n = self.n;
        self.xbuf.fill(Complex64::new(0.0, 0.0));
        self.xbuf[0] = Complex64::new(x[0].re, 0.0);
        for (j, xj) in x.iter().enumerate().skip(1) {
            self.xbuf[j] += xj * 0.5;
            self.xbuf[n - j] += xj.conj() * 0.5;
        }
        self.inverse
            .process_with_scratch(&mut self.xbuf, &mut self.scratch);
        for c in self.xbuf.iter_mut() {
            let v = c.re;
            *c = Complex64::new(cubic * v * v * v, 3.0 * cubic * v * v);
        }
        self.forward
            .process_with_scratch(&mut self.xbuf, &mut self.scratch);
        let inv = 1.0 / n as f64;
        for k in 0..=2 * self.config.harmonics {
            let a = self.xbuf[k];
            let b = self.xbuf[(n - k) % n].conj();
            self.g_hat[k] += (a + b) * (0.5 * inv);
            self.dx_hat[k] = (a - b) * Complex64::new(0.0, -0.5 * inv);
        }
    }

    /// Adds the exact harmonics of `r·sgn(x')` and of its derivative `2r·δ(x')` to `g_hat`,
    /// `dg_hat`. With the zeros θ_z of x' (slope s_z = dx'/dθ) and jumps Δ_z = 2 sgn(s_z):
    /// two-sided `ŝ_k = Σ_z Δ_z e^{−ikθ_z} / (2πik)` (k ≠ 0), `ŝ_0` the mean of the signs over
    /// the intervals; `d sgn(x')/dp = 2 δ(x') ∂x'/∂p` with `δ(x'(θ)) = Σ_z δ(θ − θ_z)/|s_z|`, so
    /// the Jacobian's kernel gains `(r/π) Σ_z e^{−ikθ_z}/|s_z|`.
    pub(super) fn add_exact_friction(&mut self, eta: f64, x: &[Complex64], r: f64) {
        let n = self.n;
        let cell = 2.0 * PI / n as f64;
        self.zeros.clear();
        for i in 0..n {
            let (a, b) = (self.vel[i], self.vel[(i + 1) % n]);
            if (a >= 0.0) != (b >= 0.0) {
                let t0 = i as f64 * cell;
                self.zeros
                    .push(refine_zero(eta, x, t0, t0 + cell, a >= 0.0));
            }
        }
        if self.zeros.is_empty() {
            let sign = if self.vel[0] >= 0.0 { 1.0 } else { -1.0 };
            self.g_hat[0] += r * sign;
            return;
        }
        let count = self.zeros.len();
        let mut mean = 0.0;
        for (idx, &(t, slope)) in self.zeros.iter().enumerate() {
            let next = if idx + 1 < count {
                self.zeros[idx + 1].0
            } else {
                self.zeros[0].0 + 2.0 * PI
            };
            mean += slope.signum() * (next - t);
        }
        self.g_hat[0] += r * mean / (2.0 * PI);
        for k in 0..=2 * self.config.harmonics {
            let kf = k as f64;
            let mut jump_sum = Complex64::new(0.0, 0.0);
            let mut delta_sum = Complex64::new(0.0, 0.0);
            for &(t, slope) in &self.zeros {
                let e = Complex64::from_polar(1.0, -kf * t);
                jump_sum += e * (2.0 * slope.signum());
                delta_sum += e / slope.abs();
            }
            if k > 0 {
                self.g_hat[k] += jump_sum * r / Complex64::new(0.0, 2.0 * PI * kf);
            }
            self.dg_hat[k] += delta_sum * (r / PI);
        }
    }

    /// Residual (and optionally Jacobian) of the packed unknowns.
    pub(super) fn residual(
        &mut self,
        groups: &QuarterCarGroups,
        forcing: &[Complex64],
        law: Law,
        z: &DVector<f64>,
        jac: Option<&mut DMatrix<f64>>,
    ) -> DVector<f64> {
        let h = self.config.harmonics;
        let eta = groups.eta;
        let x = unpack(z, h);
        self.aft(groups, &x, law);
        let mut res = DVector::zeros(2 * h + 1);
        res[0] = x[0].re + self.g_hat[0].re;
        for j in 1..=h {
            let w = j as f64 * eta;
            let l = Complex64::new(1.0 - w * w, w * groups.beta);
            let rj = l * x[j] + 2.0 * self.g_hat[j] - forcing[j];
            res[2 * j - 1] = rj.re;
            res[2 * j] = rj.im;
        }
        if let Some(jac) = jac {
            jac.fill(0.0);
            jac[(0, 0)] = 1.0;
            // c_k for k in −2H..=2H from the stored 0..=2H (c_{−k} = conj c_k).
            let c = |k: isize| -> Complex64 {
                let v = self.dg_hat[k.unsigned_abs()];
                if k < 0 { v.conj() } else { v }
            };
            for m in 1..=h {
                let me = m as f64 * eta;
                let (mi, ji_max) = (m as isize, h);
                // Row 0 (mean): d/da_m = mη Im c_m, d/db_m = −mη Re c_m.
                jac[(0, 2 * m - 1)] = me * c(mi).im;
                jac[(0, 2 * m)] = -me * c(mi).re;
                for j in 1..=ji_max {
                    let ji = j as isize;
                    let mut da = Complex64::new(0.0, me) * (c(ji - mi) - c(ji + mi));
                    let mut db = -me * (c(ji - mi) + c(ji + mi));
                    if j == m {
                        let w = j as f64 * eta;
                        let l = Complex64::new(1.0 - w * w, w * groups.beta);
                        da += l;
                        db += l * Complex64::new(0.0, 1.0);
                    }
                    jac[(2 * j - 1, 2 * m - 1)] = da.re;
                    jac[(2 * j, 2 * m - 1)] = da.im;
                    jac[(2 * j - 1, 2 * m)] = db.re;
                    jac[(2 * j, 2 * m)] = db.im;
                }
            }
            if groups.cubic != 0.0 {
                self.add_cubic_jacobian(jac);
            }
        }
        res
    }

    /// The cubic spring's part of the Jacobian from the displacement kernel d_k = `dx_hat`
    /// (two-sided, `d_{−k} = conj d_k`): with `∂x/∂X_0 = 1`, `∂x/∂a_m = cos mθ`,
    /// `∂x/∂b_m = −sin mθ`, row 0 (the mean `X_0 + Ĝ_0`) gains `d_0`, `Re d_m`, `Im d_m`, and row j
    /// (`2Ĝ_j`) gains `2 d_j`, `d_{j−m} + d_{j+m}`, `i (d_{j−m} − d_{j+m})`.
    pub(super) fn add_cubic_jacobian(&self, jac: &mut DMatrix<f64>) {
        let h = self.config.harmonics;
        let d = |k: isize| -> Complex64 {
            let v = self.dx_hat[k.unsigned_abs()];
            if k < 0 { v.conj() } else { v }
        };
        jac[(0, 0)] += d(0).re;
        for j in 1..=h {
            let dj = d(j as isize) * 2.0;
            jac[(2 * j - 1, 0)] += dj.re;
            jac[(2 * j, 0)] += dj.im;
        }
        for m in 1..=h {
            let mi = m as isize;
            jac[(0, 2 * m - 1)] += d(mi).re;
            jac[(0, 2 * m)] += d(mi).im;
            for j in 1..=h {
                let ji = j as isize;
                let da = d(ji - mi) + d(ji + mi);
                let db = Complex64::new(0.0, 1.0) * (d(ji - mi) - d(ji + mi));
                jac[(2 * j - 1, 2 * m - 1)] += da.re;
                jac[(2 * j, 2 * m - 1)] += da.im;
                jac[(2 * j - 1, 2 * m)] += db.re;
                jac[(2 * j, 2 * m)] += db.im;
            }
        }
    }
}

/// x'(θ) = Re Σ i jη X_j e^{ijθ} and its slope dx'/dθ = Re Σ −j²η X_j e^{ijθ}.
pub(super) fn velocity_and_slope(eta: f64, x: &[Complex64], theta: f64) -> (f64, f64) {
    let step = Complex64::from_polar(1.0, theta);
    let mut e = Complex64::new(1.0, 0.0);
    let (mut v, mut s) = (0.0, 0.0);
    for (j, xj) in x.iter().enumerate().skip(1) {
        e *= step;
        let term = xj * e;
        let jf = j as f64;
        v -= jf * eta * term.im;
        s -= jf * jf * eta * term.re;
    }
    (v, s)
}

/// The zero of x' in the grid cell [t0, t1] whose left end has sign `left_nonneg`
/// (safeguarded Newton on the trigonometric polynomial, to round-off); returns (θ, slope).
pub(super) fn refine_zero(
    eta: f64,
    x: &[Complex64],
    t0: f64,
    t1: f64,
    left_nonneg: bool,
) -> (f64, f64) {
    let (mut lo, mut hi) = (t0, t1);
    let mut t = 0.5 * (lo + hi);
    for _ in 0..100 {
        let (v, s) = velocity_and_slope(eta, x, t);
        if (v >= 0.0) == left_nonneg {
            lo = t;
        } else {
            hi = t;
        }
        let newton = t - v / s;
        let next = if s != 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - t).abs() <= 4.0 * f64::EPSILON * t.abs().max(1.0)
            || hi - lo <= 4.0 * f64::EPSILON
        {
            t = next;
            break;
        }
        t = next;
    }
    let (_, s) = velocity_and_slope(eta, x, t);
    (t, s)
}
