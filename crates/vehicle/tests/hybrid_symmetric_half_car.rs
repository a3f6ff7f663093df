//! An exactly symmetric half car whose wheelbase equals the road's wavelength: both wheels see
//! the same road at every instant, so the pitch stays at rest and the body heaves like a quarter
//! car of half the mass (`m z̈ = −2F` is `(m/2) z̈ = −F`). Both wheels' relative velocities cross
//! zero at the same instant, so every event is simultaneous: the half car must give the quarter
//! car's force on each wheel (twice its load in total) and twice its events per period, with a
//! bilinear damper and with Coulomb friction (both wheels stick together).

use crate::cell_means;
use std::f64::consts::{PI, TAU};
use washboard_integrator::{Method, Options, Start, integrate_sampled};
use washboard_road::HarmonicRoad;
use washboard_vehicle::hybrid::{
    HalfCarModel, QuarterCarModel, SteadySettings, WheelMode, periodic_steady_state,
};
use washboard_vehicle::{Axle, HalfCar, QuarterCar, Suspension};

const SPEED: f64 = 0.8;
const CELLS: usize = 64;

fn suspension(friction: f64) -> Suspension {
    Suspension {
        stiffness: 1.0,
        damping: 0.2,
        bilinear: 0.5,
        friction,
        cubic_stiffness: 0.0,
    }
}

fn opts() -> Options {
    Options::default()
        .with_method(Method::Dopri5)
        .with_tolerances(1e-11, 1e-13)
}

fn settings() -> SteadySettings {
    SteadySettings {
        tol: 1e-10,
        max_periods: 500,
        give_up_early: false,
    }
}

/// Cell boundaries of one period from `t0`.
fn bounds(t0: f64, period: f64) -> Vec<f64> {
    (0..=CELLS)
        .map(|k| t0 + period * k as f64 / CELLS as f64)
        .collect()
}

/// (cell forces, events per period, stick entries per period) of the quarter car of mass 1 on
/// the road seen by the half car's wheels (`cos(X + π)`, the front wheel at `X + π`).
fn quarter(friction: f64) -> (Vec<f64>, usize, usize) {
    let road = HarmonicRoad {
        amplitude: 1.0,
        wavelength: TAU,
        phase: PI,
    };
    let car = QuarterCar {
        mass: 1.0,
        suspension: suspension(friction),
    };
    let model = QuarterCarModel::new(car, &road, SPEED).unwrap();
    let period = TAU / SPEED;
    let start = Start::new(0.0, model.at_road(0.0));
    let ss = periodic_steady_state(&model, start, period, &opts(), &settings()).unwrap();
    let t0 = ss.start.t;
    let b = bounds(t0, period);
    let (end, states) = integrate_sampled(&model, ss.start, t0 + period, &opts(), &[&b]).unwrap();
    let sticks = end
        .events
        .iter()
        .filter(|e| e.to == WheelMode::Stick)
        .count();
    (
        cell_means::quarter(car.mass, &b, &states[0]),
        end.stats.events,
        sticks,
    )
}

/// (front + rear cell forces, events per period, stick entries per wheel and period) of the
/// symmetric half car of mass 2, `s_f = s_r = π` (wheelbase 2π = λ).
fn half(friction: f64) -> (Vec<f64>, usize, [usize; 2]) {
    let road = HarmonicRoad {
        amplitude: 1.0,
        wavelength: TAU,
        phase: 0.0,
    };
    let axle = Axle {
        distance: PI,
        suspension: suspension(friction),
    };
    let car = HalfCar {
        mass: 2.0,
        inertia: 1.5,
        front: axle,
        rear: axle,
    };
    let model = HalfCarModel::new(car, &road, SPEED).unwrap();
    let period = TAU / SPEED;
    // at the road under both wheels, pitch at rest (u(π) = −1, u̇(π) = 0)
    let y0 = nalgebra::Vector4::new(-1.0, 0.0, 0.0, 0.0);
    let ss =
        periodic_steady_state(&model, Start::new(0.0, y0), period, &opts(), &settings()).unwrap();
    let t0 = ss.start.t;
    let b = bounds(t0, period);
    let (end, states) =
        integrate_sampled(&model, ss.start, t0 + period, &opts(), &[&b, &b]).unwrap();
    let mut sticks = [0; 2];
    for e in &end.events {
        for (i, s) in sticks.iter_mut().enumerate() {
            if e.index == i && e.to[i] == WheelMode::Stick && e.from[i] != WheelMode::Stick {
                *s += 1;
            }
        }
    }
    let front_forces = cell_means::half(&car, true, &b, &states[0]);
    let rear_forces = cell_means::half(&car, false, &b, &states[1]);
    let total = front_forces
        .iter()
        .zip(&rear_forces)
        .map(|(f, r)| f + r)
        .collect();
    (total, end.stats.events, sticks)
}

fn check(friction: f64) {
    let (q, q_events, q_sticks) = quarter(friction);
    let (h, h_events, h_sticks) = half(friction);
    assert_eq!(h_events, 2 * q_events, "events per period");
    assert_eq!(h_sticks, [q_sticks, q_sticks], "stick entries per wheel");
    let scale = q.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    let err = q
        .iter()
        .zip(&h)
        .fold(0.0_f64, |m, (q, h)| m.max((h - 2.0 * q).abs()));
    // two integrations of the same motion at rtol 1e-11 with different error norms (2 vs 4
    // states): cell means agree to ~1e-10 of their scale; the fault gave 70 %
    eprintln!(
        "friction {friction}: events {h_events} vs {q_events}, sticks {h_sticks:?}, load error {:e}",
        err / (2.0 * scale)
    );
    assert!(
        err <= 1e-8 * 2.0 * scale,
        "load error {err:e} vs scale {scale:e}"
    );
}

#[test]
fn symmetric_bilinear_half_car_is_two_quarter_cars() {
    let (_, q_events, _) = quarter(0.0);
    assert_eq!(
        q_events, 2,
        "w changes sign twice per period on a harmonic road"
    );
    check(0.0);
}

#[test]
fn symmetric_half_car_sticks_on_both_wheels_at_once() {
    let (_, _, q_sticks) = quarter(0.45);
    assert!(q_sticks > 0, "the case must stick");
    check(0.45);
}
