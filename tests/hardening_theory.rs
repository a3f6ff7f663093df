//! Local hardening in the linear theory of a pass, with every other term: a linear car's road
//! mode and the mode of its accumulated settlement evolve by a 2 × 2 recursion (derived here),
//! which the time-domain multipass campaign follows in amplitude and phase.
//!
//! Under the total load N = S + Ñ (compression positive, S = m g) with `p_i = p(1 + S_i/s₀)^(−β)`
//! and the settlement `S_i = S̄_m + s̃_i` about its uniform part `S̄_m` (after m passes,
//! `S̄_{m+1} = S̄_m + p_m S`, `p_m = p(1 + S̄_m/s₀)^(−β)`), the vertical increment
//! `Δu_i = −p_i N_i` is, to first order in the mode,
//! `Δû = p_m G T û + h_m ŝ`, `h_m = β p_m S/(s₀ + S̄_m)` (the mode's load is `−G T û`), and the
//! settlement takes the opposite, `Δŝ = −Δû`. Then the transport `+ i k κ(C_rr − τ) G T û` and the
//! relaxation `× e^(−D k²)` act on the road. So per pass
//!
//! `û' = e^(−Dk²)·[(1 + p_m G T + z_T) û + h_m ŝ]`,  `ŝ' = ŝ − p_m G T û − h_m ŝ`.

use num_complex::Complex64;
use serde_json::json;
use std::f64::consts::{PI, TAU};

#[test]
fn hardening_with_relaxation_transport_and_patch_follows_the_two_mode_recursion() {
    // 1e-6 relative over 20 passes, as the other linear-theory checks: the spline's reading of
    // the mode at 256 samples a wavelength ((kΔx)⁴/384 ≈ 1e-9 of it) times p|G|; the mode's
    // second-order terms, (p|G|û/(s₀ + S̄))² ≈ 1e-10, are far below.
    let (p, s0, beta, d, kappa, crr, a): (f64, f64, f64, f64, f64, f64, f64) =
        (0.01, 0.5, 1.0, 0.002, 0.02, 0.3, 0.5);
    let (g_acc, vehicles) = (9.81, 20usize);
    let v = json!({
        "vehicle": { "type": "quarter_car", "mass": 1.0, "contact_length": a,
                     "suspension": { "stiffness": 1.0, "damping": 0.2 } },
        "road": { "profile": { "type": "harmonic", "wavelength": TAU, "amplitude": 1e-3 },
                  "ring_wavelengths": 4, "samples_per_wavelength": 256 },
        "speed": 0.8,
        "gravity": g_acc,
        "deformation": { "law": "linear", "p": p, "load": "total",
                         "hardening": { "settlement_scale": s0, "exponent": beta },
                         "relaxation": { "diffusivity": d },
                         "transport": { "coefficient": kappa, "rolling_resistance": crr } },
        "solver": { "method": "exact" },
        "study": { "type": "multipass", "vehicles": vehicles, "harmonics": 2 }
    });
    let (table, _) = crate::csv_table::run_cascade(v, "hardening");
    let cascade: Vec<(f64, f64)> = table["A1"]
        .iter()
        .zip(&table["phi1"])
        .map(|(a, p)| (*a, *p))
        .collect();

    let gain = crate::road_laws::lumped_gain();
    let t = ((0.5 * a).sin() / (0.5 * a)).powi(2);
    let i = Complex64::new(0.0, 1.0);
    let load = 1.0 * g_acc;
    let (mut u, mut sm, mut settled) =
        (Complex64::new(1.0, 0.0), Complex64::new(0.0, 0.0), 0.0_f64);
    let (mut plain, mut hardened_only) = (Complex64::new(1.0, 0.0), Complex64::new(1.0, 0.0));
    let (a0, phi0) = cascade[0];
    for (n, &(amp, phi)) in cascade.iter().enumerate().skip(1) {
        let pm = p * (1.0 + settled / s0).powf(-beta);
        let h = beta * pm * load / (s0 + settled);
        let vertical = gain * (pm * t);
        let transport = i * (kappa * (crr - 0.0) * t) * gain;
        let du = vertical * u + h * sm;
        u = (u + du + transport * u) * (-d).exp();
        sm -= du;
        settled += pm * load;
        // beside it, the theory without the settlement's mode, and without hardening at all
        hardened_only *= (Complex64::new(1.0, 0.0) + vertical + transport) * (-d).exp();
        plain *= (Complex64::new(1.0, 0.0) + gain * (p * t) + transport) * (-d).exp();
        let got = amp / a0;
        assert!(
            (got - u.norm()).abs() <= 1e-6 * u.norm(),
            "pass {n}: {got} vs {}",
            u.norm()
        );
        let turn = phi - phi0 - u.arg();
        let turn = (turn + PI).rem_euclid(TAU) - PI;
        assert!(turn.abs() <= 1e-6, "pass {n}: phase off by {turn}");
    }
    // Both hardening terms matter here: the uniform factor p_m and the settlement's mode.
    assert!((plain.norm() - u.norm()).abs() > 1e-3 * u.norm());
    assert!((hardened_only.norm() - u.norm()).abs() > 1e-4 * u.norm());
}
