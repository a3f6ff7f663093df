//! The exact path of the wheeled (2-DoF) quarter car with unilateral contact against independent
//! references: the closed-form tyre-force frequency response (linear car), a fine fixed-step
//! RK4 with bisection on every switching function (stick, slip reversal, lift-off, landing),
//! momentum conservation, and the lumped 1-DoF exact path in the stiff-tyre/light-wheel limit.

use std::f64::consts::{PI, TAU};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::exact::{ExactQuarterCar, State};
use washboard_vehicle::exact2::{
    EventKind, ExactWheeledQuarterCar, RoadView, WheeledLap, WheeledState,
};
use washboard_vehicle::{
    ContactLaw, ContactMode, QuarterCar, Suspension, Tyre, Wheel, WheeledQuarterCar,
};

fn harmonic_spline(n_w: usize, spw: usize, lambda: f64, amp: f64) -> PeriodicCubicSpline {
    let dx = lambda / spw as f64;
    let k = TAU / lambda;
    let samples: Vec<f64> = (0..n_w * spw)
        .map(|i| amp * (k * i as f64 * dx).cos())
        .collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

fn car(zeta: f64, friction: f64, ct: f64, mu: f64) -> WheeledQuarterCar {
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

/// The reference: the same model integrated by classical RK4 on a fixed grid aligned with the
/// half knot intervals (`per_half` steps each, so the road is one cubic within a step), with
/// bisection on every switching function of the current mode after each step (to 1e-13 s),
/// and the tyre force's time integral `∫F_t dt` as a fifth state (the loads by quadrature, not
/// from momentum). Modes: suspension `s = ±1` (slip) or 0 (stick), and flight.
struct Reference<'a> {
    car: WheeledQuarterCar,
    spline: &'a PeriodicCubicSpline,
    v: f64,
    s_load: f64,
    unilateral: bool,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct RefMode {
    s: i32,
    flight: bool,
}

type Z = [f64; 5];

impl Reference<'_> {
    fn road(&self, t: f64) -> (f64, f64) {
        let (u, du) = self.spline.elevation_and_slope(self.v * t);
        (u, self.v * du)
    }

    fn tyre_force(&self, z: &Z, t: f64, m: RefMode) -> f64 {
        if m.flight {
            return self.s_load;
        }
        let (u, ud) = self.road(t);
        let ty = self.car.wheel.tyre;
        ty.stiffness * (z[2] - u) + ty.damping * (z[3] - ud)
    }

    fn holding(&self, z: &Z, t: f64, m: RefMode) -> f64 {
        let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
        ms * self.tyre_force(z, t, m) / (ms + mu)
            - self.car.body.suspension.stiffness * (z[0] - z[2])
    }

    fn rhs(&self, z: &Z, t: f64, m: RefMode) -> Z {
        let sp = &self.car.body.suspension;
        let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
        let ft = self.tyre_force(z, t, m);
        let (a_s, a_u) = if m.s == 0 {
            let a = -ft / (ms + mu);
            (a, a)
        } else {
            let s = m.s as f64;
            let f = sp.stiffness * (z[0] - z[2])
                + sp.damping * (1.0 + s * sp.bilinear) * (z[1] - z[3])
                + s * sp.friction;
            (-f / ms, (f - ft) / mu)
        };
        [z[1], a_s, z[3], a_u, ft]
    }

    fn rk4(&self, z: &Z, t: f64, h: f64, m: RefMode) -> Z {
        let add = |a: &Z, b: &Z, k: f64| -> Z { std::array::from_fn(|i| a[i] + k * b[i]) };
        let k1 = self.rhs(z, t, m);
        let k2 = self.rhs(&add(z, &k1, 0.5 * h), t + 0.5 * h, m);
        let k3 = self.rhs(&add(z, &k2, 0.5 * h), t + 0.5 * h, m);
        let k4 = self.rhs(&add(z, &k3, h), t + h, m);
        std::array::from_fn(|i| z[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    /// The switching functions of mode `m` (all ≥ 0 inside it).
    fn switching(&self, z: &Z, t: f64, m: RefMode) -> f64 {
        let mut g = f64::INFINITY;
        let sp = &self.car.body.suspension;
        if m.s != 0 && (sp.bilinear != 0.0 || sp.friction != 0.0) {
            g = g.min(m.s as f64 * (z[1] - z[3]));
        }
        if m.s == 0 {
            g = g.min(sp.friction - self.holding(z, t, m).abs());
        }
        if self.unilateral {
            if m.flight {
                let (u, _) = self.road(t);
                g = g.min(z[2] - u - self.s_load / self.car.wheel.tyre.stiffness);
            } else {
                g = g.min(self.s_load - self.tyre_force(z, t, m));
            }
        }
        g
    }

    /// The new mode at a zero of the switching function of `m` (the same rules as the model).
    fn switch(&self, z: &mut Z, t: f64, m: RefMode) -> (RefMode, EventKind) {
        let sp = &self.car.body.suspension;
        let (ms, mu) = (self.car.body.mass, self.car.wheel.mass);
        let w = z[1] - z[3];
        let mut new = m;
        if self.unilateral && !m.flight && self.s_load - self.tyre_force(z, t, m) <= 0.0 {
            new.flight = true;
            return (new, EventKind::LiftOff);
        }
        if self.unilateral && m.flight {
            let (u, _) = self.road(t);
            if z[2] - u - self.s_load / self.car.wheel.tyre.stiffness <= 0.0 {
                new.flight = false;
                return (new, EventKind::Landing);
            }
        }
        let f = self.holding(z, t, m);
        if m.s != 0 && m.s as f64 * w <= 0.0 && f.abs() <= sp.friction {
            let vm = (ms * z[1] + mu * z[3]) / (ms + mu);
            z[1] = vm;
            z[3] = vm;
            new.s = 0;
            return (new, EventKind::Stick);
        }
        new.s = if f > 0.0 { 1 } else { -1 };
        (new, EventKind::Slip)
    }

    /// One lap from `z0` in mode `m0`: end state, cell loads, events `(t, kind)`.
    fn lap(
        &self,
        z0: [f64; 4],
        m0: RefMode,
        per_half: usize,
    ) -> ([f64; 4], Vec<f64>, Vec<(f64, EventKind)>) {
        let n = self.spline.len();
        let dx = self.spline.spacing();
        let h_half = 0.5 * dx / self.v;
        let mut z: Z = [z0[0], z0[1], z0[2], z0[3], 0.0];
        let mut m = m0;
        let mut events = Vec::new();
        let mut integral = vec![0.0; 2 * n + 1];
        for hs in 0..2 * n {
            let t_end = (hs + 1) as f64 * h_half;
            let mut t = hs as f64 * h_half;
            for k in 0..per_half {
                let tk = hs as f64 * h_half + (k + 1) as f64 * h_half / per_half as f64;
                let tk = if k + 1 == per_half { t_end } else { tk };
                let mut guard = 0;
                while t < tk {
                    guard += 1;
                    assert!(guard < 100, "reference: Zeno");
                    let h = tk - t;
                    let zn = self.rk4(&z, t, h, m);
                    if self.switching(&zn, t + h, m) >= 0.0 {
                        z = zn;
                        t = tk;
                        continue;
                    }
                    let (mut lo, mut hi) = (0.0, h);
                    while hi - lo > 1e-13 {
                        let mid = 0.5 * (lo + hi);
                        if self.switching(&self.rk4(&z, t, mid, m), t + mid, m) >= 0.0 {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    z = self.rk4(&z, t, hi, m);
                    t += hi;
                    let (new, kind) = self.switch(&mut z, t, m);
                    events.push((t, kind));
                    m = new;
                }
            }
            integral[hs + 1] = z[4];
        }
        let dt = dx / self.v;
        let total = integral[2 * n];
        let loads = (0..n)
            .map(|i| {
                let (a, b) = if i == 0 {
                    (integral[2 * n - 1] - total, integral[1])
                } else {
                    (integral[2 * i - 1], integral[2 * i + 1])
                };
                (b - a) / dt
            })
            .collect();
        ([z[0], z[1], z[2], z[3]], loads, events)
    }
}

/// What the exact periodic lap and the reference lap from its start state differ by.
struct Comparison {
    exact: WheeledLap,
    /// Largest load difference relative to the static load S.
    load_error: f64,
    /// Largest end-state difference relative to the lap's scales.
    state_error: f64,
    /// Largest event-time difference [s] (events matched in order; their kinds must agree).
    time_error: f64,
    /// Longest flight of the reference [s].
    ref_longest_flight: f64,
}

fn compare(car: &WheeledQuarterCar, amp: f64, gravity: f64, law: ContactLaw) -> Comparison {
    let (n_w, spw, lambda, v) = (2, 64, TAU, 1.4);
    let spline = harmonic_spline(n_w, spw, lambda, amp);
    let road = RoadView::from_spline(&spline);
    let exact = ExactWheeledQuarterCar::new(car, v, spline.spacing(), gravity, law).unwrap();
    let steady = exact
        .steady_lap(road, WheeledState::at_rest(), 1e-12, 200)
        .unwrap();
    let lap = steady.lap;
    let st = lap.start_state;
    let reference = Reference {
        car: *car,
        spline: &spline,
        v,
        s_load: car.total_mass() * gravity,
        unilateral: law == ContactLaw::Unilateral,
    };
    let m0 = RefMode {
        s: match st.mode {
            ContactMode::SlipPositive => 1,
            ContactMode::SlipNegative => -1,
            ContactMode::Stick => 0,
        },
        flight: st.flight,
    };
    let (end, loads, events) = reference.lap(st.vector(), m0, 64);
    let s_load = car.total_mass() * gravity;
    let load_error = lap
        .loads
        .iter()
        .zip(&loads)
        .map(|(a, b)| (a - b).abs() / s_load)
        .fold(0.0, f64::max);
    let a = st.vector();
    let state_error = (0..4)
        .map(|i| (end[i] - a[i]).abs() / if i % 2 == 0 { lap.scale_y } else { lap.scale_v })
        .fold(0.0, f64::max);
    assert_eq!(
        lap.events.len(),
        events.len(),
        "event counts: exact {:?}\nreference {:?}",
        lap.events,
        events
    );
    let mut time_error = 0.0_f64;
    for (e, (t, kind)) in lap.events.iter().zip(&events) {
        assert_eq!(e.kind, *kind, "event kinds at t = {t}");
        time_error = time_error.max((e.t - t).abs());
    }
    let mut ref_longest_flight = 0.0_f64;
    let mut since = None;
    for (t, kind) in &events {
        match kind {
            EventKind::LiftOff => since = Some(*t),
            EventKind::Landing => {
                if let Some(t0) = since.take() {
                    ref_longest_flight = ref_longest_flight.max(t - t0);
                }
            }
            _ => {}
        }
    }
    Comparison {
        exact: lap,
        load_error,
        state_error,
        time_error,
        ref_longest_flight,
    }
}

/// Stick–slip without flight (heavy car on a small ripple), bilinear damping with flights, and
/// Coulomb friction with both sticking and flights: the exact periodic lap against the RK4
/// reference from the same start. Tolerances: the reference's RK4 at 64 steps per half knot
/// interval has a global error of about `(ω_hop h)⁴ T ω_hop/120 ≈ 1e-12` of the state, and its
/// bisection locates events to 1e-13 s; a release of the stick (a grazing zero of `R − |f|`,
/// whose rate vanishes) is located to the square root of the state error, ≈1e-9 s (measured
/// 1.6e-9): loads and end state to 1e-10 of S and of the lap scales, event times to 1e-8 s.
#[test]
fn events_loads_and_flights_agree_with_an_rk4_reference_with_bisection() {
    for (name, c, amp, g, flights) in [
        ("stick", car(0.0, 0.05, 12.0, 0.15), 0.02, 9.81, false),
        ("bilinear flight", car(0.5, 0.0, 12.0, 0.15), 0.2, 0.2, true),
        ("coulomb flight", car(0.0, 0.1, 12.0, 0.15), 0.1, 0.2, true),
    ] {
        let r = compare(&c, amp, g, ContactLaw::Unilateral);
        let st = &r.exact.stats;
        println!(
            "{name}: load {:.2e} state {:.2e} time {:.2e} flights {} sticks {} events {} longest {} (reference {}) contact {:.4} refined {}",
            r.load_error,
            r.state_error,
            r.time_error,
            st.flights,
            st.sticks,
            r.exact.events.len(),
            st.longest_flight,
            r.ref_longest_flight,
            st.contact_time / r.exact.duration,
            st.refined,
        );
        assert!(r.load_error < 1e-10, "{name}: loads {:e}", r.load_error);
        assert!(
            r.state_error < 1e-10,
            "{name}: end state {:e}",
            r.state_error
        );
        assert!(
            r.time_error < 1e-8,
            "{name}: event times {:e}",
            r.time_error
        );
        assert_eq!(st.flights > 0, flights, "{name}: flights {}", st.flights);
        if flights {
            assert!((st.longest_flight - r.ref_longest_flight).abs() < 1e-8);
            // the flight time from the event log equals the lap minus the contact time
            let mut flying = 0.0;
            let mut since = None;
            for e in &r.exact.events {
                match e.kind {
                    EventKind::LiftOff => since = Some(e.t),
                    EventKind::Landing => flying += e.t - since.take().unwrap_or(0.0),
                    _ => {}
                }
            }
            if let Some(t0) = since {
                flying += r.exact.duration - t0;
            }
            let contact = r.exact.duration - flying;
            assert!((st.contact_time - contact).abs() < 1e-12 * r.exact.duration);
        } else {
            assert_eq!(st.contact_time, r.exact.duration);
        }
        if name != "bilinear flight" {
            assert!(st.sticks > 0, "{name}: no sticking");
        }
    }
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
