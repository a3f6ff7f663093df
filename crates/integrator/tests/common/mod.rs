//! Shared test models.
#![allow(dead_code)]

use nalgebra::{SVector, Vector2};
use washboard_integrator::{Direction, PiecewiseSmooth, Transition};
use washboard_test_models::ForcedOscillator;

/// The forced undamped oscillator ẍ + x = cos 2t of [`ForcedOscillator`] (smooth,
/// non-autonomous; exact solution from rest `x = (cos t − cos 2t)/3`) as a system of the
/// integrator.
pub struct Forced;

impl Forced {
    /// The exact state `(x, ẋ)` at time `t` [s] from rest at t = 0.
    pub fn exact(t: f64) -> Vector2<f64> {
        Vector2::from(ForcedOscillator::exact(t))
    }
}

impl PiecewiseSmooth<2> for Forced {
    type Mode = ();
    fn num_switching(&self) -> usize {
        0
    }
    fn rhs(&self, _: &(), t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        Vector2::from(ForcedOscillator::rhs(t, &(*y).into()))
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

/// Friction mode of one Coulomb element.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slip {
    Up,
    Down,
    Stick,
}

/// Harmonically forced oscillator with viscous and Coulomb friction (Den Hartog 1931):
/// `m ẍ + d ẋ + c x + R sgn(ẋ) = F0 cos(Ω t)`, with sticking at ẋ = 0 while |F0 cos Ωt − c x| ≤ R.
#[derive(Debug, Clone, Copy)]
pub struct DenHartog {
    pub m: f64,
    pub c: f64,
    pub d: f64,
    pub r: f64,
    pub f0: f64,
    pub omega: f64,
}

impl DenHartog {
    /// Friction force needed to keep ẋ = 0 (ẍ = 0) at (t, x).
    fn needed(&self, t: f64, x: f64) -> f64 {
        self.f0 * (self.omega * t).cos() - self.c * x
    }
    /// Mode after an event in `from` (or at a start, `from = None`): leaving stick always slips.
    fn choose(&self, from: Option<Slip>, t: f64, x: f64) -> Slip {
        let f = self.needed(t, x);
        if from != Some(Slip::Stick) && f.abs() <= self.r {
            Slip::Stick
        } else if f > 0.0 {
            Slip::Up
        } else {
            Slip::Down
        }
    }
}

impl PiecewiseSmooth<2> for DenHartog {
    type Mode = Slip;
    fn num_switching(&self) -> usize {
        1
    }
    fn rhs(&self, mode: &Slip, t: f64, y: &SVector<f64, 2>) -> SVector<f64, 2> {
        let fr = match mode {
            Slip::Up => self.r,
            Slip::Down => -self.r,
            Slip::Stick => return Vector2::new(0.0, 0.0),
        };
        let a = (self.f0 * (self.omega * t).cos() - self.d * y[1] - self.c * y[0] - fr) / self.m;
        Vector2::new(y[1], a)
    }
    fn switching(&self, mode: &Slip, t: f64, y: &SVector<f64, 2>, g: &mut [f64]) {
        g[0] = match mode {
            Slip::Stick => self.needed(t, y[0]).abs() - self.r,
            _ => y[1],
        };
    }
    fn direction(&self, mode: &Slip, _: usize) -> Direction {
        match mode {
            Slip::Up => Direction::Falling,
            Slip::Down => Direction::Rising,
            Slip::Stick => Direction::Rising,
        }
    }
    fn event(&self, from: &Slip, _: usize, t: f64, y: &SVector<f64, 2>) -> Transition<Slip, 2> {
        let mode = self.choose(Some(*from), t, y[0]);
        // at a velocity zero the velocity is exactly 0 in the new mode (a state jump of ~1e-16)
        Transition {
            mode,
            state: Some(Vector2::new(y[0], 0.0)),
        }
    }
    fn initial_mode(&self, t: f64, y: &SVector<f64, 2>) -> Slip {
        if y[1] > 0.0 {
            Slip::Up
        } else if y[1] < 0.0 {
            Slip::Down
        } else {
            self.choose(None, t, y[0])
        }
    }
}
