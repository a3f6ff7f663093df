//! The claims of the paper's §2 (linear half car, one passage `V`, `Δε`) through the public API.
//!
//! The independent reference is a time-domain simulation written here: the linear 2-DoF
//! equations `m z̈ = −F_f − F_r`, `J θ̈ = −s_f F_f + s_r F_r` over the analytic harmonic road,
//! classical RK4 with a fixed small step, the periodic steady state found by shooting (the
//! one-period map is affine, `s(T) = Φ s(0) + b`, so `s(0) = (I − Φ)⁻¹ b` from five runs; this
//! also works undamped, where transients never decay), then the road update sample by sample,
//! each road point loaded by the front force when the front wheel is at it plus the rear force
//! when the rear wheel is at it, and the base harmonic read back with a DFT.
//!
//! Road update variants and their analytic factors: point samples of a harmonic force are
//! exactly harmonic, so the DFT returns `1 + pG` (factor 1); the mean force over a cell of width
//! `h` (the wheel's impulse while it crosses the cell, 5-point Gauss–Legendre in time) multiplies
//! the force harmonic by `sinc(Ω_w h/2)`, so the DFT returns `1 + pG·sinc(Ω_w h/2)`.
//!
//! Accuracy: RK4 with `Ω_max Δt ≈ 3e-3` has a global error ~ (Ω Δt)⁴ ≈ 1e-10 relative, far below
//! the 1e-6 the comparisons require.
//!
//! ## References
//! - H. Vogt, H. Hetzler, W. Seemann, PAMM 11, 343–344 (2011), §2 and Figs 2–4.

use nalgebra::{Matrix4, Vector4};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::path::Path;
use washboard::groups::{OperatingPoint, set_group};
use washboard::harmonic::linear::{LinearHalfCar, LinearQuarterCar, LinearVehicle, amplification};
use washboard::scenario::{MapGroup, Scenario, StudySpec};
use washboard::studies::amplification::LinearPassagePlan;
use washboard::studies::map::{Execution, MapGrid, compute};
use washboard::vehicle::{Axle, HalfCar, QuarterCar, Suspension};
use washboard_test_models::rk4_step;

fn car(inertia: f64, df: f64, dr: f64, sr: f64, cr: f64) -> HalfCar {
    HalfCar {
        mass: 700.0,
        inertia,
        front: Axle {
            distance: 1.2,
            suspension: Suspension::linear(25_000.0, df),
        },
        rear: Axle {
            distance: sr,
            suspension: Suspension::linear(cr, dr),
        },
    }
}

fn load(name: &str) -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    washboard::runner::load(&path, &[]).expect("scenario loads")
}

/// The time-domain reference: one passage over `u(x) = û cos(Ω_w x + φ)`.
struct TimeDomain {
    car: HalfCar,
    speed: f64,
    wavenumber: f64,
    amplitude: f64,
    phase: f64,
    steps: usize,
}

impl TimeDomain {
    fn road(&self, x: f64) -> (f64, f64) {
        let a = self.wavenumber * x + self.phase;
        (
            self.amplitude * a.cos(),
            -self.amplitude * self.wavenumber * self.speed * a.sin(),
        )
    }

    /// (F_f, F_r) [N] at time t in state s = (z, θ, ż, θ̇).
    fn forces(&self, t: f64, s: &Vector4<f64>) -> (f64, f64) {
        let c = &self.car;
        let x = self.speed * t;
        let (uf, duf) = self.road(x + c.front.distance);
        let (ur, dur) = self.road(x - c.rear.distance);
        let (sf, sr) = (c.front.distance, c.rear.distance);
        let ff = c.front.suspension.stiffness * (s[0] + sf * s[1] - uf)
            + c.front.suspension.damping * (s[2] + sf * s[3] - duf);
        let fr = c.rear.suspension.stiffness * (s[0] - sr * s[1] - ur)
            + c.rear.suspension.damping * (s[2] - sr * s[3] - dur);
        (ff, fr)
    }

    fn rhs(&self, t: f64, s: &Vector4<f64>) -> Vector4<f64> {
        let (ff, fr) = self.forces(t, s);
        let c = &self.car;
        Vector4::new(
            s[2],
            s[3],
            -(ff + fr) / c.mass,
            (-c.front.distance * ff + c.rear.distance * fr) / c.inertia,
        )
    }

    /// One RK4 step ([`rk4_step`]) from `s` at `t` by `h` [s].
    fn rk4(&self, t: f64, s: &Vector4<f64>, h: f64) -> Vector4<f64> {
        let f = |t: f64, y: &[f64; 4]| self.rhs(t, &Vector4::from(*y)).into();
        Vector4::from(rk4_step(f, t, &(*s).into(), h))
    }

    fn period(&self) -> f64 {
        2.0 * PI / (self.wavenumber * self.speed)
    }

    fn run(&self, s0: Vector4<f64>) -> Vec<Vector4<f64>> {
        let dt = self.period() / self.steps as f64;
        let mut out = Vec::with_capacity(self.steps + 1);
        out.push(s0);
        for i in 0..self.steps {
            let next = self.rk4(i as f64 * dt, &out[i], dt);
            out.push(next);
        }
        out
    }

    /// The periodic steady state, stored at every step of one period.
    fn steady(&self) -> Vec<Vector4<f64>> {
        let b = *self.run(Vector4::zeros()).last().unwrap();
        let mut phi = Matrix4::zeros();
        for j in 0..4 {
            let mut e = Vector4::zeros();
            e[j] = 1.0;
            phi.set_column(j, &(self.run(e).last().unwrap() - b));
        }
        let s0 = (Matrix4::identity() - phi)
            .lu()
            .solve(&b)
            .expect("not at a resonance");
        let orbit = self.run(s0);
        let residual = (orbit.last().unwrap() - s0).norm() / s0.norm();
        assert!(residual < 1e-9, "periodic orbit does not close: {residual}");
        orbit
    }

    /// Total force (front + rear) [N] at time t on the stored orbit (a partial RK4 step).
    fn force_at(&self, orbit: &[Vector4<f64>], t: f64, wheel: usize) -> f64 {
        let period = self.period();
        let dt = period / self.steps as f64;
        let t = t.rem_euclid(period);
        let i = ((t / dt).floor() as usize).min(self.steps - 1);
        let s = self.rk4(i as f64 * dt, &orbit[i], t - i as f64 * dt);
        let (ff, fr) = self.forces(t, &s);
        if wheel == 0 { ff } else { fr }
    }

    /// The load each of `n` road samples on one wavelength receives from one passage: point
    /// samples (`cell = false`) or the mean over the wheel's crossing of the cell (`cell = true`).
    fn loads(&self, n: usize, cell: bool) -> Vec<f64> {
        let orbit = self.steady();
        let lambda = 2.0 * PI / self.wavenumber;
        let h = lambda / n as f64;
        let (sf, sr) = (self.car.front.distance, self.car.rear.distance);
        // 5-point Gauss–Legendre nodes and weights on [−1, 1].
        let gl = [
            (0.0, 128.0 / 225.0),
            (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
            (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
            (0.906_179_845_938_664, 0.236_926_885_056_189_1),
        ];
        (0..n)
            .map(|k| {
                let x = k as f64 * h;
                // Front wheel at x when v t + s_f = x; rear when v t − s_r = x.
                let times = [(x - sf) / self.speed, (x + sr) / self.speed];
                (0..2)
                    .map(|w| {
                        if cell {
                            let half = 0.5 * h / self.speed;
                            gl.iter()
                                .map(|(z, wt)| {
                                    0.5 * wt * self.force_at(&orbit, times[w] + z * half, w)
                                })
                                .sum::<f64>()
                        } else {
                            self.force_at(&orbit, times[w], w)
                        }
                    })
                    .sum()
            })
            .collect()
    }

    /// The factor `A'/A` of the base harmonic after one passage under `Δu = p·N`.
    fn passage_factor(&self, p: f64, n: usize, cell: bool) -> Complex64 {
        let loads = self.loads(n, cell);
        let h = 2.0 * PI / self.wavenumber / n as f64;
        let mut a = Complex64::new(0.0, 0.0);
        for (k, load) in loads.iter().enumerate() {
            let x = k as f64 * h;
            let u = self.road(x).0 + p * load;
            a += u * Complex64::from_polar(1.0, -self.wavenumber * x);
        }
        a * (2.0 / n as f64) / Complex64::from_polar(self.amplitude, self.phase)
    }
}

fn analytic(td: &TimeDomain, p: f64) -> Complex64 {
    let g = LinearHalfCar::new(&td.car)
        .unwrap()
        .passage_gain(td.speed, td.wavenumber)
        .unwrap();
    Complex64::new(1.0, 0.0) + g * p
}

#[test]
fn undamped_quarter_car_matches_closed_form() {
    // Undamped base excitation: Y/U = 1/(1 − r²), F = c (Y − U) = c U r²/(1 − r²), r = Ω/ω0.
    let (m, c, p) = (350.0, 20_000.0, 3e-5);
    let q = LinearQuarterCar::new(&QuarterCar {
        mass: m,
        suspension: Suspension::linear(c, 0.0),
    })
    .unwrap();
    let omega0 = (c / m).sqrt();
    for r in [0.1, 0.5, 0.9, 1.1, 2.0, 5.0] {
        let (v, k) = (5.0, r * omega0 / 5.0);
        let g = q.passage_gain(v, k).unwrap();
        let expected = 1.0 + p * c * r * r / (1.0 - r * r);
        let a = amplification(g, p);
        // Same rational function, different algebra: round-off only.
        assert!(
            (a.v - expected.abs()).abs() < 1e-13 * expected.abs(),
            "r = {r}"
        );
        assert_eq!(
            a.delta_eps,
            if expected < 0.0 { PI } else { 0.0 },
            "r = {r}"
        );
    }
}

#[test]
fn half_car_response_matches_time_domain() {
    let lambda = 4.0;
    let cases = [
        // (car, speed, p): the fig4 car (β̂ = 1) at η ≈ 1.3, the fig3 car (β̂ = 0.4) at η ≈ 0.5,
        // an undamped asymmetric car, and one with very different axles.
        (car(1000.0, 2_091.65, 1_840.65, 1.4, 22_000.0), 10.0, 2e-5),
        (car(1000.0, 836.66, 736.26, 1.4, 22_000.0), 4.0, 2e-5),
        (car(1000.0, 0.0, 0.0, 1.4, 22_000.0), 1.5, 2e-5),
        (car(600.0, 1_500.0, 3_000.0, 1.6, 30_000.0), 7.0, 3e-5),
    ];
    for (i, (c, speed, p)) in cases.into_iter().enumerate() {
        let td = TimeDomain {
            car: c,
            speed,
            wavenumber: 2.0 * PI / lambda,
            amplitude: 0.01,
            phase: 0.3,
            steps: 2000,
        };
        let want = analytic(&td, p);
        let n = 64;
        let point = td.passage_factor(p, n, false);
        let (va, ea) = (want.norm(), want.arg());
        eprintln!(
            "case {i}: V = {va:.12}, Δε = {ea:.12}; point samples |ΔV|/V = {:.2e}, |Δ(Δε)| = {:.2e}",
            (point.norm() - va).abs() / va,
            (point.arg() - ea).abs()
        );
        // 1e-6 relative is the brief's bar; RK4's error is ~1e-10 (module docs).
        assert!(
            (point.norm() - va).abs() < 1e-6 * va,
            "case {i}: V {} vs {va}",
            point.norm()
        );
        assert!(
            (point.arg() - ea).abs() < 1e-6 * ea.abs().max(1e-3),
            "case {i}: Δε {} vs {ea}",
            point.arg()
        );
        assert!((point - want).norm() < 1e-6 * va, "case {i}");
        // Cell means: the force harmonic is scaled by sinc(Ω_w h/2).
        let x = 0.5 * td.wavenumber * lambda / n as f64;
        let g = (want - 1.0) / p;
        let want_cell = Complex64::new(1.0, 0.0) + g * p * (x.sin() / x);
        let cell = td.passage_factor(p, n, true);
        assert!(
            (cell - want_cell).norm() < 1e-6 * want_cell.norm(),
            "case {i}: cell means"
        );
    }
}

#[test]
fn undamped_half_car_has_no_phase_shift() {
    // Symmetric and asymmetric undamped cars over a range of speeds: G is real (reciprocity,
    // H_fr = H_rf, makes the cross terms 2 H_fr cos(Ω_w L)), so Δε = 0, or π where the passage
    // overshoots (1 + pG < 0).
    let k = 2.0 * PI / 4.0;
    let symmetric = car(1000.0, 0.0, 0.0, 1.2, 25_000.0);
    let asymmetric = car(1000.0, 0.0, 0.0, 1.4, 22_000.0);
    let mut flipped = 0;
    for c in [symmetric, asymmetric] {
        let lc = LinearVehicle::half(&c).unwrap();
        for i in 1..200 {
            let v = 0.25 * i as f64;
            let a = lc.amplification(v, k, 4e-5).unwrap();
            if a.factor.re < 0.0 {
                flipped += 1;
                assert_eq!(a.delta_eps, PI, "v = {v}: flipped pattern");
            } else {
                assert_eq!(a.delta_eps, 0.0, "v = {v}");
            }
        }
    }
    // p̂ = 4e-5·25e3 = 1 > 1/(1+ξ)-ish: far above resonance G → −(c_f + c_r), so flips occur.
    assert!(flipped > 0, "expected some overshooting passages at p̂ = 1");
    // The time domain agrees for the asymmetric flipped case (round-off plus RK4 error).
    let td = TimeDomain {
        car: asymmetric,
        speed: 40.0,
        wavenumber: k,
        amplitude: 0.01,
        phase: 0.0,
        steps: 2000,
    };
    let f = td.passage_factor(4e-5, 64, false);
    assert!(
        f.re < 0.0 && f.im.abs() < 1e-8 * f.re.abs(),
        "time domain factor {f}"
    );
}

#[test]
fn damping_shifts_the_pattern() {
    let k = 2.0 * PI / 4.0;
    let lc = LinearVehicle::half(&car(1000.0, 2_091.65, 1_840.65, 1.4, 22_000.0)).unwrap();
    for v in [2.0, 5.0, 10.0, 15.0] {
        let a = lc.amplification(v, k, 2e-5).unwrap();
        // Im G ≠ 0 with damping; 1e-3 rad is far above round-off and far below the shifts.
        assert!(a.delta_eps.abs() > 1e-3, "v = {v}: Δε = {}", a.delta_eps);
    }
}

#[test]
fn sign_convention_pressing_lowers_the_road() {
    // Quarter car far above resonance: the wheel is pressed hardest on the crests
    // (F = c(y − u) + d(ẏ − u̇) < 0 there, y ≈ 0), so Δu = p·F < 0 at the crests and the ripple
    // flattens: V < 1 for small p.
    let (m, c, d) = (350.0, 20_000.0, 500.0);
    let q = LinearQuarterCar::new(&QuarterCar {
        mass: m,
        suspension: Suspension::linear(c, d),
    })
    .unwrap();
    let omega = 10.0 * (c / m).sqrt();
    let h = q.response(omega).unwrap();
    assert!(
        h.re < 0.0,
        "at a crest (u = û, u̇ = 0) the force Re(H)·û must be compressive"
    );
    assert!(
        q.passage_gain(omega / 2.0, 2.0)
            .map(|g| amplification(g, 1e-6).v)
            .unwrap()
            < 1.0
    );
    // Half car, time domain: where the total load is most compressive the road goes down most.
    let td = TimeDomain {
        car: car(1000.0, 2_091.65, 1_840.65, 1.4, 22_000.0),
        speed: 10.0,
        wavenumber: 2.0 * PI / 4.0,
        amplitude: 0.01,
        phase: 0.0,
        steps: 2000,
    };
    let loads = td.loads(64, false);
    let (kmin, fmin) = loads
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    let p = 2e-5;
    assert!(fmin < 0.0);
    let change: Vec<f64> = loads.iter().map(|f| p * f).collect();
    let (kdown, _) = change
        .iter()
        .copied()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert_eq!(kmin, kdown);
    assert!(change[kmin] < 0.0);
}

/// The planned base passage of a map scenario.
fn passage(s: &Scenario) -> LinearPassagePlan {
    LinearPassagePlan::of(s).unwrap()
}

fn map_of(name: &str) -> (Scenario, MapGrid) {
    let s = load(name);
    let StudySpec::Map { x, y, .. } = &s.study else {
        panic!("{name} is not a map")
    };
    let grid = compute(
        &LinearPassagePlan::of(&s).unwrap(),
        x,
        y,
        Execution::Parallel,
    )
    .unwrap();
    (s, grid)
}

#[test]
fn fig4_beta_hat_one_amplifies_everywhere_above_critical_p_hat() {
    let (s, grid) = map_of("fig4-amplification.json");
    let groups = washboard::groups::dimensionless_groups(&s);
    assert!((groups["beta_hat"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let mut crit: f64 = 0.0;
    for (iy, &mu) in grid.y.iter().enumerate() {
        for (ix, &eta) in grid.x.iter().enumerate() {
            let pt = grid.at(ix, iy);
            if mu > 0.0 && eta > 0.0 {
                assert!(pt.v > 1.0, "V = {} ≤ 1 at η = {eta}, μ = {mu}", pt.v);
                crit = crit.max(pt.p_hat_critical);
            }
            if eta == 0.0 {
                // No excitation, no change: G = 0 exactly.
                assert_eq!(pt.v, 1.0);
            }
        }
    }
    // The claim holds only above a critical p̂: below it some interior point has V < 1.
    assert!(
        grid.p_hat > crit && crit > 0.0,
        "p̂ = {} vs critical {crit}",
        grid.p_hat
    );
    let mut below = s.clone();
    if let washboard::scenario::DeformationSpec::Linear { p } = &mut below.deformation {
        *p *= 0.9 * crit / grid.p_hat;
    }
    let StudySpec::Map { x, y, .. } = &s.study else {
        unreachable!()
    };
    let low = compute(
        &LinearPassagePlan::of(&below).unwrap(),
        x,
        y,
        Execution::Serial,
    )
    .unwrap();
    let interior_below_one =
        low.points.iter().enumerate().any(|(i, pt)| {
            low.x[i % low.x.len()] > 0.0 && low.y[i / low.x.len()] > 0.0 && pt.v < 1.0
        });
    assert!(
        interior_below_one,
        "at 0.9 × critical p̂ some point must decay"
    );
}

#[test]
fn fig3_beta_hat_04_has_both_signs() {
    let (s, grid) = map_of("fig3-growth-sign.json");
    let groups = washboard::groups::dimensionless_groups(&s);
    assert!((groups["beta_hat"].as_f64().unwrap() - 0.4).abs() < 1e-12);
    let interior = |i: usize| grid.x[i % grid.x.len()] > 0.0 && grid.y[i / grid.x.len()] > 0.0;
    let up = grid
        .points
        .iter()
        .enumerate()
        .filter(|(i, p)| interior(*i) && p.v > 1.0)
        .count();
    let down = grid
        .points
        .iter()
        .enumerate()
        .filter(|(i, p)| interior(*i) && p.v < 1.0)
        .count();
    assert!(up > 0 && down > 0, "up {up}, down {down}");
}

#[test]
fn fig2_undamped_map_is_unshifted_and_symmetric_point_is_on_it() {
    let (s, grid) = map_of("fig2-asymmetry.json");
    assert!(grid.points.iter().all(|p| p.delta_eps == 0.0));
    let on = |v: &[f64]| v.iter().any(|&x| (x - 1.0).abs() < 1e-12);
    assert!(on(&grid.x) && on(&grid.y), "ξ = γ = 1 must be a grid node");
    // The map's point at ξ = γ = 1 is the symmetric car itself.
    let mut point = OperatingPoint::of(&s);
    set_group(&mut point, MapGroup::Xi, 1.0).unwrap();
    set_group(&mut point, MapGroup::Gamma, 1.0).unwrap();
    let washboard::scenario::VehicleSpec::HalfCar { car: sym, .. } = point.vehicle else {
        panic!()
    };
    assert_eq!(
        sym.rear.suspension.stiffness,
        sym.front.suspension.stiffness
    );
    assert_eq!(sym.rear.distance, sym.front.distance);
}

#[test]
fn map_is_bit_identical_at_any_thread_count() {
    let s = load("fig4-amplification.json");
    let StudySpec::Map { x, y, .. } = &s.study else {
        panic!()
    };
    let serial = compute(&passage(&s), x, y, Execution::Serial).unwrap();
    for threads in [1, 2, 3] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let par = pool.install(|| compute(&passage(&s), x, y, Execution::Parallel).unwrap());
        let same = serial.points.iter().zip(&par.points).all(|(a, b)| {
            a.v.to_bits() == b.v.to_bits() && a.delta_eps.to_bits() == b.delta_eps.to_bits()
        });
        assert!(same, "{threads} threads differ from serial");
    }
}

#[test]
fn amplification_study_rejects_nonlinear_vehicles() {
    let mut s = load("fig4-amplification.json");
    s.study = StudySpec::Amplification;
    if let washboard::scenario::VehicleSpec::HalfCar { car, .. } = &mut s.vehicle {
        car.rear.suspension.friction = 100.0;
    }
    let ctx = washboard::studies::RunContext {
        out_dir: std::env::temp_dir(),
        resume: false,
        progress: false,
    };
    let err = washboard::studies::run(&s, &ctx).unwrap_err();
    assert!(err.to_string().contains("linear"), "{err}");
}

#[test]
fn amplification_study_equals_the_map_point_and_quarter_car_map_is_closed_form() {
    // Half car: the amplification study at the fig4 scenario's own speed and the map at its η.
    let mut s = load("fig4-amplification.json");
    let eta = washboard::groups::dimensionless_groups(&s)["eta"]
        .as_f64()
        .unwrap();
    s.study = StudySpec::Amplification;
    let ctx = washboard::studies::RunContext {
        out_dir: std::env::temp_dir(),
        resume: false,
        progress: false,
    };
    let out = washboard::studies::run(&s, &ctx).unwrap();
    let v = out.summary["V"].as_f64().unwrap();
    let axis = |group, value: f64| washboard::scenario::Axis {
        group,
        from: value,
        to: value + 1.0,
        n: 2,
    };
    let mu = washboard::groups::dimensionless_groups(&s)["mu"]
        .as_f64()
        .unwrap();
    let grid = compute(
        &passage(&s),
        &axis(MapGroup::Eta, eta),
        &axis(MapGroup::Mu, mu),
        Execution::Serial,
    )
    .unwrap();
    // η → v → η and μ → J → μ round trips: a few ulps in the inputs, 1e-12 in V.
    assert!((grid.at(0, 0).v - v).abs() < 1e-12 * v);

    // Quarter car over (η, β̂): the textbook G/c = r²(1 + 2iζr)/(1 − r² + 2iζr) with r = η and
    // ζ = d/(2√(cm)) = β/2 = β̂/4 (β̂ = 2β on a quarter car); β̂ ≥ 0.2 keeps off the resonance.
    let q = washboard::scenario::from_value(
        serde_json::json!({
            "vehicle": { "type": "quarter_car", "mass": 350.0,
                "suspension": { "stiffness": 20000.0, "damping": 500.0 } },
            "road": { "profile": { "type": "harmonic", "wavelength": 3.0, "amplitude": 0.01 },
                "ring_wavelengths": 1, "samples_per_wavelength": 64 },
            "speed": 5.0,
            "deformation": { "law": "linear", "p": 3e-5 },
            "study": { "type": "map", "quantity": "V",
                "x": { "group": "eta", "from": 0.1, "to": 3.0, "n": 30 },
                "y": { "group": "beta_hat", "from": 0.2, "to": 2.0, "n": 10 } }
        }),
        "q",
    )
    .unwrap();
    let StudySpec::Map { x, y, .. } = &q.study else {
        unreachable!()
    };
    let grid = compute(&passage(&q), x, y, Execution::Parallel).unwrap();
    let p_hat = 3e-5 * 20000.0;
    for (iy, &bh) in grid.y.iter().enumerate() {
        for (ix, &r) in grid.x.iter().enumerate() {
            let zeta = bh / 4.0;
            let t = Complex64::new(1.0, 2.0 * zeta * r);
            let g = t * (r * r) / Complex64::new(1.0 - r * r, 2.0 * zeta * r);
            let want = (Complex64::new(1.0, 0.0) + g * p_hat).norm();
            let got = grid.at(ix, iy).v;
            // Round-off of two algebraic routes through the group inverses: 1e-12.
            assert!(
                (got - want).abs() < 1e-12 * want,
                "η {r}, β̂ {bh}: {got} vs {want}"
            );
        }
    }
}
