//! The exact path of the wheeled quarter car against a reference with exact event handling: the
//! same model integrated by a fine fixed-step RK4 with bisection on every switching function, its
//! loads by quadrature of the tyre force (not from momentum).

use super::exact2_wheeled::{car, harmonic_spline};
use std::f64::consts::TAU;
use washboard_road::PeriodicCubicSpline;
use washboard_test_models::rk4_step;
use washboard_vehicle::exact2::{
    EventKind, ExactWheeledQuarterCar, RoadView, WheeledLap, WheeledState,
};
use washboard_vehicle::{ContactLaw, ContactMode, WheeledQuarterCar};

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

    /// `max(−δ, −N)` with the would-be contact force `N = c_t δ + d_t δ̇` (`≥ 0` in flight).
    fn flight_margin(&self, z: &Z, t: f64) -> f64 {
        let (u, ud) = self.road(t);
        let ty = self.car.wheel.tyre;
        let delta = self.s_load / ty.stiffness - (z[2] - u);
        let normal = ty.stiffness * delta - ty.damping * (z[3] - ud);
        (-delta).max(-normal)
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

    /// One RK4 step ([`rk4_step`]) in mode `m` from `z` at `t` by `h` [s].
    fn rk4(&self, z: &Z, t: f64, h: f64, m: RefMode) -> Z {
        rk4_step(|t, z| self.rhs(z, t, m), t, z, h)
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
                // in flight while the tyre is not both compressed (δ > 0) and pushing
                // (N = c_t δ + d_t δ̇ > 0): max(−δ, −N) ≥ 0
                g = g.min(self.flight_margin(z, t));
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
        if self.unilateral && m.flight && self.flight_margin(z, t) <= 0.0 {
            new.flight = false;
            return (new, EventKind::Landing);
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

/// Stick–slip without flight (heavy car on a small ripple), bilinear damping with flights,
/// Coulomb friction with both sticking and flights, and the same on a damped tyre: the exact periodic lap against the RK4
/// reference from the same start. Tolerances: the reference's RK4 at 64 steps per half knot
/// interval has a global error of about `(ω_hop h)⁴ T ω_hop/120 ≈ 1e-12` of the state, and its
/// bisection locates events to 1e-13 s; a release of the stick (a grazing zero of `R − |f|`,
/// whose rate vanishes) is located to the square root of the state error, ≈1e-9 s (measured
/// 1.6e-9): loads and end state to 1e-10 of S and of the lap scales, event times to 1e-8 s.
/// `c` with a damped tyre (`d_t = 0.1`): lift-off where `N = c_t δ + d_t δ̇` reaches zero with
/// the tyre still compressed, landing where both `δ` and `N` are positive again.
fn damped(mut c: WheeledQuarterCar) -> WheeledQuarterCar {
    c.wheel.tyre.damping = 0.1;
    c
}

#[test]
fn events_loads_and_flights_agree_with_an_rk4_reference_with_bisection() {
    for (name, c, amp, g, flights) in [
        ("stick", car(0.0, 0.05, 12.0, 0.15), 0.02, 9.81, false),
        ("bilinear flight", car(0.5, 0.0, 12.0, 0.15), 0.2, 0.2, true),
        ("coulomb flight", car(0.0, 0.1, 12.0, 0.15), 0.1, 0.2, true),
        (
            "damped tyre",
            damped(car(0.0, 0.1, 12.0, 0.15)),
            0.1,
            0.2,
            true,
        ),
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
        if name == "damped tyre" {
            // the damped tyre's lift-off (at N = 0) and landing events are among those matched
            assert!(r.exact.events.iter().any(|e| e.kind == EventKind::LiftOff));
        }
        if name != "bilinear flight" {
            assert!(st.sticks > 0, "{name}: no sticking");
        }
    }
}
