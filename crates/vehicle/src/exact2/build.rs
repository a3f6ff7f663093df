//! Building the propagator: the six mode systems, their exact piece steps (augmented matrix
//! exponential), their switching functions, the piece length from the fastest mode, and the
//! Taylor series used within a piece.

use super::{
    ExactError, ExactWheeledQuarterCar, MAX_RHO_L, Mode, ModeData, PieceRoad, Role, Susp, Switch,
    TAYLOR_TERMS,
};
use crate::{ContactLaw, WheeledQuarterCar};
use nalgebra::{Matrix4, SMatrix, Vector4};

/// The most pieces per half knot interval (a slower car is refused rather than crawled).
const MAX_PIECES: f64 = 1e6;

/// The exact step of one mode over a length: `e^{Aτ}`, the responses to `d·s^j` and to `r`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct StepMats {
    pub(crate) e: Matrix4<f64>,
    pub(crate) t: [Vector4<f64>; 4],
    pub(crate) tr: Vector4<f64>,
}

impl StepMats {
    /// The step over `tau` from the 9×9 augmented exponential of
    /// `[[A, d, 0, 0, 0, r], [0, N, 0], [0, 0, 0]]` with the shift `N` on the basis
    /// `(s^j/j!)`: column `4 + j` of its top rows is the response to `d s^j/j!`.
    pub(crate) fn new(a: &Matrix4<f64>, d: &Vector4<f64>, r: &Vector4<f64>, tau: f64) -> Self {
        let mut m = SMatrix::<f64, 9, 9>::zeros();
        for i in 0..4 {
            for j in 0..4 {
                m[(i, j)] = a[(i, j)] * tau;
            }
            m[(i, 4)] = d[i] * tau;
            m[(i, 8)] = r[i] * tau;
        }
        for j in 4..7 {
            m[(j, j + 1)] = tau;
        }
        let x = m.exp();
        let e = Matrix4::from_fn(|i, j| x[(i, j)]);
        let mut t = [Vector4::zeros(); 4];
        let mut fact = 1.0;
        for (j, tj) in t.iter_mut().enumerate() {
            if j > 0 {
                fact *= j as f64;
            }
            // the column is the response to d s^j/j!
            *tj = Vector4::from_fn(|i, _| x[(i, 4 + j)]) * fact;
        }
        let tr = Vector4::from_fn(|i, _| x[(i, 8)]);
        Self { e, t, tr }
    }

    /// The state after the step from `z` with the road forcing monomials `q`.
    #[inline(always)]
    pub(crate) fn apply(&self, z: &Vector4<f64>, q: &[f64; 4]) -> Vector4<f64> {
        self.e * z
            + self.t[0] * q[0]
            + self.t[1] * q[1]
            + self.t[2] * q[2]
            + self.t[3] * q[3]
            + self.tr
    }
}

/// The Taylor series of the motion about a piece point: `z(s) = Σ_{j≤k} c_j s^j`, with `k` the
/// fewest terms whose truncation `(ρτ)^{k+1}/(k+1)!` is below 1e-18 for `s ≤ τ` (at most
/// [`TAYLOR_TERMS`]).
#[derive(Debug, Clone)]
pub(crate) struct Taylor {
    pub(crate) c: [Vector4<f64>; TAYLOR_TERMS + 1],
    pub(crate) k: usize,
}

/// The fewest Taylor terms `k ≥ 4` with `x^{k+1}/(k+1)! < 1e-18` for `x = ρτ`, at most
/// [`TAYLOR_TERMS`] (which `x ≤ MAX_RHO_L` never needs).
#[inline]
pub(crate) fn terms(x: f64) -> usize {
    let mut term = x;
    let mut k = 1;
    while k < TAYLOR_TERMS && term > 1e-18 {
        k += 1;
        term *= x / k as f64;
    }
    k.max(4)
}

impl Taylor {
    /// The series of mode `md` from `z` with the road forcing monomials `q` (about the same
    /// point), good for `s ≤ tau` (`ρ tau ≤ MAX_RHO_L`):
    /// `c_{j+1} = (A c_j + d q_j + r δ_{j0}) / (j + 1)`.
    pub(crate) fn new(md: &ModeData, z: &Vector4<f64>, q: &[f64; 4], k: usize) -> Self {
        let mut c = [Vector4::zeros(); TAYLOR_TERMS + 1];
        c[0] = *z;
        for j in 0..k {
            let mut next = md.a * c[j];
            if j < 4 {
                next += md.d * q[j];
            }
            if j == 0 {
                next += md.r;
            }
            c[j + 1] = next / (j + 1) as f64;
        }
        Self { c, k }
    }

    /// z(s).
    pub(crate) fn eval(&self, s: f64) -> Vector4<f64> {
        let mut z = self.c[self.k];
        for j in (0..self.k).rev() {
            z = z * s + self.c[j];
        }
        z
    }

    /// The scalar series `g(s) = Σ G_j s^j` of a switching function with road monomials `u`,
    /// `q` about the same point (terms beyond `k` are zero).
    pub(crate) fn switch_series(
        &self,
        sw: &Switch,
        u: &[f64; 4],
        q: &[f64; 4],
    ) -> [f64; TAYLOR_TERMS + 1] {
        let mut g = [0.0; TAYLOR_TERMS + 1];
        for (j, gj) in g.iter_mut().enumerate().take(self.k + 1) {
            *gj = sw.l.dot(&self.c[j]);
            if j < 4 {
                *gj += sw.kq * q[j] + sw.ku * u[j];
            }
        }
        g[0] += sw.k0;
        g
    }
}

/// `e^{Aτ}` by its Taylor series with `k` terms (τ within a piece: `ρτ ≤ MAX_RHO_L`; for the
/// Jacobian of a partial piece).
pub(crate) fn expm_short(a: &Matrix4<f64>, tau: f64, k: usize) -> Matrix4<f64> {
    let mut p = Matrix4::identity();
    for j in (1..=k).rev() {
        p = Matrix4::identity() + a * p * (tau / j as f64);
    }
    p
}

/// `(p(s), p'(s))` of the polynomial with monomial coefficients `g`.
#[inline]
pub(crate) fn poly(g: &[f64], s: f64) -> (f64, f64) {
    let mut v = 0.0;
    let mut d = 0.0;
    for &c in g.iter().rev() {
        d = d * s + v;
        v = v * s + c;
    }
    (v, d)
}

/// The monomials of `p(a + s)` from those of `p(s)` (a cubic).
#[inline(always)]
pub(crate) fn shift(p: &[f64; 4], a: f64) -> [f64; 4] {
    [
        p[0] + a * (p[1] + a * (p[2] + a * p[3])),
        p[1] + a * (2.0 * p[2] + 3.0 * a * p[3]),
        p[2] + 3.0 * a * p[3],
        p[3],
    ]
}

impl ExactWheeledQuarterCar {
    /// Builds the propagator for `car` at speed `speed` [m/s] over a road with knot spacing
    /// `spacing` [m], gravity `gravity` [m/s²] (static load `(m_s + m_u) g`) and contact law
    /// `contact`.
    ///
    /// Errors: `c₃ ≠ 0`; a mass, stiffness or tyre stiffness not positive, a damping or the
    /// friction negative, `|ζ| > 1`, speed or spacing not positive, a non-finite value; a static
    /// load `≤ 0` under unilateral contact (the wheel would never touch the road); a speed so low
    /// that a half knot interval needs more than 10⁶ pieces.
    pub fn new(
        car: &WheeledQuarterCar,
        speed: f64,
        spacing: f64,
        gravity: f64,
        contact: ContactLaw,
    ) -> Result<Self, ExactError> {
        let s = &car.body.suspension;
        if s.cubic_stiffness != 0.0 {
            return Err(ExactError::CubicStiffness {
                cubic_stiffness: s.cubic_stiffness,
            });
        }
        let check = |name: &'static str, value: f64, ok: bool, requirement: &'static str| {
            if value.is_finite() && ok {
                Ok(())
            } else {
                Err(ExactError::InvalidParameter {
                    name,
                    value,
                    requirement,
                })
            }
        };
        let pos = "positive and finite";
        let nonneg = "non-negative and finite";
        check("body.mass", car.body.mass, car.body.mass > 0.0, pos)?;
        check("wheel.mass", car.wheel.mass, car.wheel.mass > 0.0, pos)?;
        check("suspension.stiffness", s.stiffness, s.stiffness > 0.0, pos)?;
        check("suspension.damping", s.damping, s.damping >= 0.0, nonneg)?;
        check(
            "suspension.bilinear",
            s.bilinear,
            s.bilinear.abs() <= 1.0,
            "in [-1, 1] (both damping branches non-negative)",
        )?;
        check("suspension.friction", s.friction, s.friction >= 0.0, nonneg)?;
        let tyre = car.wheel.tyre;
        check(
            "wheel.tyre.stiffness",
            tyre.stiffness,
            tyre.stiffness > 0.0,
            pos,
        )?;
        check(
            "wheel.tyre.damping",
            tyre.damping,
            tyre.damping >= 0.0,
            nonneg,
        )?;
        check("speed", speed, speed > 0.0, pos)?;
        check("spacing", spacing, spacing > 0.0, pos)?;
        check("gravity", gravity, true, "finite")?;
        let unilateral = contact == ContactLaw::Unilateral;
        let static_load = car.total_mass() * gravity;
        if unilateral && static_load <= 0.0 {
            return Err(ExactError::InvalidParameter {
                name: "gravity",
                value: gravity,
                requirement: "positive under unilateral contact: with a static load ≤ 0 the wheel never touches the road",
            });
        }
        let (ms, mu, c) = (car.body.mass, car.wheel.mass, s.stiffness);
        let (ct, dt) = (tyre.stiffness, tyre.damping);
        let big_m = ms + mu;
        let r = s.friction;
        let half = 0.5 * spacing / speed;
        let smooth = s.bilinear == 0.0 && s.friction == 0.0;
        let mut systems = Vec::with_capacity(6);
        for index in 0..6 {
            let mode = Mode {
                susp: match index / 2 {
                    0 => Susp::Slip(0),
                    1 => Susp::Slip(1),
                    _ => Susp::Stick,
                },
                flight: index % 2 == 1,
            };
            let (ct_m, dt_m) = if mode.flight { (0.0, 0.0) } else { (ct, dt) };
            let mut a = Matrix4::zeros();
            a[(0, 1)] = 1.0;
            a[(2, 3)] = 1.0;
            let (d, rv) = match mode.susp {
                Susp::Slip(k) => {
                    let sign = if k == 0 { 1.0 } else { -1.0 };
                    let ds = s.slip_damping(sign);
                    a[(1, 0)] = -c / ms;
                    a[(1, 1)] = -ds / ms;
                    a[(1, 2)] = c / ms;
                    a[(1, 3)] = ds / ms;
                    a[(3, 0)] = c / mu;
                    a[(3, 1)] = ds / mu;
                    a[(3, 2)] = -(c + ct_m) / mu;
                    a[(3, 3)] = -(ds + dt_m) / mu;
                    let gravity_term = if mode.flight { static_load / mu } else { 0.0 };
                    let d = if mode.flight {
                        Vector4::zeros()
                    } else {
                        Vector4::new(0.0, 0.0, 0.0, 1.0 / mu)
                    };
                    (
                        d,
                        Vector4::new(0.0, -sign * r / ms, 0.0, sign * r / mu - gravity_term),
                    )
                }
                Susp::Stick => {
                    for row in [1, 3] {
                        a[(row, 2)] = -ct_m / big_m;
                        a[(row, 3)] = -dt_m / big_m;
                    }
                    if mode.flight {
                        let g = static_load / big_m;
                        (Vector4::zeros(), Vector4::new(0.0, -g, 0.0, -g))
                    } else {
                        (
                            Vector4::new(0.0, 1.0 / big_m, 0.0, 1.0 / big_m),
                            Vector4::zeros(),
                        )
                    }
                }
            };
            systems.push((mode, a, d, rv));
        }
        // The piece length: ρL ≤ MAX_RHO_L over every mode that can occur.
        let rho = systems
            .iter()
            .filter(|(m, ..)| unilateral || !m.flight)
            .filter(|(m, ..)| !(smooth && m.susp == Susp::Stick))
            .map(|(_, a, ..)| {
                a.complex_eigenvalues()
                    .iter()
                    .map(|l| l.norm())
                    .fold(0.0, f64::max)
            })
            .fold(0.0, f64::max);
        let ratio = half * rho / MAX_RHO_L;
        if ratio.is_nan() || ratio > MAX_PIECES {
            return Err(ExactError::InvalidParameter {
                name: "speed",
                value: speed,
                requirement: "fast enough that a half knot interval needs at most 1e6 pieces of the exact wheeled path (its fastest mode times the half interval Δx/(2v) is too large)",
            });
        }
        let sub = (ratio.ceil() as usize).max(1);
        let sub_len = half / sub as f64;
        let mut car_ = Self {
            ms,
            mu,
            c,
            ct,
            dt,
            friction: r,
            static_load,
            speed,
            spacing,
            half,
            unilateral,
            smooth,
            modes: Vec::with_capacity(6),
            sub,
            sub_len,
            rho,
        };
        for (mode, a, d, rv) in systems {
            let step = StepMats::new(&a, &d, &rv, sub_len);
            let row = |i: usize, cols: [usize; 2]| {
                step.e[(i, cols[0])].abs() + step.e[(i, cols[1])].abs()
            };
            let e_abs = [
                row(0, [0, 2]).max(row(2, [0, 2])),
                row(0, [1, 3]).max(row(2, [1, 3])),
                row(1, [0, 2]).max(row(3, [0, 2])),
                row(1, [1, 3]).max(row(3, [1, 3])),
            ];
            let mut t_abs = [[0.0; 2]; 5];
            for (j, v) in step.t.iter().chain(std::iter::once(&step.tr)).enumerate() {
                t_abs[j] = [v[0].abs().max(v[2].abs()), v[1].abs().max(v[3].abs())];
            }
            let switches = car_.switches(mode, &a, &d, &rv);
            car_.modes.push(ModeData {
                a,
                d,
                r: rv,
                e: step.e,
                t: step.t,
                tr: step.tr,
                switches,
                e_abs,
                t_abs,
            });
        }
        Ok(car_)
    }

    /// The switching functions that end `mode` (see the module docs).
    fn switches(
        &self,
        mode: Mode,
        a: &Matrix4<f64>,
        d: &Vector4<f64>,
        r: &Vector4<f64>,
    ) -> Vec<(Role, Switch)> {
        let make = |l: Vector4<f64>, kq: f64, ku: f64, k0: f64| Switch {
            l,
            kq,
            ku,
            k0,
            la: a.transpose() * l,
            kqd: l.dot(d),
            k0d: l.dot(r),
        };
        let mut out = Vec::new();
        let big_m = self.ms + self.mu;
        match mode.susp {
            Susp::Slip(k) if !self.smooth => {
                let s = if k == 0 { 1.0 } else { -1.0 };
                out.push((
                    Role::Reversal,
                    make(Vector4::new(0.0, s, 0.0, -s), 0.0, 0.0, 0.0),
                ));
            }
            Susp::Slip(_) => {}
            Susp::Stick => {
                // holding force f = l_f·z + kq_f q + k0_f
                let (lf, kqf, k0f) = if mode.flight {
                    (
                        Vector4::new(-self.c, 0.0, self.c, 0.0),
                        0.0,
                        self.ms * self.static_load / big_m,
                    )
                } else {
                    let k = self.ms / big_m;
                    (
                        Vector4::new(-self.c, 0.0, self.c + k * self.ct, k * self.dt),
                        -k,
                        0.0,
                    )
                };
                let rr = self.friction;
                out.push((Role::Release, make(-lf, -kqf, 0.0, rr - k0f)));
                out.push((Role::Release, make(lf, kqf, 0.0, rr + k0f)));
            }
        }
        if self.unilateral {
            if mode.flight {
                out.push((
                    Role::Landing,
                    make(
                        Vector4::new(0.0, 0.0, 1.0, 0.0),
                        0.0,
                        -1.0,
                        -self.static_load / self.ct,
                    ),
                ));
                if self.dt > 0.0 {
                    out.push((
                        Role::Landing,
                        make(
                            Vector4::new(0.0, 0.0, self.ct, self.dt),
                            -1.0,
                            0.0,
                            -self.static_load,
                        ),
                    ));
                }
            } else {
                out.push((
                    Role::LiftOff,
                    make(
                        Vector4::new(0.0, 0.0, -self.ct, -self.dt),
                        1.0,
                        0.0,
                        self.static_load,
                    ),
                ));
            }
        }
        out
    }

    /// Speed v [m/s].
    pub fn speed(&self) -> f64 {
        self.speed
    }

    /// Knot spacing Δx [m] the propagator was built for.
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Static load `S = (m_s + m_u) g` [N].
    pub fn static_load(&self) -> f64 {
        self.static_load
    }

    /// Largest eigenvalue modulus ρ [1/s] of the mode matrices (sets the piece length).
    pub fn fastest_rate(&self) -> f64 {
        self.rho
    }

    /// Equal pieces per half knot interval (`ρ h / MAX_RHO_L` rounded up, at least 1).
    pub fn subintervals(&self) -> usize {
        self.sub
    }

    /// Lap duration `N Δx / v` [s] on `road`.
    pub fn lap_duration(&self, road: super::RoadView<'_>) -> f64 {
        road.ring_length() / self.speed
    }

    /// The road monomials `u` and `q = c_t u + d_t u̇` of a piece from those of `u`.
    #[inline(always)]
    pub(crate) fn piece_road(&self, u: [f64; 4], t0: f64, x0: f64) -> PieceRoad {
        let (ct, dt) = (self.ct, self.dt);
        PieceRoad {
            u,
            q: [
                ct * u[0] + dt * u[1],
                ct * u[1] + 2.0 * dt * u[2],
                ct * u[2] + 3.0 * dt * u[3],
                ct * u[3],
            ],
            t0,
            x0,
        }
    }
}

impl Switch {
    /// `(g, ġ)` at state `z` with the road's `u, u̇, q, q̇` there (mode rate from `la`, `kqd`).
    #[inline(always)]
    pub(crate) fn value_rate(
        &self,
        z: &Vector4<f64>,
        u: f64,
        ud: f64,
        q: f64,
        qd: f64,
    ) -> (f64, f64) {
        let g = self.l.dot(z) + self.kq * q + self.ku * u + self.k0;
        let gd = self.la.dot(z) + self.kqd * q + self.k0d + self.kq * qd + self.ku * ud;
        (g, gd)
    }

    /// A rounding bound of g at `z` (the moduli of its terms times 1e-13).
    #[inline(always)]
    pub(crate) fn noise(&self, z: &Vector4<f64>, u: f64, q: f64) -> f64 {
        let mut s = (self.kq * q).abs() + (self.ku * u).abs() + self.k0.abs();
        for i in 0..4 {
            s += (self.l[i] * z[i]).abs();
        }
        1e-13 * s
    }
}
