//! Lift-off and landing against a case solved independently: the undamped lumped quarter car
//! on a harmonic road, in contact `y'' = −ω0² (y − u)` in closed form, in flight free fall
//! `y'' = −g`, lift-off where `c (y − u) = S` and landing where `y − u = x_free = S/c`, both
//! located by bisection on the closed forms. And the flight laws of the two-mass car: zero
//! tyre force in flight, a damped tyre that releases at `N = 0` with `δ > 0`.

use nalgebra::{Vector2, Vector4};
use std::f64::consts::TAU;
use washboard_integrator::PiecewiseSmooth;
use washboard_integrator::{Method, Options, Start, integrate};
use washboard_road::HarmonicRoad;
use washboard_vehicle::hybrid::{AxleMode, LumpedFlightModel, WheelMode, WheeledQuarterModel};
use washboard_vehicle::{ContactLaw, QuarterCar, Suspension, Tyre, Wheel, WheeledQuarterCar};

/// Bisection of `f` on `[a, b]` (a sign change) to 1e-15 s.
fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    assert!(fa * f(b) <= 0.0, "no sign change on [{a}, {b}]");
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (f(m) > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
        if b - a < 1e-15 {
            break;
        }
    }
    0.5 * (a + b)
}

/// The first sign change of `f` after `t0`, scanned in steps of `h`, then bisected.
fn first_root(f: impl Fn(f64) -> f64 + Copy, t0: f64, h: f64) -> f64 {
    let mut t = t0;
    while f(t) * f(t + h) > 0.0 {
        t += h;
        assert!(t < t0 + 100.0, "no root");
    }
    bisect(f, t, t + h)
}

#[test]
fn lumped_lift_off_and_landing_match_the_closed_form_and_free_fall() {
    // m = 1 kg, c = 1 N/m (ω0 = 1 rad/s), no damper; g = 0.5 m/s² so S = 0.5 N and
    // x_free = 0.5 m; road u = 0.5 cos(x) at v = 2 m/s, so u(t) = 0.5 cos(2t).
    let (amp, w, g) = (0.5, 2.0, 0.5);
    let car = QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(1.0, 0.0),
    };
    let road = HarmonicRoad {
        amplitude: amp,
        wavelength: TAU,
        phase: 0.0,
    };
    let model = LumpedFlightModel::new(car, &road, w, g).unwrap();
    assert_eq!(model.free_length(), 0.5);
    let u = |t: f64| amp * (w * t).cos();
    let ud = |t: f64| -amp * w * (w * t).sin();
    // glued from rest on the road at t = 0 (y = u, ẏ = u̇ = 0):
    // y = (A − Y_p) cos t + Y_p cos 2t with Y_p = A/(1 − ω²)
    let yp = amp / (1.0 - w * w);
    let y = |t: f64| (amp - yp) * t.cos() + yp * (w * t).cos();
    let yd = |t: f64| -(amp - yp) * t.sin() - yp * w * (w * t).sin();
    let lift = first_root(|t| 0.5 - (y(t) - u(t)), 1e-9, 1e-3);
    let (y1, v1) = (y(lift), yd(lift));
    let fall = |t: f64| y1 + v1 * (t - lift) - 0.5 * g * (t - lift).powi(2);
    // just after lift-off the end is beyond its free length (x > x_free): landing is the
    // first return of y − u to x_free
    let land = first_root(|t| fall(t) - u(t) - 0.5, lift + 1e-6, 1e-3);
    assert!(land > lift + 0.1, "a real flight: {lift} → {land}");

    let opts = Options::default()
        .with_method(Method::Dop853)
        .with_tolerances(1e-13, 1e-15);
    let start = Start::new(0.0, Vector2::new(u(0.0), ud(0.0)));
    let sol = integrate(&model, start, land + 0.05, &opts, &mut ()).unwrap();
    let lifts: Vec<f64> = sol
        .events
        .iter()
        .filter(|e| !e.from.flight && e.to.flight)
        .map(|e| e.t)
        .collect();
    let lands: Vec<f64> = sol
        .events
        .iter()
        .filter(|e| e.from.flight && !e.to.flight)
        .map(|e| e.t)
        .collect();
    // event times: the dense output's accuracy (~1e-12 of the state, over rates ~1) and the
    // root bracket (1e-13 s): 1e-9 s leaves room
    assert!(
        (lifts[0] - lift).abs() < 1e-9,
        "lift-off {} vs {lift}",
        lifts[0]
    );
    assert!(
        (lands[0] - land).abs() < 1e-9,
        "landing {} vs {land}",
        lands[0]
    );
    let flight = lands[0] - lifts[0];
    assert!((flight - (land - lift)).abs() < 2e-9);
    // in flight the element carries its static load (the road nothing), and the lap's
    // momentum gives exactly that: −m Δẏ/Δt = m g over any window inside the flight
    let in_flight = AxleMode {
        suspension: WheelMode::SlipPositive,
        flight: true,
    };
    let mid = 0.5 * (lift + land);
    let state = Vector2::new(fall(mid), v1 - g * (mid - lift));
    assert_eq!(model.contact_force(&in_flight, mid, &state), 0.0);
    let a = model.rhs(&in_flight, mid, &state)[1];
    assert_eq!(-car.mass * a, car.mass * g);
}

fn two_mass(tyre_damping: f64) -> WheeledQuarterCar {
    WheeledQuarterCar {
        body: QuarterCar {
            mass: 400.0,
            suspension: Suspension {
                friction: 200.0,
                ..Suspension::linear(2.0e4, 1.5e3)
            },
        },
        wheel: Wheel {
            mass: 40.0,
            tyre: Tyre {
                stiffness: 2.0e5,
                damping: tyre_damping,
            },
        },
    }
}

#[test]
fn in_flight_the_two_mass_car_falls_with_the_whole_weight_and_loads_nothing() {
    let road = HarmonicRoad {
        amplitude: 0.05,
        wavelength: 2.0,
        phase: 0.3,
    };
    let car = two_mass(150.0);
    let model = WheeledQuarterModel::new(car, &road, 15.0, 9.81, ContactLaw::Unilateral).unwrap();
    let s = car.total_mass() * 9.81;
    for (k, mode) in [
        WheelMode::SlipPositive,
        WheelMode::SlipNegative,
        WheelMode::Stick,
    ]
    .into_iter()
    .enumerate()
    {
        let m = AxleMode {
            suspension: mode,
            flight: true,
        };
        let t = 0.01 * k as f64;
        let y = Vector4::new(0.01, 0.2 * k as f64 - 0.1, 0.03, -0.4);
        assert_eq!(model.contact_force(&m, t, &y), 0.0);
        let f = model.rhs(&m, t, &y);
        // total momentum: m_s ÿ_s + m_u ÿ_u = −S_w exactly (to the rounding of the sum)
        let p = car.body.mass * f[1] + car.wheel.mass * f[3];
        assert!(
            (p + s).abs() <= 4.0 * f64::EPSILON * s * 10.0,
            "{mode:?}: {p} vs {}",
            -s
        );
        if mode == WheelMode::Stick {
            // sticking: both masses accelerate together
            assert!((f[1] - f[3]).abs() <= 1e-12 * f[1].abs().max(1.0));
        }
    }
}

#[test]
fn a_damped_tyre_releases_at_zero_force_before_its_compression_vanishes() {
    let road = HarmonicRoad {
        amplitude: 0.06,
        wavelength: 2.0,
        phase: 0.0,
    };
    let car = two_mass(800.0);
    let model = WheeledQuarterModel::new(car, &road, 15.0, 9.81, ContactLaw::Unilateral).unwrap();
    let opts = Options::default()
        .with_method(Method::Dop853)
        .with_tolerances(1e-12, 1e-15);
    let start = Start::new(0.0, Vector4::new(0.06, 0.0, 0.06, 0.0));
    let sol = integrate(&model, start, 2.0, &opts, &mut ()).unwrap();
    let mut seen = 0;
    let s = car.total_mass() * 9.81;
    for e in sol.events.iter().filter(|e| !e.from.flight && e.to.flight) {
        // the state at the event from a restart there
        let at = integrate(&model, start, e.t, &opts, &mut ()).unwrap();
        let (delta, n) = model.tyre(e.t, &at.y);
        assert!(n.abs() < 1e-6 * s, "N at release {n}");
        assert!(
            delta > 0.0,
            "the damped tyre releases while still compressed: δ = {delta}"
        );
        seen += 1;
    }
    assert!(seen > 0, "no flight");
}
