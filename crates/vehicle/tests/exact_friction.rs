//! The exact path with Coulomb friction and the bilinear damper, against independent references.
//!
//! - Den Hartog (1931): in relative coordinates `x = y − u` the car on the road `u = û cos(ωt)` is
//!   the forced oscillator `m ẍ + d ẋ + c x + R sgn(ẋ) = m ω² û cos(ωt)`; its non-stop steady
//!   state is half-wave symmetric, `x(t + T/2) = −x(t)`, and on a half period with `ẋ > 0`
//!   it is the linear solution with the constant force `−R`. The three conditions
//!   `ẋ(t₀) = 0`, `ẋ(t₀ + T/2) = 0`, `x(t₀ + T/2) = −x(t₀)` fix the two free constants and
//!   the phase `t₀` (the closed form of `washboard-test-models`, no code of this crate).
//! - A stick–slip case against a fixed-step RK4 with explicit stick logic written here.
//! - The bilinear damper lowers the mean deflection: over a periodic lap the mean force is zero
//!   and the mean of `w` is zero, so `c·mean(x) = −dζ·mean|w| < 0` (the paper's `a0 < 0`).

use std::f64::consts::TAU;
use washboard_road::{PeriodicCubicSpline, RoadProfile};
use washboard_test_models::{DenHartog, DenHartogProblem};
use washboard_vehicle::exact::{ExactQuarterCar, RoadView, State};
use washboard_vehicle::{QuarterCar, Suspension};

fn harmonic_spline(n_w: usize, spw: usize, lambda: f64, amp: f64) -> PeriodicCubicSpline {
    let dx = lambda / spw as f64;
    let k = TAU / lambda;
    let samples: Vec<f64> = (0..n_w * spw)
        .map(|i| amp * (k * i as f64 * dx).cos())
        .collect();
    PeriodicCubicSpline::new(&samples, dx).unwrap()
}

fn car(m: f64, c: f64, d: f64, zeta: f64, r: f64) -> QuarterCar {
    QuarterCar {
        mass: m,
        suspension: Suspension {
            stiffness: c,
            damping: d,
            bilinear: zeta,
            friction: r,
            cubic_stiffness: 0.0,
        },
    }
}

#[test]
fn coulomb_steady_state_matches_den_hartog() {
    // fig8-like car: m = 1, c = 1, d = 0.2, R = 0.2, ζ = 0, v = 1.5 on û cos(x).
    let (m, c, d, r, v, amp) = (1.0, 1.0, 0.2, 0.2, 1.5, 1.0);
    let spline = harmonic_spline(2, 512, TAU, amp);
    let dx = spline.spacing();
    let exact = ExactQuarterCar::new(&car(m, c, d, 0.0, r), v, dx).unwrap();
    let road = RoadView::from_spline(&spline);
    let s = exact
        .steady_lap(road, State::at_rest(0.0), 1e-12, 100)
        .unwrap();
    let om = v; // k = 1
    let dh = DenHartog::solve(DenHartogProblem {
        m,
        c,
        d,
        r,
        f0: m * om * om * amp,
        omega: om,
    })
    .expect("a non-stop motion");
    let at = |t: f64| -> (f64, f64) { dh.state(t).into() };
    let dt = dx / v;
    let ydot = |t: f64| at(t).1 - amp * om * (om * t).sin();
    let fmax = s.lap.loads.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let mut err = 0.0_f64;
    for (i, &load) in s.lap.loads.iter().enumerate() {
        let t = i as f64 * dt;
        let expected = -m * (ydot(t + 0.5 * dt) - ydot(t - 0.5 * dt)) / dt;
        err = err.max((load - expected).abs() / fmax);
    }
    eprintln!(
        "Den Hartog: load error {err:e}, laps {}, residual {:e}, stats {:?}",
        s.laps, s.residual, s.lap.stats
    );
    // Spline slope error at 512 samples per wavelength ≈ 1.5e-8 of ûk (O(Δx³) from the road
    // crate's 1.2e-7 at 256); loads inherit it through c·x + d·w: 1e-7 leaves a factor ~6.
    assert!(err < 1e-7, "error {err:e}");
    // Non-stop motion: two reversals per road period (2 periods on the ring), never stuck.
    assert_eq!(s.lap.stats.sticks, 0);
    assert_eq!(s.lap.stats.events, 4);
    // The lap start state matches too (relative to the amplitudes of x and ẋ).
    let (x0, xd0) = at(0.0);
    let xs = s.lap.start_state.y - amp;
    let ws = s.lap.start_state.ydot; // u̇(0) = 0
    assert!((xs - x0).abs() < 1e-7 * dh.amplitude, "x {xs} vs {x0}");
    assert!(
        (ws - xd0).abs() < 1e-7 * om * dh.amplitude,
        "w {ws} vs {xd0}"
    );
    // Half-wave symmetry (Coulomb keeps it): loads half a period apart are opposite, to the
    // same accuracy.
    let half = 512 / 2;
    for i in 0..512 {
        let (a, b) = (s.lap.loads[i], s.lap.loads[i + half]);
        assert!((a + b).abs() < 2e-7 * fmax, "i {i}: {a} {b}");
    }
}

/// Fixed-step RK4 on the spline road in absolute coordinates with explicit stick logic; events
/// are located by bisection on the step length. Returns ẏ at the cell boundaries of the last lap.
fn reference_stick_slip(
    car: &QuarterCar,
    v: f64,
    spline: &PeriodicCubicSpline,
    laps: usize,
    sub: usize,
) -> Vec<f64> {
    let (m, sp) = (car.mass, car.suspension);
    let dx = spline.spacing();
    let n = spline.len();
    let dt_cell = dx / v;
    let h = dt_cell / (2 * sub) as f64; // steps end on every knot and midpoint
    let road = |t: f64| {
        let (u, du) = spline.elevation_and_slope(v * t);
        (u, v * du, v * v * spline.curvature(v * t))
    };
    let accel = |t: f64, y: f64, yd: f64, s: f64| {
        let (u, ud, _) = road(t);
        let w = yd - ud;
        -(sp.stiffness * (y - u) + sp.damping * (w + sp.bilinear * s * w) + s * sp.friction) / m
    };
    let rk4 = |t: f64, y: f64, yd: f64, s: f64, dt: f64| {
        let (k1y, k1v) = (yd, accel(t, y, yd, s));
        let (k2y, k2v) = (
            yd + 0.5 * dt * k1v,
            accel(t + 0.5 * dt, y + 0.5 * dt * k1y, yd + 0.5 * dt * k1v, s),
        );
        let (k3y, k3v) = (
            yd + 0.5 * dt * k2v,
            accel(t + 0.5 * dt, y + 0.5 * dt * k2y, yd + 0.5 * dt * k2v, s),
        );
        let (k4y, k4v) = (yd + dt * k3v, accel(t + dt, y + dt * k3y, yd + dt * k3v, s));
        (
            y + dt / 6.0 * (k1y + 2.0 * k2y + 2.0 * k3y + k4y),
            yd + dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
        )
    };
    // mode: +1, −1 slip; 0 stick (with x_s).
    let (mut t, mut y, mut yd, mut mode, mut xs) = (0.0, 0.0, 0.0, -1.0, 0.0);
    let needed = |t: f64, xs: f64| {
        let (_, _, udd) = road(t);
        -m * udd - sp.stiffness * xs
    };
    let mut out = vec![0.0; n];
    let total = laps * n * 2 * sub;
    for step in 0..total {
        let t_end = (step + 1) as f64 * h;
        while t < t_end {
            let dt = t_end - t;
            if mode == 0.0 {
                // Stick: exit when |f| > R; bisection on time.
                if needed(t_end, xs).abs() <= sp.friction {
                    t = t_end;
                    let (u, ud, _) = road(t);
                    y = u + xs;
                    yd = ud;
                } else {
                    let (mut lo, mut hi) = (t, t_end);
                    for _ in 0..100 {
                        let mid = 0.5 * (lo + hi);
                        if needed(mid, xs).abs() <= sp.friction {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    t = hi;
                    let (u, ud, _) = road(t);
                    y = u + xs;
                    yd = ud;
                    mode = needed(t, xs).signum();
                }
            } else {
                let (y1, yd1) = rk4(t, y, yd, mode, dt);
                let w1 = yd1 - road(t + dt).1;
                if mode * w1 > 0.0 {
                    t = t_end;
                    y = y1;
                    yd = yd1;
                } else {
                    let (mut lo, mut hi) = (0.0, dt);
                    for _ in 0..100 {
                        let mid = 0.5 * (lo + hi);
                        let (_, ydm) = rk4(t, y, yd, mode, mid);
                        if mode * (ydm - road(t + mid).1) > 0.0 {
                            lo = mid
                        } else {
                            hi = mid
                        }
                    }
                    let (ye, yde) = rk4(t, y, yd, mode, hi);
                    t += hi;
                    y = ye;
                    yd = yde;
                    let (u, _, _) = road(t);
                    let f = needed(t, y - u);
                    if f.abs() <= sp.friction {
                        mode = 0.0;
                        xs = y - u;
                    } else {
                        mode = f.signum();
                    }
                }
            }
        }
        t = t_end;
        // Record ẏ at the midpoints of the last lap.
        let last_lap_start = (laps - 1) * n * 2 * sub;
        if step + 1 > last_lap_start {
            let idx = step + 1 - last_lap_start;
            if idx % (2 * sub) == sub {
                out[idx / (2 * sub)] = yd;
            }
        }
    }
    out
}

#[test]
fn stick_slip_matches_an_independent_rk4_with_stick_logic() {
    // Slow car on a long wave: forcing mω²û = 0.25 against R = 0.15 sticks every half period.
    let (v, amp) = (0.5, 1.0);
    let qc = car(1.0, 1.0, 0.1, 0.3, 0.15);
    let spline = harmonic_spline(2, 64, TAU, amp);
    let dx = spline.spacing();
    let exact = ExactQuarterCar::new(&qc, v, dx).unwrap();
    let road = RoadView::from_spline(&spline);
    let s = exact
        .steady_lap(road, State::at_rest(0.0), 1e-13, 200)
        .unwrap();
    assert!(s.lap.stats.sticks >= 4, "stats {:?}", s.lap.stats);
    // Every stick phase is entered and left: two switches per stick.
    assert_eq!(
        s.lap.stats.events,
        2 * s.lap.stats.sticks,
        "stats {:?}",
        s.lap.stats
    );
    let laps = 40;
    let mids = reference_stick_slip(&qc, v, &spline, laps, 16);
    let dt = dx / v;
    let n = mids.len();
    let fmax = s.lap.loads.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let mut err = 0.0_f64;
    for i in 0..n {
        let expected = -qc.mass * (mids[i] - mids[(i + n - 1) % n]) / dt;
        err = err.max((s.lap.loads[i] - expected).abs() / fmax);
    }
    eprintln!(
        "stick-slip: load error {err:e}, stats {:?}, laps {}",
        s.lap.stats, s.laps
    );
    // RK4 with h = Δt/32 ≈ 6e-3 s: global error ~ (ωh)⁴ ≈ 1e-11 relative on the smooth parts,
    // event times located to ~1e-13; the two-lap transient has decayed by e^{-0.05·40·25} with
    // 40 reference laps. 1e-8 of the peak load covers the RK4 error with a wide margin.
    assert!(err < 1e-8, "error {err:e}");
}

#[test]
fn bilinear_damper_lowers_the_mean_deflection() {
    // fig7-like: m = 1, c = 1, d = 0.2, ζ = 0.5, v = 1.5, λ = 2π, û = 1.
    let spline = harmonic_spline(1, 256, TAU, 1.0);
    let dx = spline.spacing();
    let road = RoadView::from_spline(&spline);
    let n = spline.len();
    let positions: Vec<f64> = (0..n).map(|i| i as f64 * dx).collect();
    let mean_x_and_abs_w = |zeta: f64| {
        let exact = ExactQuarterCar::new(&car(1.0, 1.0, 0.2, zeta, 0.0), 1.5, dx).unwrap();
        let s = exact
            .steady_lap(road, State::at_rest(0.0), 1e-13, 100)
            .unwrap();
        let (_, trace) = exact
            .trace_lap(road, s.lap.start_state, &positions)
            .unwrap();
        // Trapezoid on a periodic smooth function: spectrally accurate mean.
        let mx = trace
            .iter()
            .map(|p| p.y - spline.elevation(p.x))
            .sum::<f64>()
            / n as f64;
        let mw = trace
            .iter()
            .map(|p| (p.ydot - 1.5 * spline.slope(p.x)).abs())
            .sum::<f64>()
            / n as f64;
        (mx, mw, s)
    };
    let (mx0, _, _) = mean_x_and_abs_w(0.0);
    let (mx, mw, s) = mean_x_and_abs_w(0.5);
    eprintln!(
        "mean x: zeta 0 {mx0:e}, zeta 0.5 {mx:e}; mean|w| {mw}; laps {}",
        s.laps
    );
    assert!(mx0.abs() < 1e-9, "linear car mean {mx0}");
    assert!(mx < -1e-2, "a0 = {mx}");
    // Periodicity identity c·mean(x) = −dζ·mean|w|; |w| has kinks at its zeros, so the
    // trapezoid mean of |w| is only O(Δt²) accurate: 1e-4 relative.
    let identity = -0.2 * 0.5 * mw;
    assert!(
        (mx - identity).abs() < 1e-4 * identity.abs(),
        "{mx} vs {identity}"
    );
    // Both slip directions were used: two zero crossings of w per period.
    assert_eq!(s.lap.stats.events, 2);
    assert_eq!(s.lap.stats.sticks, 0);
    // Mean load over the lap vanishes (impulse balance of a periodic lap).
    assert!(s.lap.force_mean.abs() < 1e-10 * s.lap.force_std);
}

/// Without the force statistics a lap is the same lap: loads, end state, counters and the
/// Jacobian bit for bit (on a stick–slip lap with both damper branches, so every kind of event
/// is in it), and the three statistics are NaN.
#[test]
fn a_lap_without_force_statistics_is_the_same_lap() {
    let spline = harmonic_spline(2, 256, TAU, 1.0);
    let dx = spline.spacing();
    let road = RoadView::from_spline(&spline);
    let with = ExactQuarterCar::new(&car(1.0, 1.0, 0.2, 0.5, 0.6), 0.9, dx).unwrap();
    let without = with.clone().without_force_statistics();
    let start = with
        .steady_lap(road, State::at_rest(0.0), 1e-12, 100)
        .unwrap()
        .lap
        .start_state;
    let (a, b) = (
        with.drive_lap(road, start).unwrap(),
        without.drive_lap(road, start).unwrap(),
    );
    assert!(a.stats.sticks > 0 && a.stats.events > a.stats.sticks);
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.loads), bits(&b.loads));
    assert_eq!(a.end_state, b.end_state);
    assert_eq!(a.stats, b.stats);
    assert_eq!(a.jacobian, b.jacobian);
    assert!(a.force_std.is_finite() && a.force_min.is_finite() && a.force_mean.is_finite());
    assert!(b.force_std.is_nan() && b.force_min.is_nan() && b.force_mean.is_nan());
}
