//! The quarter car as a piecewise-smooth system, and its passages with cell-mean forces.

use super::{
    HybridError, RoadCurvature, WheelMode, check_suspension, max_damping, next_knot_time,
    next_mode, positive, scalar_rate, slip_force,
};
use crate::{QuarterCar, Suspension};
use nalgebra::{SVector, Vector2};
use washboard_integrator::{Direction, PiecewiseSmooth, Transition};

/// The quarter car driving over `road` at `speed` [m/s]; state `(y, ẏ)` [m, m/s].
#[derive(Debug, Clone, Copy)]
pub struct QuarterCarModel<'r, R: ?Sized> {
    car: QuarterCar,
    road: &'r R,
    speed: f64,
}

impl<'r, R: RoadCurvature + ?Sized> QuarterCarModel<'r, R> {
    /// The model; checks the parameters (m, c > 0, d, R ≥ 0, |ζ| ≤ 1, finite speed).
    pub fn new(car: QuarterCar, road: &'r R, speed: f64) -> Result<Self, HybridError> {
        positive("mass", car.mass)?;
        check_suspension(&car.suspension, "suspension")?;
        if !speed.is_finite() {
            return Err(HybridError::InvalidParameter {
                name: "speed",
                value: speed,
                requirement: "finite",
            });
        }
        Ok(Self { car, road, speed })
    }

    /// Road `(u, u̇, ü)` under the wheel at time `t` [m, m/s, m/s²].
    #[inline]
    pub(super) fn road_at(&self, t: f64) -> (f64, f64, f64) {
        let (u, slope, curvature) = self.road.elevation_slope_curvature(self.speed * t);
        (u, self.speed * slope, self.speed * self.speed * curvature)
    }

    /// Friction force [N] needed to hold `w = 0` at `(t, y)`: `f = −m ü − c x − c₃ x³`.
    #[inline]
    pub(super) fn needed_friction(&self, t: f64, y: &Vector2<f64>) -> f64 {
        let (u, _, a) = self.road_at(t);
        self.needed_friction_on(y, u, a)
    }

    /// [`Self::needed_friction`] on the road `u` [m], `ü` [m/s²] under the wheel.
    #[inline(always)]
    fn needed_friction_on(&self, y: &Vector2<f64>, u: f64, a: f64) -> f64 {
        -self.car.mass * a - self.car.suspension.spring_force(y[0] - u)
    }

    /// Suspension force F [N] (tension positive) in `mode` at `(t, y)`; in stick `F = −m ü`.
    pub fn force(&self, mode: WheelMode, t: f64, y: &Vector2<f64>) -> f64 {
        let (u, ud, a) = self.road_at(t);
        self.force_on(mode, y, (u, ud, a))
    }

    /// [`Self::force`] on the road `(u, u̇, ü)` under the wheel.
    #[inline(always)]
    fn force_on(&self, mode: WheelMode, y: &Vector2<f64>, (u, ud, a): (f64, f64, f64)) -> f64 {
        match mode {
            WheelMode::Stick => -self.car.mass * a,
            m => slip_force(&self.car.suspension, m, y[0] - u, y[1] - ud),
        }
    }

    /// The suspension's switching function `g₀` (as [`PiecewiseSmooth::switching`]) and its
    /// force F [N] (as [`Self::force`]) in `mode` at `(t, y)`, from one road lookup: the same
    /// values as the two calls.
    #[inline]
    pub(super) fn switching_and_force(
        &self,
        mode: WheelMode,
        t: f64,
        y: &Vector2<f64>,
    ) -> (f64, f64) {
        let (u, ud, a) = self.road_at(t);
        let g = match mode {
            WheelMode::Stick => {
                self.needed_friction_on(y, u, a).abs() - self.car.suspension.friction
            }
            _ => y[1] - ud,
        };
        (g, self.force_on(mode, y, (u, ud, a)))
    }

    /// The state with zero deflection and zero relative velocity at `t` (`y = u`, `ẏ = u̇`).
    pub fn at_road(&self, t: f64) -> Vector2<f64> {
        let (u, ud, _) = self.road_at(t);
        Vector2::new(u, ud)
    }
}

impl<R: RoadCurvature + ?Sized> PiecewiseSmooth<2> for QuarterCarModel<'_, R> {
    type Mode = WheelMode;

    fn num_switching(&self) -> usize {
        1
    }

    /// The faster root of `m λ² + d(1 + |ζ|) λ + c = 0` (the cubic term's stiffening at large
    /// deflection is not included).
    fn fastest_rate(&self) -> Option<f64> {
        let s = &self.car.suspension;
        let m = self.car.mass;
        Some(scalar_rate(max_damping(s) / m, s.stiffness / m))
    }

    fn next_breakpoint(&self, t: f64) -> Option<f64> {
        next_knot_time(self.road, self.speed, 0.0, t)
    }

    #[inline]
    fn rhs(&self, mode: &WheelMode, t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        let (u, ud, a) = self.road_at(t);
        let acc = match mode {
            WheelMode::Stick => a,
            m => -slip_force(&self.car.suspension, *m, y[0] - u, y[1] - ud) / self.car.mass,
        };
        Vector2::new(y[1], acc)
    }

    #[inline]
    fn switching(&self, mode: &WheelMode, t: f64, y: &SVector<f64, 2>, g: &mut [f64]) {
        g[0] = match mode {
            WheelMode::Stick => self.needed_friction(t, y).abs() - self.car.suspension.friction,
            _ => y[1] - self.speed * self.road.slope(self.speed * t),
        };
    }

    fn direction(&self, mode: &WheelMode, _: usize) -> Direction {
        super::suspension_direction(&self.car.suspension, *mode)
    }

    fn event(
        &self,
        mode: &WheelMode,
        _: usize,
        t: f64,
        y: &SVector<f64, 2>,
    ) -> Transition<WheelMode, 2> {
        let f = self.needed_friction(t, y);
        let new = next_mode(&self.car.suspension, *mode, f);
        // w = 0 exactly at the switch (a jump of the order of the root bracket, ~1e-13 ẅ)
        let (_, ud, _) = self.road_at(t);
        Transition {
            mode: new,
            state: Some(Vector2::new(y[0], ud)),
        }
    }

    fn initial_mode(&self, t: f64, y: &SVector<f64, 2>) -> WheelMode {
        let w = y[1] - self.speed * self.road.slope(self.speed * t);
        if w > 0.0 {
            WheelMode::SlipPositive
        } else if w < 0.0 {
            WheelMode::SlipNegative
        } else {
            let f = self.needed_friction(t, y);
            next_mode(&self.car.suspension, WheelMode::SlipPositive, f)
                .min_stick(&self.car.suspension, f)
        }
    }
}

impl WheelMode {
    /// At a start with `w = 0`: stick when friction can hold it, else slip along `f`.
    pub(super) fn min_stick(self, s: &Suspension, f: f64) -> WheelMode {
        if s.friction > 0.0 && f.abs() <= s.friction {
            WheelMode::Stick
        } else if f >= 0.0 {
            WheelMode::SlipPositive
        } else {
            WheelMode::SlipNegative
        }
    }
}
