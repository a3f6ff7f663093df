//! The wheeled vehicles and the unilateral contact on the general path, checked against results
//! derived independently: the closed-form tyre-force frequency response, the linear cascade
//! `V^k`, the lumped limit of a stiff tyre on a light wheel, momentum (the mean total contact
//! force is the weight; zero in flight), bit-for-bit equality of the two contact laws without
//! lift-off, and the saturation of the cascade once the wheel hops.

use num_complex::Complex64;
use std::f64::consts::TAU;
use washboard_harmonic::linear::{LinearHalfCar, LinearQuarterCar};
use washboard_harmonic::linear_wheeled::{LinearWheeledHalfCar, LinearWheeledQuarterCar};
use washboard_integrator::{Method, Options};
use washboard_passage::{
    DriverChoice, Lap, LoadWindow, Passage, PassageConfig, Vehicle, WarmStart,
};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::SteadySettings;
use washboard_vehicle::{
    Axle, ContactLaw, HalfCar, QuarterCar, Suspension, Tyre, Wheel, WheeledHalfCar,
    WheeledQuarterCar,
};

/// Base wavelengths on the ring, samples per wavelength: 256 keep the spline's slope error
/// (≈1e-7 of the amplitude) below the tolerances used here.
const WAVELENGTHS: usize = 2;
const PER_WAVELENGTH: usize = 256;
const WAVELENGTH: f64 = 2.0;

fn config(contact: ContactLaw, speed: f64) -> PassageConfig {
    PassageConfig {
        speed,
        spacing: WAVELENGTH / PER_WAVELENGTH as f64,
        samples: WAVELENGTHS * PER_WAVELENGTH,
        window: LoadWindow::Cell,
        gravity: 9.81,
        contact,
        options: Options::default()
            .with_method(Method::Dop853)
            .with_tolerances(1e-11, 1e-14),
        steady: SteadySettings {
            tol: 1e-11,
            max_periods: 400,
            give_up_early: false,
        },
    }
}

fn k() -> f64 {
    TAU / WAVELENGTH
}

/// `A cos(k x)` sampled on the ring.
fn harmonic(c: &PassageConfig, amplitude: f64) -> Vec<f64> {
    (0..c.samples)
        .map(|i| amplitude * (k() * i as f64 * c.spacing).cos())
        .collect()
}

fn spline(c: &PassageConfig, u: &[f64]) -> PeriodicCubicSpline {
    PeriodicCubicSpline::new(u, c.spacing).unwrap()
}

/// A passenger-car corner (SI): body 400 kg on 20 kN/m and 1.5 kN s/m, wheel 40 kg on a
/// 200 kN/m tyre.
fn quarter(tyre_damping: f64) -> WheeledQuarterCar {
    WheeledQuarterCar {
        body: QuarterCar {
            mass: 400.0,
            suspension: Suspension::linear(2.0e4, 1.5e3),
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

fn half() -> WheeledHalfCar {
    let axle = |distance, c, d| Axle {
        distance,
        suspension: Suspension::linear(c, d),
    };
    let wheel = |mass, c_t| Wheel {
        mass,
        tyre: Tyre {
            stiffness: c_t,
            damping: 50.0,
        },
    };
    WheeledHalfCar {
        body: HalfCar {
            mass: 1200.0,
            inertia: 1800.0,
            front: axle(1.1, 3.5e4, 2.5e3),
            rear: axle(1.5, 3.0e4, 2.2e3),
        },
        front_wheel: wheel(45.0, 2.2e5),
        rear_wheel: wheel(40.0, 2.0e5),
    }
}

fn lap(vehicle: &Vehicle, c: PassageConfig, u: &[f64]) -> Lap {
    Passage::new(vehicle, c, DriverChoice::Auto)
        .unwrap()
        .steady_lap(&spline(&c, u), None)
        .unwrap()
}

/// The cell-mean factor `sinc(k Δx / 2)` of point contact.
fn cell_factor(c: &PassageConfig) -> f64 {
    let x = 0.5 * k() * c.spacing;
    x.sin() / x
}

/// Largest deviation of `loads` from `Re(G A e^{i k x_i}) f` relative to `|G| A`.
fn deviation_from_gain(c: &PassageConfig, loads: &[f64], g: Complex64, amplitude: f64) -> f64 {
    let f = cell_factor(c);
    loads
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let x = i as f64 * c.spacing;
            let expect = (g * Complex64::from_polar(amplitude, k() * x)).re * f;
            (l - expect).abs()
        })
        .fold(0.0, f64::max)
        / (g.norm() * amplitude)
}

#[test]
fn two_mass_quarter_car_tyre_force_follows_the_closed_form_response() {
    // Tyre damping on and off: the response is the closed form of `linear_wheeled`, the time
    // domain the event-aware integrator; they agree to the spline's and tolerances' level
    // (measured ~1e-8; 1e-6 leaves room for the 256-sample spline's slope error).
    for d_t in [0.0, 150.0] {
        let car = quarter(d_t);
        let c = config(ContactLaw::Unilateral, 15.0);
        let amplitude = 2e-3;
        let l = lap(
            &Vehicle::WheeledQuarterCar(car),
            c,
            &harmonic(&c, amplitude),
        );
        assert_eq!(l.contact[0].flights, 0);
        let g = LinearWheeledQuarterCar::new(&car)
            .unwrap()
            .passage_gain(c.speed, k())
            .unwrap();
        // an independent form of the same response: the total momentum, F_t = Ω² (m_s Y_s + m_u Y_u)
        let w = c.speed * k();
        let kk = Complex64::new(2.0e4, w * 1.5e3);
        let kt = Complex64::new(2.0e5, w * d_t);
        let (ms, mu) = (400.0, 40.0);
        // (K − m_s Ω²) Y_s = K Y_u and (K + K_t − m_u Ω²) Y_u − K Y_s = K_t U
        let ys_per_yu = kk / (kk - ms * w * w);
        let yu = kt / (kk + kt - mu * w * w - kk * ys_per_yu);
        let momentum_form = w * w * (ms * ys_per_yu * yu + mu * yu);
        assert!((momentum_form - g).norm() <= 1e-12 * g.norm());
        let dev = deviation_from_gain(&c, &l.loads, g, amplitude);
        assert!(dev < 1e-6, "d_t = {d_t}: deviation {dev:e}");
    }
}

#[test]
fn wheeled_half_car_tyre_forces_follow_the_closed_form_response() {
    let car = half();
    let c = config(ContactLaw::Unilateral, 12.0);
    let amplitude = 2e-3;
    let l = lap(&Vehicle::WheeledHalfCar(car), c, &harmonic(&c, amplitude));
    assert!(l.contact.iter().all(|w| w.flights == 0));
    let g = LinearWheeledHalfCar::new(&car)
        .unwrap()
        .passage_gain(c.speed, k())
        .unwrap();
    let dev = deviation_from_gain(&c, &l.loads, g, amplitude);
    assert!(dev < 1e-6, "deviation {dev:e}");
}

/// Base-harmonic phasor of ring samples (DFT bin `WAVELENGTHS`, amplitude `2|c|`).
fn base(u: &[f64]) -> Complex64 {
    let n = u.len();
    let mut s = Complex64::new(0.0, 0.0);
    for (i, v) in u.iter().enumerate() {
        s += Complex64::from_polar(*v, -TAU * (WAVELENGTHS * i) as f64 / n as f64);
    }
    2.0 * s / n as f64
}

/// Drives `passes` vehicles, each deforming the ring by `Δu = p·load`; the base phasor per pass
/// and the flights of each pass.
fn cascade(
    vehicle: &Vehicle,
    c: PassageConfig,
    u0: &[f64],
    p: f64,
    passes: usize,
) -> (Vec<Complex64>, Vec<usize>) {
    let passage = Passage::new(vehicle, c, DriverChoice::Auto).unwrap();
    let mut u = u0.to_vec();
    let mut warm: Option<WarmStart> = None;
    let mut phasors = vec![base(&u)];
    let mut flights = Vec::new();
    for k in 0..passes {
        let l = passage
            .steady_lap(&spline(&c, &u), warm.as_ref())
            .unwrap_or_else(|e| panic!("pass {k}, {:?}, A = {}: {e}", c.contact, base(&u).norm()));
        for (ui, f) in u.iter_mut().zip(&l.loads) {
            *ui += p * f;
        }
        phasors.push(base(&u));
        flights.push(l.contact.iter().map(|w| w.flights).sum());
        warm = Some(l.warm);
    }
    (phasors, flights)
}

#[test]
fn the_linear_two_mass_cascades_follow_v_to_the_k() {
    // Over 20 vehicles the base phasor is multiplied by 1 + p G f_cell per pass (the road the
    // wheel sees is the spline of the samples, exact for a harmonic to ~1e-9 at 256 samples).
    let amplitude = 1e-3;
    let cases: [(Vehicle, f64, Complex64); 2] = {
        let c = config(ContactLaw::Unilateral, 15.0);
        let q = quarter(0.0);
        let h = half();
        [
            (
                Vehicle::WheeledQuarterCar(q),
                2e-8,
                LinearWheeledQuarterCar::new(&q)
                    .unwrap()
                    .passage_gain(c.speed, k())
                    .unwrap(),
            ),
            (
                Vehicle::WheeledHalfCar(h),
                1e-8,
                LinearWheeledHalfCar::new(&h)
                    .unwrap()
                    .passage_gain(c.speed, k())
                    .unwrap(),
            ),
        ]
    };
    for (vehicle, p, g) in cases {
        let c = config(ContactLaw::Unilateral, 15.0);
        let (phasors, flights) = cascade(&vehicle, c, &harmonic(&c, amplitude), p, 20);
        assert!(flights.iter().all(|&f| f == 0));
        let factor = 1.0 + p * g * cell_factor(&c);
        for (j, ph) in phasors.iter().enumerate() {
            let expect = Complex64::new(amplitude, 0.0) * factor.powi(j as i32);
            let rel = (ph - expect).norm() / expect.norm();
            assert!(rel < 1e-6, "{vehicle:?} pass {j}: {rel:e}");
        }
        // not a trivial cascade: the base amplitude changes by more than the tolerance
        assert!((factor.norm().powi(20) - 1.0).abs() > 1e-3);
    }
}

#[test]
fn a_stiff_tyre_on_a_light_wheel_tends_to_the_lumped_car() {
    // The lumped car is the limit c_t → ∞, m_u → 0. Linear car: the closed form's expansion
    // gives the relative deviation of the tyre force from the lumped force as
    // ε ≈ |m_u Ω² / H_s + H_s / c_t| to first order (H_s the lumped response): it falls as m_u
    // and as 1/c_t. Measured against the exact path of the lumped car (an independent method)
    // at (c_t, m_u) and (10 c_t, m_u / 10): the deviation falls tenfold. A bilinear car
    // (nonlinear) converges as well.
    let linear = Suspension::linear(2.0e4, 1.5e3);
    let bilinear = Suspension {
        bilinear: 0.4,
        ..linear
    };
    let mut c = config(ContactLaw::Bilateral, 15.0);
    // the stiff tyre's hop mode (~2000–7000 rad/s) is resolved, not a stiffness failure: the
    // explicit method's stiffness test is off for this limit study
    c.options.stiffness_check = None;
    let u = harmonic(&c, 2e-3);
    let w = c.speed * k();
    let hs = LinearQuarterCar::new(&QuarterCar {
        mass: 400.0,
        suspension: linear,
    })
    .unwrap()
    .response(w)
    .unwrap();
    for suspension in [linear, bilinear] {
        let body = QuarterCar {
            mass: 400.0,
            suspension,
        };
        let lumped = lap(&Vehicle::QuarterCar(body), c, &u);
        let scale = lumped.loads.iter().map(|f| f.abs()).fold(0.0, f64::max);
        let mut errors = Vec::new();
        for (c_t, m_u) in [(2.0e6, 0.4), (2.0e7, 0.04)] {
            let car = WheeledQuarterCar {
                body,
                wheel: Wheel {
                    mass: m_u,
                    tyre: Tyre {
                        stiffness: c_t,
                        damping: 0.0,
                    },
                },
            };
            let l = lap(&Vehicle::WheeledQuarterCar(car), c, &u);
            let err = l
                .loads
                .iter()
                .zip(&lumped.loads)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / scale;
            let estimate = (m_u * w * w / hs + hs / c_t).norm();
            errors.push((err, estimate));
        }
        let ratio = errors[0].0 / errors[1].0;
        if suspension.is_linear() {
            for (err, estimate) in &errors {
                assert!((err / estimate - 1.0).abs() < 0.2, "{errors:?}");
            }
            assert!((8.0..12.0).contains(&ratio), "1/c_t scaling: ratio {ratio}");
        } else {
            assert!(ratio > 5.0, "no convergence: {errors:?}");
            assert!(errors[1].0 < 2.0 * errors[1].1, "{errors:?}");
        }
    }
}

#[test]
fn the_mean_total_contact_force_is_the_weight_and_zero_in_flight() {
    // A wheel that hops (large ripple at speed): over the periodic lap the mean dynamic tyre
    // force is zero, i.e. the mean total force is the weight (m_s + m_u) g (momentum over a
    // period: the car neither rises nor sinks); a load window inside a flight carries exactly
    // the static load as dynamic force (total zero).
    let car = quarter(100.0);
    let c = config(ContactLaw::Unilateral, 15.0);
    let l = lap(&Vehicle::WheeledQuarterCar(car), c, &harmonic(&c, 6e-2));
    let wheel = l.contact[0];
    assert!(
        wheel.flights >= 1 && wheel.contact_fraction < 1.0,
        "{wheel:?}"
    );
    let s = car.total_mass() * c.gravity;
    let mean = l.loads.iter().sum::<f64>() / l.loads.len() as f64;
    // round-off of N window means of size S: ~√N ε S; 1e-9 S bounds it with room
    assert!(
        mean.abs() < 1e-9 * s,
        "mean dynamic load {mean:e} of S = {s}"
    );
    assert!(
        l.loads.iter().all(|f| *f <= s * (1.0 + 1e-10)),
        "the road pulled"
    );
    let airborne = l
        .loads
        .iter()
        .filter(|f| (s - **f).abs() <= 1e-9 * s)
        .count();
    let cells_in_longest = (wheel.longest_flight * c.speed / c.spacing).floor() as usize;
    assert!(
        airborne + 2 >= cells_in_longest && cells_in_longest > 2,
        "{airborne} windows at zero load, the longest flight spans {cells_in_longest} cells"
    );
    assert!(l.stats.min_contact_force.abs() <= 1e-9 * s);
}

#[test]
fn a_wheeled_half_car_hops_with_the_momentum_balance_kept() {
    let car = half();
    let c = config(ContactLaw::Unilateral, 15.0);
    let l = lap(&Vehicle::WheeledHalfCar(car), c, &harmonic(&c, 6e-2));
    assert!(l.contact.iter().any(|w| w.flights >= 1), "{:?}", l.contact);
    let weight = (car.body.mass + car.front_wheel.mass + car.rear_wheel.mass) * c.gravity;
    let mean = l.loads.iter().sum::<f64>() / l.loads.len() as f64;
    assert!(mean.abs() < 1e-9 * weight, "{mean:e}");
}

#[test]
fn without_lift_off_unilateral_and_bilateral_agree_bit_for_bit() {
    let u = |c: &PassageConfig| harmonic(c, 2e-3);
    let vehicles = [
        Vehicle::WheeledQuarterCar(quarter(100.0)),
        Vehicle::WheeledHalfCar(half()),
        Vehicle::QuarterCar(QuarterCar {
            mass: 400.0,
            suspension: Suspension {
                friction: 300.0,
                ..Suspension::linear(2.0e4, 1.5e3)
            },
        }),
    ];
    for v in vehicles {
        let a = {
            let c = config(ContactLaw::Unilateral, 15.0);
            lap(&v, c, &u(&c))
        };
        let b = {
            let c = config(ContactLaw::Bilateral, 15.0);
            lap(&v, c, &u(&c))
        };
        assert!(a.contact.iter().all(|w| w.flights == 0));
        assert_eq!(a.loads, b.loads, "{v:?}");
        assert_eq!(a.stats, b.stats);
    }
}

#[test]
fn the_cascade_saturates_once_the_wheel_hops_where_the_glued_one_keeps_growing() {
    // A growing cascade (p > 0 with a base that grows per pass); once the ripple is deep enough
    // for the wheel to fly, the per-pass growth V_k = |A_{k+1}/A_k| falls to ≈ 1 under the
    // unilateral contact, while the glued car keeps the linear growth.
    let car = quarter(0.0);
    let c = config(ContactLaw::Unilateral, 15.0);
    let g = LinearWheeledQuarterCar::new(&car)
        .unwrap()
        .passage_gain(c.speed, k())
        .unwrap();
    // p such that p·Re(G) = 0.08: a linear growth of ~8–12 % per pass
    let p = 0.08 / g.re;
    let growth = (1.0 + p * g * cell_factor(&c)).norm();
    assert!(growth > 1.05, "growth {growth}");
    let u0 = harmonic(&c, 5e-3);
    let passes = 45;
    let (uni, flights) = cascade(&Vehicle::WheeledQuarterCar(car), c, &u0, p, passes);
    let cb = config(ContactLaw::Bilateral, 15.0);
    let (bi, _) = cascade(&Vehicle::WheeledQuarterCar(car), cb, &u0, p, passes);
    let first = flights
        .iter()
        .position(|&f| f > 0)
        .expect("the wheel never hops");
    assert!(
        first > 3,
        "flights from the start: not a growth-then-saturation case"
    );
    let v = |ph: &[Complex64], j: usize| ph[j + 1].norm() / ph[j].norm();
    // before flights: the linear growth on both
    assert!((v(&uni, 0) - growth).abs() < 1e-3 * growth);
    // the glued run keeps growing at the linear rate
    assert!((v(&bi, passes - 1) - growth).abs() < 1e-2 * growth);
    // the unilateral run once it flies: V oscillates about 1 (measured 0.94–1.06 with a period
    // of ~11 passes, the ripple trading depth for flight length); over the last 22 passes (two
    // swings) the mean growth per pass is 1 within 1 %, and no pass grows as the glued one
    let tail = 22;
    let mean = (uni[passes].norm() / uni[passes - tail].norm()).powf(1.0 / tail as f64);
    assert!(
        (mean - 1.0).abs() < 0.01,
        "mean V over the last {tail} passes {mean}"
    );
    let worst = (passes - tail..passes)
        .map(|j| v(&uni, j))
        .fold(0.0, f64::max);
    assert!(
        worst < 1.0 + 0.6 * (growth - 1.0),
        "V up to {worst}, growth {growth}"
    );
    // the wheel flies in every pass from the first flight on
    assert!(flights[first..].iter().all(|&f| f > 0));
}

#[test]
fn the_lumped_quarter_car_flies_under_unilateral_contact() {
    // The exact path's lap shows the pull; the lap is driven again with the flight mode: zero
    // total force in flight, mean total force the weight, flights counted.
    let car = QuarterCar {
        mass: 400.0,
        suspension: Suspension::linear(2.0e4, 1.5e3),
    };
    let c = config(ContactLaw::Unilateral, 15.0);
    let u = harmonic(&c, 6e-2);
    let glued = lap(
        &Vehicle::QuarterCar(car),
        config(ContactLaw::Bilateral, 15.0),
        &u,
    );
    assert!(glued.stats.min_contact_force < 0.0);
    let l = lap(&Vehicle::QuarterCar(car), c, &u);
    assert!(l.contact[0].flights >= 1, "{:?}", l.contact);
    let s = car.mass * c.gravity;
    assert!(l.stats.min_contact_force >= -1e-9 * s);
    let mean = l.loads.iter().sum::<f64>() / l.loads.len() as f64;
    assert!(mean.abs() < 1e-9 * s, "{mean:e}");
    assert!(matches!(l.warm, WarmStart::General { .. }));
    // the lumped half car keeps its glued driver (no flight mode): unchanged by the law
    let h = half().body;
    let a = lap(&Vehicle::HalfCar(h), c, &u);
    let b = lap(
        &Vehicle::HalfCar(h),
        config(ContactLaw::Bilateral, 15.0),
        &u,
    );
    assert_eq!(a.loads, b.loads);
    let _ = LinearHalfCar::new(&h).unwrap();
}

/// A mass or inertia so small that its inverse overflows makes the fastest mode infinitely
/// fast: the passage is refused as stiff before it integrates (it used to step for minutes), for
/// the lumped and the wheeled half car alike.
#[test]
fn an_inertia_whose_inverse_overflows_is_refused_as_stiff() {
    let c = config(ContactLaw::Unilateral, 15.0);
    let u = harmonic(&c, 1e-3);
    let mut wheeled = half();
    wheeled.body.inertia = 5e-324;
    let mut lumped = half().body;
    lumped.inertia = 5e-324;
    for vehicle in [Vehicle::WheeledHalfCar(wheeled), Vehicle::HalfCar(lumped)] {
        let e = Passage::new(&vehicle, c, DriverChoice::Auto)
            .and_then(|p| p.steady_lap(&spline(&c, &u), None))
            .unwrap_err();
        assert!(e.to_string().contains("stiff"), "{e}");
    }
}
