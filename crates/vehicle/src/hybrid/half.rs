//! The pitch-plane half car as a piecewise-smooth system (both wheels' modes resolved together
//! at an event), and its passages with cell-mean forces.

use super::{
    HybridError, RoadCurvature, WheelMode, check_suspension, max_damping, next_knot_time,
    next_mode, positive, slip_force,
};
use crate::{HalfCar, Suspension};
use nalgebra::{Matrix4, SVector, Vector4};
use washboard_integrator::{Direction, PiecewiseSmooth, Transition};

/// Sweeps over the wheels at most when their new modes are settled after an event (two wheels
/// settle in two or three).
pub const MAX_MODE_SWEEPS: usize = 8;

/// The half car over `road` at `speed` [m/s]; state `(z, ż, θ, θ̇)` [m, m/s, rad, rad/s];
/// modes `[front, rear]`.
#[derive(Debug, Clone, Copy)]
pub struct HalfCarModel<'r, R: ?Sized> {
    car: HalfCar,
    road: &'r R,
    speed: f64,
    // ÿ = −A F with A = [[a, b], [b, c]]
    a: f64,
    b: f64,
    c: f64,
}

/// Kinematics of one wheel at one instant.
#[derive(Debug, Clone, Copy)]
struct Wheel {
    x: f64,
    w: f64,
    acc: f64,
}

impl<'r, R: RoadCurvature + ?Sized> HalfCarModel<'r, R> {
    /// The model; checks the parameters (m, J, s_f, s_r, c > 0; d, R ≥ 0; |ζ| ≤ 1).
    pub fn new(car: HalfCar, road: &'r R, speed: f64) -> Result<Self, HybridError> {
        positive("mass", car.mass)?;
        positive("inertia", car.inertia)?;
        positive("front distance", car.front.distance)?;
        positive("rear distance", car.rear.distance)?;
        check_suspension(&car.front.suspension, "front suspension")?;
        check_suspension(&car.rear.suspension, "rear suspension")?;
        if !speed.is_finite() {
            return Err(HybridError::InvalidParameter {
                name: "speed",
                value: speed,
                requirement: "finite",
            });
        }
        let (m, j, sf, sr) = (car.mass, car.inertia, car.front.distance, car.rear.distance);
        Ok(Self {
            car,
            road,
            speed,
            a: 1.0 / m + sf * sf / j,
            b: 1.0 / m - sf * sr / j,
            c: 1.0 / m + sr * sr / j,
        })
    }

    fn susp(&self, i: usize) -> &Suspension {
        if i == 0 {
            &self.car.front.suspension
        } else {
            &self.car.rear.suspension
        }
    }

    #[inline]
    fn wheels(&self, t: f64, y: &Vector4<f64>) -> [Wheel; 2] {
        let (sf, sr, v) = (self.car.front.distance, self.car.rear.distance, self.speed);
        let xw = v * t;
        let one = |pos: f64, yy: f64, yd: f64| {
            let (u, slope, curvature) = self.road.elevation_slope_curvature(pos);
            Wheel {
                x: yy - u,
                w: yd - v * slope,
                acc: v * v * curvature,
            }
        };
        [
            one(xw + sf, y[0] + sf * y[2], y[1] + sf * y[3]),
            one(xw - sr, y[0] - sr * y[2], y[1] - sr * y[3]),
        ]
    }

    /// Suspension forces `[F_f, F_r]` [N] in `mode` (stuck elements from the constraint).
    #[inline]
    fn forces_of(&self, mode: &[WheelMode; 2], wh: &[Wheel; 2]) -> [f64; 2] {
        let mut f = [0.0; 2];
        for i in 0..2 {
            if mode[i] != WheelMode::Stick {
                f[i] = slip_force(self.susp(i), mode[i], wh[i].x, wh[i].w);
            }
        }
        match (mode[0] == WheelMode::Stick, mode[1] == WheelMode::Stick) {
            (true, true) => {
                let det = self.a * self.c - self.b * self.b;
                f[0] = -(self.c * wh[0].acc - self.b * wh[1].acc) / det;
                f[1] = -(self.a * wh[1].acc - self.b * wh[0].acc) / det;
            }
            (true, false) => f[0] = -(wh[0].acc + self.b * f[1]) / self.a,
            (false, true) => f[1] = -(wh[1].acc + self.b * f[0]) / self.c,
            (false, false) => {}
        }
        f
    }

    /// Suspension forces `[F_f, F_r]` [N] (tension positive) in `mode` at `(t, y)`.
    pub fn forces(&self, mode: &[WheelMode; 2], t: f64, y: &Vector4<f64>) -> [f64; 2] {
        self.forces_of(mode, &self.wheels(t, y))
    }

    /// Friction force needed at wheel `i` to hold its `w = 0`, with the modes `mode` (wheel `i`
    /// stuck in them).
    fn needed(&self, mode: &[WheelMode; 2], i: usize, wh: &[Wheel; 2]) -> f64 {
        let f = self.forces_of(mode, wh);
        f[i] - self.susp(i).spring_force(wh[i].x)
    }
}

impl<R: RoadCurvature + ?Sized> PiecewiseSmooth<4> for HalfCarModel<'_, R> {
    type Mode = [WheelMode; 2];

    fn num_switching(&self) -> usize {
        2
    }

    /// The largest eigenvalue modulus of the linearised car in wheel coordinates,
    /// `ẍ = −A (K x + D ẋ)` with the stiffer damping branch of each element (the cubic term's
    /// stiffening at large deflection is not included).
    fn fastest_rate(&self) -> Option<f64> {
        let (sf, sr) = (self.susp(0), self.susp(1));
        let (kf, kr) = (sf.stiffness, sr.stiffness);
        let (df, dr) = (max_damping(sf), max_damping(sr));
        let (a, b, c) = (self.a, self.b, self.c);
        #[rustfmt::skip]
        let m = Matrix4::new(
            0.0, 0.0, 1.0, 0.0,
            0.0, 0.0, 0.0, 1.0,
            -a * kf, -b * kr, -a * df, -b * dr,
            -b * kf, -c * kr, -b * df, -c * dr,
        );
        super::fastest_mode(&m)
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        let (sf, sr) = (self.car.front.distance, self.car.rear.distance);
        let front = next_knot_time(self.road, self.speed, sf, t);
        let rear = next_knot_time(self.road, self.speed, -sr, t);
        match (front, rear) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    #[inline]
    fn rhs(&self, mode: &[WheelMode; 2], t: f64, y: &SVector<f64, 4>) -> SVector<f64, 4> {
        let f = self.forces_of(mode, &self.wheels(t, y));
        let (sf, sr) = (self.car.front.distance, self.car.rear.distance);
        Vector4::new(
            y[1],
            (-f[0] - f[1]) / self.car.mass,
            y[3],
            (-sf * f[0] + sr * f[1]) / self.car.inertia,
        )
    }

    fn switching(&self, mode: &[WheelMode; 2], t: f64, y: &SVector<f64, 4>, g: &mut [f64]) {
        let wh = self.wheels(t, y);
        for i in 0..2 {
            g[i] = if mode[i] == WheelMode::Stick {
                self.needed(mode, i, &wh).abs() - self.susp(i).friction
            } else {
                wh[i].w
            };
        }
    }

    fn direction(&self, mode: &[WheelMode; 2], i: usize) -> Direction {
        super::suspension_direction(self.susp(i), mode[i])
    }

    fn event(
        &self,
        mode: &[WheelMode; 2],
        i: usize,
        t: f64,
        y: &SVector<f64, 4>,
    ) -> Transition<[WheelMode; 2], 4> {
        self.events(mode, &[i], t, y)
    }

    /// Both wheels' new modes at once: each wheel whose switching function crossed takes the
    /// mode its law gives (stick when the friction can hold it, else slip along the needed
    /// force; without friction the slip reverses) with the other wheel in its current new mode;
    /// then every wheel at `w = 0` (crossed or stuck) is checked again against the others' new
    /// modes until no mode changes (a stuck wheel loses its grip when the other one's change
    /// asks more than `R` of it, and a crossing wheel decided before that change decides again).
    /// Two wheels settle within a few sweeps; [`MAX_MODE_SWEEPS`] bounds the loop.
    fn events(
        &self,
        mode: &[WheelMode; 2],
        crossed: &[usize],
        t: f64,
        y: &SVector<f64, 4>,
    ) -> Transition<[WheelMode; 2], 4> {
        let wh = self.wheels(t, y);
        let mut new = *mode;
        let decide = |new: &[WheelMode; 2], i: usize| {
            let mut trial = *new;
            trial[i] = WheelMode::Stick;
            next_mode(self.susp(i), mode[i], self.needed(&trial, i, &wh))
        };
        for &i in crossed {
            new[i] = decide(&new, i);
        }
        for _ in 0..MAX_MODE_SWEEPS {
            let mut changed = false;
            for k in 0..2 {
                let next = if crossed.contains(&k) {
                    decide(&new, k)
                } else if new[k] == WheelMode::Stick {
                    let f = self.needed(&new, k, &wh);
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
                    new[k]
                };
                if next != new[k] {
                    new[k] = next;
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

    fn initial_mode(&self, t: f64, y: &SVector<f64, 4>) -> [WheelMode; 2] {
        let wh = self.wheels(t, y);
        let mut m = [WheelMode::SlipPositive; 2];
        for i in 0..2 {
            m[i] = if wh[i].w > 0.0 {
                WheelMode::SlipPositive
            } else if wh[i].w < 0.0 {
                WheelMode::SlipNegative
            } else {
                WheelMode::Stick
            };
        }
        for i in 0..2 {
            if m[i] == WheelMode::Stick {
                let f = self.needed(&m, i, &wh);
                m[i] = WheelMode::SlipPositive.min_stick(self.susp(i), f);
            }
        }
        m
    }
}
