//! The pitch-plane half car with a wheel and tyre on each axle (4 degrees of freedom) as a
//! piecewise-smooth system: per axle the suspension's slip/stick modes between the body point
//! and the wheel, and the tyre's contact/flight (see [`super::contact`]).
//!
//! State `(z, ż, θ, θ̇, y_uf, ẏ_uf, y_ur, ẏ_ur)` from static equilibrium. Body points
//! `y_f = z + s_f θ`, `y_r = z − s_r θ`; suspension `F_i(y_i − y_ui, ẏ_i − ẏ_ui)`; tyres at
//! `X + s_f` and `X − s_r` with dynamic forces `F_ti` (`S_wi` in flight). `m z̈ = −F_f − F_r`,
//! `J θ̈ = −s_f F_f + s_r F_r`, `m_ui ÿ_ui = F_i − F_ti`. The body points accelerate as
//! `ÿ_b = −A F` with `A = [[1/m + s_f²/J, 1/m − s_f s_r/J], [·, 1/m + s_r²/J]]`, the wheels as
//! `(F − F_t)/m_u`; a sticking element holds `ÿ_i = ÿ_ui`, i.e. `(B F)_i = F_ti/m_ui` with
//! `B = A + diag(1/m_u)`, solved together with the other element's law. Each tyre's force is
//! `−dq_i/dt` of `q_f = (m s_r ż + J θ̇)/L + m_uf ẏ_uf`, `q_r = (m s_f ż − J θ̇)/L + m_ur ẏ_ur`.

use super::contact::{AxleMode, contact_switch};
use super::wheeled_quarter::check_wheel;
use super::{
    HybridError, MAX_MODE_SWEEPS, RoadCurvature, WheelMode, check_suspension, max_damping,
    next_knot_time, next_mode, positive,
};
use crate::{ContactLaw, Suspension, Wheel, WheeledHalfCar};
use nalgebra::{SMatrix, SVector};

use washboard_integrator::{Direction, PiecewiseSmooth, Transition};

/// The wheeled half car over `road` at `speed` [m/s] under `gravity` [m/s²] and `contact`.
#[derive(Debug, Clone, Copy)]
pub struct WheeledHalfModel<'r, R: ?Sized> {
    car: WheeledHalfCar,
    road: &'r R,
    speed: f64,
    contact: ContactLaw,
    /// Static tyre loads `[S_wf, S_wr]` [N].
    static_loads: [f64; 2],
    // B = A + diag(1/m_u)
    b: [[f64; 2]; 2],
}

impl<'r, R: RoadCurvature + ?Sized> WheeledHalfModel<'r, R> {
    /// The model; checks the parameters (masses, inertia, distances, stiffnesses > 0; dampings
    /// ≥ 0; |ζ| ≤ 1; positive static loads under unilateral contact).
    pub fn new(
        car: WheeledHalfCar,
        road: &'r R,
        speed: f64,
        gravity: f64,
        contact: ContactLaw,
    ) -> Result<Self, HybridError> {
        let body = &car.body;
        positive("mass", body.mass)?;
        positive("inertia", body.inertia)?;
        positive("front distance", body.front.distance)?;
        positive("rear distance", body.rear.distance)?;
        check_suspension(&body.front.suspension, "front suspension")?;
        check_suspension(&body.rear.suspension, "rear suspension")?;
        check_wheel(&car.front_wheel)?;
        check_wheel(&car.rear_wheel)?;
        if !speed.is_finite() {
            return Err(HybridError::InvalidParameter {
                name: "speed",
                value: speed,
                requirement: "finite",
            });
        }
        let static_loads = wheeled_half_static_loads(&car, gravity);
        if contact == ContactLaw::Unilateral {
            positive("static front wheel load", static_loads[0])?;
            positive("static rear wheel load", static_loads[1])?;
        }
        let (m, j, sf, sr) = (
            body.mass,
            body.inertia,
            body.front.distance,
            body.rear.distance,
        );
        let b = [
            [
                1.0 / m + sf * sf / j + 1.0 / car.front_wheel.mass,
                1.0 / m - sf * sr / j,
            ],
            [
                1.0 / m - sf * sr / j,
                1.0 / m + sr * sr / j + 1.0 / car.rear_wheel.mass,
            ],
        ];
        Ok(Self {
            car,
            road,
            speed,
            contact,
            static_loads,
            b,
        })
    }

    /// The static tyre loads `[S_wf, S_wr]` [N].
    pub fn static_loads(&self) -> [f64; 2] {
        self.static_loads
    }

    fn susp(&self, i: usize) -> &Suspension {
        if i == 0 {
            &self.car.body.front.suspension
        } else {
            &self.car.body.rear.suspension
        }
    }

    fn wheel(&self, i: usize) -> &Wheel {
        if i == 0 {
            &self.car.front_wheel
        } else {
            &self.car.rear_wheel
        }
    }

    /// Road position of tyre `i` at time `t`.
    #[inline]
    fn position(&self, i: usize, t: f64) -> f64 {
        let b = &self.car.body;
        self.speed * t
            + if i == 0 {
                b.front.distance
            } else {
                -b.rear.distance
            }
    }

    /// Deflection and relative velocity of suspension `i`.
    #[inline]
    fn relative(&self, i: usize, y: &SVector<f64, 8>) -> (f64, f64) {
        let b = &self.car.body;
        let (s, k) = if i == 0 {
            (b.front.distance, 4)
        } else {
            (-b.rear.distance, 6)
        };
        (y[0] + s * y[2] - y[k], y[1] + s * y[3] - y[k + 1])
    }

    /// Tyre `i`'s compression δ [m] and the force `N = c_t δ + d_t δ̇` [N] it would carry.
    #[inline]
    pub fn tyre(&self, i: usize, t: f64, y: &SVector<f64, 8>) -> (f64, f64) {
        let x = self.position(i, t);
        let (u, slope) = self.road.elevation_and_slope(x);
        let ud = self.speed * slope;
        let k = 4 + 2 * i;
        let tyre = &self.wheel(i).tyre;
        let delta = self.static_loads[i] / tyre.stiffness - (y[k] - u);
        (
            delta,
            tyre.stiffness * delta - tyre.damping * (y[k + 1] - ud),
        )
    }

    /// Dynamic tyre forces `[F_tf, F_tr]` [N] (tension positive; `S_wi` in flight).
    #[inline]
    pub fn tyre_forces(&self, mode: &[AxleMode; 2], t: f64, y: &SVector<f64, 8>) -> [f64; 2] {
        let mut f = self.static_loads;
        for (i, fi) in f.iter_mut().enumerate() {
            if !mode[i].flight {
                *fi -= self.tyre(i, t, y).1;
            }
        }
        f
    }

    /// Suspension forces `[F_f, F_r]` [N] in `mode` (sticking elements from the constraint).
    #[inline]
    pub fn suspension_forces(&self, mode: &[AxleMode; 2], t: f64, y: &SVector<f64, 8>) -> [f64; 2] {
        let ft = self.tyre_forces(mode, t, y);
        let mut f = [0.0; 2];
        let mut stuck = [false; 2];
        for i in 0..2 {
            stuck[i] = mode[i].suspension == WheelMode::Stick;
            if !stuck[i] {
                let (x, w) = self.relative(i, y);
                f[i] = self.susp(i).mode_force(mode[i].suspension, x, w);
            }
        }
        let r = [ft[0] / self.wheel(0).mass, ft[1] / self.wheel(1).mass];
        let b = &self.b;
        match (stuck[0], stuck[1]) {
            (true, true) => {
                let det = b[0][0] * b[1][1] - b[0][1] * b[1][0];
                f[0] = (b[1][1] * r[0] - b[0][1] * r[1]) / det;
                f[1] = (b[0][0] * r[1] - b[1][0] * r[0]) / det;
            }
            (true, false) => f[0] = (r[0] - b[0][1] * f[1]) / b[0][0],
            (false, true) => f[1] = (r[1] - b[1][0] * f[0]) / b[1][1],
            (false, false) => {}
        }
        f
    }

    /// `mode` with each wheel's contact made consistent with the state (see
    /// [`super::WheeledQuarterModel::settle_contact`]).
    pub fn settle_contact(
        &self,
        t: f64,
        y: &SVector<f64, 8>,
        mut mode: [AxleMode; 2],
    ) -> [AxleMode; 2] {
        for (i, m) in mode.iter_mut().enumerate() {
            let (delta, n) = self.tyre(i, t, y);
            m.flight = self.contact == ContactLaw::Unilateral && !(delta > 0.0 && n > 0.0);
        }
        mode
    }

    /// Friction needed at element `i` to hold `w_i = 0` (element `i` stuck in `mode`).
    fn needed(&self, mode: &[AxleMode; 2], i: usize, t: f64, y: &SVector<f64, 8>) -> f64 {
        let f = self.suspension_forces(mode, t, y);
        f[i] - self.susp(i).spring_force(self.relative(i, y).0)
    }
}

/// Static tyre loads `[S_wf, S_wr]` [N] of a wheeled half car under `gravity`: the body weight
/// split by the lever rule plus each wheel's own weight.
pub fn wheeled_half_static_loads(car: &WheeledHalfCar, gravity: f64) -> [f64; 2] {
    let b = &car.body;
    let l = b.front.distance + b.rear.distance;
    let w = b.mass * gravity;
    [
        w * b.rear.distance / l + car.front_wheel.mass * gravity,
        w * b.front.distance / l + car.rear_wheel.mass * gravity,
    ]
}

impl<R: RoadCurvature + ?Sized> PiecewiseSmooth<8> for WheeledHalfModel<'_, R> {
    type Mode = [AxleMode; 2];

    fn num_switching(&self) -> usize {
        4
    }

    /// The largest eigenvalue modulus of the linearised car in contact (stiffer damping branch
    /// of each element; the cubic stiffening is not included).
    fn fastest_rate(&self) -> Option<f64> {
        let body = &self.car.body;
        let (m, j, sf, sr) = (
            body.mass,
            body.inertia,
            body.front.distance,
            body.rear.distance,
        );
        // generalised coordinates q = (z, θ, y_uf, y_ur): M q̈ + D q̇ + K q = 0
        let mut mass = SMatrix::<f64, 4, 4>::zeros();
        mass[(0, 0)] = m;
        mass[(1, 1)] = j;
        mass[(2, 2)] = self.car.front_wheel.mass;
        mass[(3, 3)] = self.car.rear_wheel.mass;
        let mut k = SMatrix::<f64, 4, 4>::zeros();
        let mut d = SMatrix::<f64, 4, 4>::zeros();
        for (i, (s, kt, dt)) in [
            (
                sf,
                self.car.front_wheel.tyre.stiffness,
                self.car.front_wheel.tyre.damping,
            ),
            (
                -sr,
                self.car.rear_wheel.tyre.stiffness,
                self.car.rear_wheel.tyre.damping,
            ),
        ]
        .into_iter()
        .enumerate()
        {
            let e = self.susp(i);
            // suspension deflection = z + s θ − y_ui: its gradient
            let mut g = SVector::<f64, 4>::zeros();
            g[0] = 1.0;
            g[1] = s;
            g[2 + i] = -1.0;
            k += g * g.transpose() * e.stiffness;
            d += g * g.transpose() * max_damping(e);
            k[(2 + i, 2 + i)] += kt;
            d[(2 + i, 2 + i)] += dt;
        }
        let minv = SMatrix::<f64, 4, 4>::from_diagonal(&mass.diagonal().map(|v| 1.0 / v));
        let mut a = SMatrix::<f64, 8, 8>::zeros();
        for i in 0..4 {
            a[(i, 4 + i)] = 1.0;
        }
        let mk = -(minv * k);
        let md = -(minv * d);
        for r in 0..4 {
            for c in 0..4 {
                a[(4 + r, c)] = mk[(r, c)];
                a[(4 + r, 4 + c)] = md[(r, c)];
            }
        }
        super::fastest_mode(&a)
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        let b = &self.car.body;
        let front = next_knot_time(self.road, self.speed, b.front.distance, t);
        let rear = next_knot_time(self.road, self.speed, -b.rear.distance, t);
        match (front, rear) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    #[inline]
    fn rhs(&self, mode: &[AxleMode; 2], t: f64, y: &SVector<f64, 8>) -> SVector<f64, 8> {
        let ft = self.tyre_forces(mode, t, y);
        let f = self.suspension_forces(mode, t, y);
        let b = &self.car.body;
        let (sf, sr) = (b.front.distance, b.rear.distance);
        SVector::<f64, 8>::from([
            y[1],
            (-f[0] - f[1]) / b.mass,
            y[3],
            (-sf * f[0] + sr * f[1]) / b.inertia,
            y[5],
            (f[0] - ft[0]) / self.car.front_wheel.mass,
            y[7],
            (f[1] - ft[1]) / self.car.rear_wheel.mass,
        ])
    }

    /// `g[i]`, i = 0, 1: suspension i (`w_i`, or `|f_i| − R_i` while stuck); `g[2 + i]`: tyre i's
    /// contact.
    fn switching(&self, mode: &[AxleMode; 2], t: f64, y: &SVector<f64, 8>, g: &mut [f64]) {
        for i in 0..2 {
            g[i] = if mode[i].suspension == WheelMode::Stick {
                self.needed(mode, i, t, y).abs() - self.susp(i).friction
            } else {
                self.relative(i, y).1
            };
            let (delta, n) = self.tyre(i, t, y);
            g[2 + i] = contact_switch(mode[i].flight, delta, n);
        }
    }

    fn direction(&self, mode: &[AxleMode; 2], i: usize) -> Direction {
        if i >= 2 {
            return match (self.contact, mode[i - 2].flight) {
                (ContactLaw::Bilateral, _) => Direction::Inactive,
                (_, false) => Direction::Falling,
                (_, true) => Direction::Rising,
            };
        }
        super::suspension_direction(self.susp(i), mode[i].suspension)
    }

    fn event(
        &self,
        mode: &[AxleMode; 2],
        i: usize,
        t: f64,
        y: &SVector<f64, 8>,
    ) -> Transition<[AxleMode; 2], 8> {
        self.events(mode, &[i], t, y)
    }

    /// Contacts first (each crossed tyre lifts off or lands), then the suspensions as in the
    /// lumped half car: each crossed element takes the mode its law gives with the other one's
    /// new mode, and every element at `w = 0` is checked again until no mode changes
    /// ([`MAX_MODE_SWEEPS`] at most).
    fn events(
        &self,
        mode: &[AxleMode; 2],
        crossed: &[usize],
        t: f64,
        y: &SVector<f64, 8>,
    ) -> Transition<[AxleMode; 2], 8> {
        let mut new = *mode;
        for &i in crossed {
            if i >= 2 {
                new[i - 2].flight = !mode[i - 2].flight;
            }
        }
        let decide = |new: &[AxleMode; 2], i: usize| {
            let mut trial = *new;
            trial[i].suspension = WheelMode::Stick;
            next_mode(
                self.susp(i),
                mode[i].suspension,
                self.needed(&trial, i, t, y),
            )
        };
        for &i in crossed {
            if i < 2 {
                new[i].suspension = decide(&new, i);
            }
        }
        for _ in 0..MAX_MODE_SWEEPS {
            let mut changed = false;
            for k in 0..2 {
                let next = if crossed.contains(&k) {
                    decide(&new, k)
                } else if new[k].suspension == WheelMode::Stick {
                    let f = self.needed(&new, k, t, y);
                    if f.abs() > self.susp(k).friction {
                        if f > 0.0 {
                            WheelMode::SlipPositive
                        } else {
                            WheelMode::SlipNegative
                        }
                    } else {
                        WheelMode::Stick
                    }
                } else {
                    new[k].suspension
                };
                if next != new[k].suspension {
                    new[k].suspension = next;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        Transition {
            mode: new,
            state: None,
        }
    }

    fn initial_mode(&self, t: f64, y: &SVector<f64, 8>) -> [AxleMode; 2] {
        let mut m = [AxleMode::ground(WheelMode::SlipPositive); 2];
        for (i, mi) in m.iter_mut().enumerate() {
            let (delta, n) = self.tyre(i, t, y);
            mi.flight = self.contact == ContactLaw::Unilateral && !(delta > 0.0 && n > 0.0);
            let w = self.relative(i, y).1;
            mi.suspension = if w > 0.0 {
                WheelMode::SlipPositive
            } else if w < 0.0 {
                WheelMode::SlipNegative
            } else {
                WheelMode::Stick
            };
        }
        for i in 0..2 {
            if m[i].suspension == WheelMode::Stick {
                let f = self.needed(&m, i, t, y);
                m[i].suspension = WheelMode::SlipPositive.min_stick(self.susp(i), f);
            }
        }
        m
    }
}
