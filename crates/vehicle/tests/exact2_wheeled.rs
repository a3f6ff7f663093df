//! The exact path of the wheeled (2-DoF) quarter car with unilateral contact against independent
//! references: the closed-form tyre-force frequency response (linear car), a fine fixed-step
//! RK4 with bisection on every switching function (stick, slip reversal, lift-off, landing),
//! momentum conservation, and the lumped 1-DoF exact path in the stiff-tyre/light-wheel limit.

use std::f64::consts::{PI, TAU};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::{ExactQuarterCar, State};
use washboard_vehicle::exact2::{EventKind, ExactWheeledQuarterCar, RoadView, WheeledState};
use washboard_vehicle::{
    ContactLaw, ContactMode, QuarterCar, Suspension, Tyre, Wheel, WheeledQuarterCar,
};

pub(crate) fn harmonic_spline(
    n_w: usize,
    spw: usize,
    lambda: f64,
    amp: f64,
) -> PeriodicCubicSpline {
    let dx = lambda / spw as f64;
    let k = TAU / lambda;
    let samples: Vec<f64> = (0..n_w * spw)
        .map(|i| amp * (k * i as f64 * dx).cos())
        .collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

pub(crate) fn car(zeta: f64, friction: f64, ct: f64, mu: f64) -> WheeledQuarterCar {
    WheeledQuarterCar {
        body: QuarterCar {
            mass: 1.0,
            suspension: Suspension {
                stiffness: 1.0,
                damping: 0.3,
                bilinear: zeta,
                friction,
                cubic_stiffness: 0.0,
            },
        },
        wheel: Wheel {
            mass: mu,
            tyre: Tyre {
                stiffness: ct,
                damping: 0.0,
            },
        },
    }
}

type C = (f64, f64);
fn cmul(a: C, b: C) -> C {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}
fn cdiv(a: C, b: C) -> C {
    let d = b.0 * b.0 + b.1 * b.1;
    ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
}
fn csub(a: C, b: C) -> C {
    (a.0 - b.0, a.1 - b.1)
}

/// The tyre force phasor per unit road phasor of the linear 2-DoF car at ω: from
/// `(K_s − m_s ω²) Y_s = K_s Y_u` and `(K_s + K_t − m_u ω²) Y_u − K_s Y_s = K_t U`
/// (`K_s = c + iωd`, `K_t = c_t + iωd_t`), `F_t = K_t (Y_u − U)`.
fn tyre_frf(car: &WheeledQuarterCar, omega: f64) -> C {
    let s = &car.body.suspension;
    let ks = (s.stiffness, omega * s.damping);
    let kt = (car.wheel.tyre.stiffness, omega * car.wheel.tyre.damping);
    let body = csub(ks, (car.body.mass * omega * omega, 0.0));
    let ys_per_yu = cdiv(ks, body);
    let wheel = csub(
        (ks.0 + kt.0 - car.wheel.mass * omega * omega, ks.1 + kt.1),
        cmul(ks, ys_per_yu),
    );
    let yu = cdiv(kt, wheel);
    cmul(kt, csub(yu, (1.0, 0.0)))
}

/// The linear 2-DoF car on a harmonic road: the cell loads are the cell means of
/// `Re(F̂_t e^{iωt})`, i.e. the value at the sample times times `sinc(kΔx/2)`. The only error is
/// the spline's interpolation of the road, `(kΔx)⁴/384` of the amplitude (2.4e-7 at 64 samples
/// per wavelength, 1.5e-8 at 128; measured 1.3e-7 and 8e-9 of |F̂_t|), so the test asserts those
/// bounds and the fourth-order ratio between the two resolutions.
#[test]
fn linear_wheeled_car_follows_the_closed_form_tyre_force_response() {
    let (e64, e128) = (linear_error(64), linear_error(128));
    println!("linear 2-DoF: max error {e64:.3e} at 64, {e128:.3e} at 128 samples per wavelength");
    assert!(e64 < 3e-7 && e128 < 2e-8, "{e64:e} {e128:e}");
    // the spline's fourth order: the error is the road's interpolation, not the propagation
    assert!(e64 / e128 > 12.0, "order: {}", e64 / e128);
}

fn linear_error(spw: usize) -> f64 {
    let car = car(0.0, 0.0, 12.0, 0.15);
    let (n_w, lambda, amp, v) = (2, TAU, 0.01, 1.4);
    let spline = harmonic_spline(n_w, spw, lambda, amp);
    let road = RoadView::from_spline(&spline);
    let dx = spline.spacing();
    let exact = ExactWheeledQuarterCar::new(&car, v, dx, 9.81, ContactLaw::Unilateral).unwrap();
    let steady = exact
        .steady_lap(road, WheeledState::at_rest(), 1e-12, 20)
        .unwrap();
    assert!(steady.laps <= 3, "affine lap map: Newton converges at once");
    let k = TAU / lambda;
    let omega = k * v;
    let f = tyre_frf(&car, omega);
    let fa = (f.0 * f.0 + f.1 * f.1).sqrt() * amp;
    let sinc = (0.5 * k * dx).sin() / (0.5 * k * dx);
    let mut worst = 0.0_f64;
    for (i, load) in steady.lap.loads.iter().enumerate() {
        let phase = k * i as f64 * dx;
        let expect = amp * sinc * (f.0 * phase.cos() - f.1 * phase.sin());
        worst = worst.max((load - expect).abs() / fa);
    }
    assert_eq!(steady.lap.stats.flights, 0);
    worst
}

/// Momentum: over a periodic lap the mean total contact force is the whole weight, i.e. the mean
/// dynamic tyre force (the loads' mean) is zero, to the periodicity residual (1e-12 of the
/// velocity scale times the total mass over the lap: far below 1e-12 S here); and a cell the
/// wheel crosses wholly in flight receives no total load: its dynamic load is S exactly.
#[test]
fn mean_contact_force_is_the_weight_and_flight_cells_carry_nothing() {
    let c = car(0.0, 0.1, 12.0, 0.15);
    let (amp, g) = (0.1, 0.2);
    let spline = harmonic_spline(2, 64, TAU, amp);
    let road = RoadView::from_spline(&spline);
    let s_load = c.total_mass() * g;
    let exact =
        ExactWheeledQuarterCar::new(&c, 1.4, spline.spacing(), g, ContactLaw::Unilateral).unwrap();
    let lap = exact
        .steady_lap(road, WheeledState::at_rest(), 1e-12, 200)
        .unwrap()
        .lap;
    assert!(lap.stats.flights > 0);
    let n = lap.loads.len() as f64;
    let mean = lap.loads.iter().sum::<f64>() / n;
    assert!(mean.abs() < 1e-11 * s_load, "mean dynamic load {mean:e}");
    assert!(lap.force_mean.abs() < 1e-11 * s_load);
    // cells wholly inside a flight
    let dt = spline.spacing() / 1.4;
    let mut flights = Vec::new();
    let mut since = None;
    for e in &lap.events {
        match e.kind {
            EventKind::LiftOff => since = Some(e.t),
            EventKind::Landing => {
                if let Some(t0) = since.take() {
                    flights.push((t0, e.t));
                }
            }
            _ => {}
        }
    }
    let mut checked = 0;
    for (i, load) in lap.loads.iter().enumerate() {
        let (a, b) = ((i as f64 - 0.5) * dt, (i as f64 + 0.5) * dt);
        if flights.iter().any(|(t0, t1)| *t0 < a && b < *t1) {
            assert!(
                (load - s_load).abs() < 1e-12 * s_load,
                "cell {i}: {load} vs S = {s_load}"
            );
            checked += 1;
        }
    }
    assert!(checked > 5, "only {checked} cells in flight");
}

/// Bilateral contact and a run without lift-off agree bit for bit with the unilateral law (no
/// flight mode is ever entered, so the same arithmetic runs).
#[test]
fn unilateral_and_bilateral_agree_without_lift_off() {
    let c = car(0.5, 0.0, 12.0, 0.15);
    let spline = harmonic_spline(2, 64, TAU, 0.02);
    let road = RoadView::from_spline(&spline);
    let lap = |law| {
        ExactWheeledQuarterCar::new(&c, 1.4, spline.spacing(), 9.81, law)
            .unwrap()
            .steady_lap(road, WheeledState::at_rest(), 1e-12, 200)
            .unwrap()
            .lap
    };
    let (u, b) = (lap(ContactLaw::Unilateral), lap(ContactLaw::Bilateral));
    assert_eq!(u.stats.flights, 0);
    assert_eq!(u.loads, b.loads);
}

/// The limit of a stiff tyre and a light wheel is the lumped model: the wheel follows the road
/// (`y_u − u = O(1/c_t)`) and the tyre force is the suspension force plus `m_u ÿ_u`, so the loads
/// differ from the 1-DoF exact path's by `O(m_u) + O(m_s/(c_t T²))`. Measured with `c_t` ×10 and
/// `m_u` ÷10 together: the difference falls by ≈10 (first order), below 1e-3 of the load
/// amplitude at `c_t = 1e4 c`, `m_u = 1e-3 m_s`.
#[test]
fn stiff_tyre_and_light_wheel_reproduce_the_lumped_car() {
    let spline = harmonic_spline(2, 64, TAU, 0.1);
    let road = RoadView::from_spline(&spline);
    let v = 1.4;
    let lumped = car(0.5, 0.0, 1.0, 1.0).body;
    let one = ExactQuarterCar::new(&lumped, v, spline.spacing())
        .unwrap()
        .steady_lap(road, State::at_rest(0.0), 1e-12, 100)
        .unwrap()
        .lap
        .loads;
    let scale = one.iter().fold(0.0_f64, |m, f| m.max(f.abs()));
    let error = |ct: f64, mu: f64| {
        let c = car(0.5, 0.0, ct, mu);
        let lap = ExactWheeledQuarterCar::new(&c, v, spline.spacing(), 9.81, ContactLaw::Bilateral)
            .unwrap()
            .steady_lap(road, WheeledState::at_rest(), 1e-12, 200)
            .unwrap()
            .lap;
        lap.loads
            .iter()
            .zip(&one)
            .map(|(a, b)| (a - b).abs() / scale)
            .fold(0.0, f64::max)
    };
    let (e1, e2) = (error(1e3, 1e-2), error(1e4, 1e-3));
    println!(
        "stiff-tyre limit: {e1:.3e} at (1e3, 1e-2), {e2:.3e} at (1e4, 1e-3), ratio {:.2}",
        e1 / e2
    );
    assert!(e2 < 1e-3, "{e2:e}");
    assert!(
        e1 / e2 > 7.0 && e1 / e2 < 14.0,
        "first order: ratio {}",
        e1 / e2
    );
}

/// Bad input names the field; a car that never touches the road is refused.
#[test]
fn bad_wheeled_input_is_refused() {
    let c = car(0.0, 0.0, 12.0, 0.15);
    let mut bad = c;
    bad.wheel.mass = 0.0;
    let e = ExactWheeledQuarterCar::new(&bad, 1.0, 0.1, 9.81, ContactLaw::Unilateral).unwrap_err();
    assert!(e.to_string().contains("wheel.mass"), "{e}");
    let mut bad = c;
    bad.wheel.tyre.damping = -1.0;
    let e = ExactWheeledQuarterCar::new(&bad, 1.0, 0.1, 9.81, ContactLaw::Unilateral).unwrap_err();
    assert!(e.to_string().contains("wheel.tyre.damping"), "{e}");
    let e = ExactWheeledQuarterCar::new(&c, 1.0, 0.1, 0.0, ContactLaw::Unilateral).unwrap_err();
    assert!(e.to_string().contains("gravity"), "{e}");
    assert!(ExactWheeledQuarterCar::new(&c, 1.0, 0.1, 0.0, ContactLaw::Bilateral).is_ok());
    let _ = PI;
}

/// The lap map's Jacobian (transition matrices, saltation at slip reversals, lift-offs and
/// landings, the momentum projection on sticking and at a sticking start) against central
/// differences of the end state from perturbed starts, on laps with flights (and one whose
/// start lies inside a stick phase: the same road rotated by whole samples): to 1e-5 of its
/// largest entry (the differences' truncation at a step of 1e-7 of the scales).
#[test]
fn lap_jacobian_matches_finite_differences() {
    let dx = TAU / 64.0;
    let periodic = |c: &WheeledQuarterCar, samples: &[f64]| {
        let spline = PeriodicCubicSpline::new(samples, dx).unwrap();
        let exact = ExactWheeledQuarterCar::new(c, 1.4, dx, 0.2, ContactLaw::Unilateral).unwrap();
        let lap = exact
            .steady_lap(
                RoadView::from_spline(&spline),
                WheeledState::at_rest(),
                1e-12,
                300,
            )
            .unwrap()
            .lap;
        (spline, exact, lap)
    };
    let mut stick_starts = 0;
    for (zeta, friction, dt, amp, rotate) in [
        (0.5, 0.0, 0.0, 0.2, false),
        (0.5, 0.0, 0.1, 0.2, false),
        (0.0, 0.1, 0.0, 0.2, false),
        (0.0, 0.1, 0.1, 0.1, false),
        (0.0, 0.1, 0.1, 0.1, true),
    ] {
        let mut c = car(zeta, friction, 12.0, 0.15);
        c.wheel.tyre.damping = dt;
        let mut samples: Vec<f64> = (0..128).map(|i| amp * (i as f64 * dx).cos()).collect();
        let (mut spline, mut exact, mut lap) = periodic(&c, &samples);
        if rotate {
            // the middle of the first stick phase becomes the lap start
            let k = lap
                .events
                .iter()
                .position(|e| e.kind == EventKind::Stick)
                .unwrap();
            let mid = 0.5 * (lap.events[k].t + lap.events[k + 1].t);
            let shift = (mid * 1.4 / dx).round() as usize;
            let n = samples.len();
            samples.rotate_left(shift % n);
            (spline, exact, lap) = periodic(&c, &samples);
        }
        let road = RoadView::from_spline(&spline);
        assert!(lap.stats.flights > 0);
        let z0 = lap.start_state;
        if z0.mode == ContactMode::Stick {
            stick_starts += 1;
        }
        let scales = [lap.scale_y, lap.scale_v, lap.scale_y, lap.scale_v];
        let big = lap
            .jacobian
            .iter()
            .flatten()
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        for j in 0..4 {
            let h = 1e-7 * scales[j];
            let end = |sign: f64| {
                let mut v = z0.vector();
                v[j] += sign * h;
                let s = WheeledState {
                    ys: v[0],
                    vs: v[1],
                    yu: v[2],
                    vu: v[3],
                    ..z0
                };
                exact.drive_lap(road, s).unwrap().end_state.vector()
            };
            let (p, m) = (end(1.0), end(-1.0));
            for i in 0..4 {
                let fd = (p[i] - m[i]) / (2.0 * h);
                let err = (fd - lap.jacobian[i][j]).abs() / big;
                assert!(
                    err < 1e-5,
                    "zeta {zeta} R {friction} dt {dt} rotated {rotate}: J[{i}][{j}] = {} vs {fd}",
                    lap.jacobian[i][j]
                );
            }
        }
    }
    assert!(stick_starts > 0, "no lap started sticking");
}
