//! The linear frequency response against independent closed forms.
//!
//! - Quarter car: the textbook base-excitation transmissibility `Y/U = (1 + 2iζr)/(1 − r² + 2iζr)`,
//!   `r = Ω/ω0`, `ζ = d/(2√(cm))` (e.g. Rao, Mechanical Vibrations, §3.6), so
//!   `F/U = c(Y/U − 1) + iΩd(Y/U − 1)`.
//! - Half car with the dynamic index `J/(m s_f s_r) = 1`: the body's motion decouples into two
//!   quarter cars of masses `m s_r/L` (front) and `m s_f/L` (rear) (e.g. Gillespie,
//!   Fundamentals of Vehicle Dynamics, ch. 5), so `H_fr = H_rf = 0`.

use num_complex::Complex64;
use washboard_harmonic::HarmonicError;
use washboard_harmonic::linear::{
    LinearHalfCar, LinearQuarterCar, LinearVehicle, amplification, contact_patch_factor,
    growth_factor,
};
use washboard_vehicle::{Axle, HalfCar, QuarterCar, Suspension};

fn half(inertia: f64, df: f64, dr: f64) -> HalfCar {
    HalfCar {
        mass: 700.0,
        inertia,
        front: Axle {
            distance: 1.2,
            suspension: Suspension::linear(25_000.0, df),
        },
        rear: Axle {
            distance: 1.4,
            suspension: Suspension::linear(22_000.0, dr),
        },
    }
}

fn rel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn quarter_car_matches_textbook_transmissibility() {
    let (m, c, d) = (350.0, 20_000.0, 1_200.0);
    let q = LinearQuarterCar::new(&QuarterCar {
        mass: m,
        suspension: Suspension::linear(c, d),
    })
    .unwrap();
    let omega0 = (c / m).sqrt();
    let zeta = d / (2.0 * (c * m).sqrt());
    for r in [0.05, 0.5, 0.99, 1.0, 1.7, 6.0] {
        let omega = r * omega0;
        let t = Complex64::new(1.0, 2.0 * zeta * r) / Complex64::new(1.0 - r * r, 2.0 * zeta * r);
        let expected = Complex64::new(c, omega * d) * (t - 1.0);
        let got = q.response(omega).unwrap();
        // Different algebra of the same rational function: a few ulps times the condition
        // (|t − 1| loses digits at small r); 1e-12 is ample.
        assert!(rel(got, expected) < 1e-12, "r = {r}: {got} vs {expected}");
    }
}

#[test]
fn half_car_with_unit_dynamic_index_is_two_quarter_cars() {
    let (sf, sr) = (1.2, 1.4);
    let l = sf + sr;
    let car = half(700.0 * sf * sr, 1_500.0, 900.0);
    let h = LinearHalfCar::new(&car).unwrap();
    let qf = LinearQuarterCar::new(&QuarterCar {
        mass: 700.0 * sr / l,
        suspension: car.front.suspension,
    })
    .unwrap();
    let qr = LinearQuarterCar::new(&QuarterCar {
        mass: 700.0 * sf / l,
        suspension: car.rear.suspension,
    })
    .unwrap();
    for omega in [0.2, 4.0, 8.5, 12.0, 40.0] {
        let m = h.response(omega).unwrap();
        let (ff, rr) = (qf.response(omega).unwrap(), qr.response(omega).unwrap());
        // Round-off only (the decoupling is exact algebra): 1e-12 relative to the diagonal.
        assert!(rel(m[(0, 0)], ff) < 1e-12, "omega {omega}");
        assert!(rel(m[(1, 1)], rr) < 1e-12, "omega {omega}");
        assert!(m[(0, 1)].norm() < 1e-12 * ff.norm() && m[(1, 0)].norm() < 1e-12 * ff.norm());
        // Then G has no cross terms: G = H_ff + H_rr for any wheelbase phase.
        let v = 3.0;
        let g = h.passage_gain(v, omega / v).unwrap();
        assert!(rel(g, ff + rr) < 1e-12);
    }
}

#[test]
fn reciprocity_and_zero_inertia_limit() {
    for omega in [0.5, 6.0, 9.0, 30.0] {
        let h0 = LinearHalfCar::new(&half(0.0, 1_000.0, 700.0))
            .unwrap()
            .response(omega)
            .unwrap();
        assert!((h0[(0, 1)] - h0[(1, 0)]).norm() <= 1e-12 * h0.norm());
        // J → 0 is a regular limit: the response is smooth in J, first order. With J = 1e-6 kg m²
        // the change is ~ J Ω²/(c s²) ≈ 1e-10·Ω²/1e4; 1e-8 relative bounds it for Ω ≤ 30.
        let h1 = LinearHalfCar::new(&half(1e-6, 1_000.0, 700.0))
            .unwrap()
            .response(omega)
            .unwrap();
        assert!((h1 - h0).norm() < 1e-8 * h0.norm(), "omega {omega}");
    }
}

#[test]
fn undamped_response_is_real() {
    let h = LinearHalfCar::new(&half(1_000.0, 0.0, 0.0)).unwrap();
    for v in [0.5, 1.5, 7.0, 30.0] {
        let g = h.passage_gain(v, 1.3).unwrap();
        assert_eq!(g.im, 0.0, "undamped G must be exactly real (v = {v})");
        let a = amplification(g, 4e-5);
        assert!(a.delta_eps == 0.0 || a.delta_eps == std::f64::consts::PI);
    }
}

#[test]
fn errors_are_structured() {
    let q = LinearQuarterCar::new(&QuarterCar {
        mass: 1.0,
        suspension: Suspension::linear(4.0, 0.0),
    })
    .unwrap();
    // Ω = 2 = ω0 exactly in binary: c − mΩ² = 0.
    assert_eq!(
        q.response(2.0),
        Err(HarmonicError::Resonance { omega: 2.0 })
    );
    let mut bad = half(1_000.0, 0.0, 0.0);
    bad.mass = -1.0;
    assert!(matches!(
        LinearHalfCar::new(&bad),
        Err(HarmonicError::InvalidParameter { name: "mass", .. })
    ));
    let mut nl = half(1_000.0, 0.0, 0.0);
    nl.front.suspension.bilinear = 0.3;
    assert!(matches!(
        LinearVehicle::half(&nl),
        Err(HarmonicError::NonlinearSuspension { axle: "front", .. })
    ));
    let h = LinearVehicle::half(&half(1_000.0, 10.0, 10.0)).unwrap();
    assert!(matches!(
        h.passage_gain(-1.0, 1.0),
        Err(HarmonicError::InvalidParameter { name: "speed", .. })
    ));
}

#[test]
fn growth_factor_limits() {
    let h = LinearVehicle::half(&half(1_000.0, 1_500.0, 1_300.0)).unwrap();
    let (v, k, p) = (12.0, 1.7, 3e-5);
    let a = h.amplification(v, k, p).unwrap();
    // Point contact (f = 1) is the amplification itself; f = 0 (a patch over a whole
    // wavelength) removes the coupling: factor 1. Both exact.
    assert_eq!(h.growth_factor(v, k, p, 1.0).unwrap(), a.v);
    assert_eq!(growth_factor(h.passage_gain(v, k).unwrap(), p, 0.0), 1.0);
    // sinc zero at k a = 2π, up to round-off in sin(π).
    assert!(contact_patch_factor(2.0 * std::f64::consts::PI, 1.0).abs() < 1e-15);
    assert_eq!(contact_patch_factor(0.0, 0.3), 1.0);
}
