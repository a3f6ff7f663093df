//! The `steady_state` study: the quarter car of the paper's §3 on the harmonic road, its exact
//! time-domain steady state beside the first-order and the multi-harmonic balance, and the
//! distorted tyre force of the paper's Figs 5–6.
//!
//! The numerical steady state is the event-aware integrator (Dopri5, or Dop853 on request) on
//! the analytic road: periods `T = λ/v` from the first-order HB orbit (or `x = 0, w = 0` where
//! HB1 has no non-stop solution) until the state at a period start repeats, then one recorded period whose Fourier coefficients are integrated on the dense
//! output. Normalisation as in the paper: `x = (y − u)/û ≈ a0 + a1 cos(Ωt + φ − ε)` for the
//! road `û cos(Ωt + φ)`, force `n = F/(c û)`.

use super::StudyOutput;
use crate::output::Csv;
use num_complex::Complex64;
use serde_json::{Value, json};
use washboard_error::Error;
use washboard_plot::RGBColor;
use washboard_plot::lines::{LinePlot, Residuals, Series, Stroke};
use washboard_vehicle::hybrid::Regime;

pub use washboard_compute::steady::{
    Comparison, PLOT_SAMPLES_PER_WAVELENGTH, PLOT_WAVELENGTHS, SteadyStateResult, compare,
    integrator_options, quarter_car_on_harmonic_road, steady_settings,
};

/// `x ≈ a0 + a1 cos(θ − ε)` from the one-sided displacement harmonics `X_0, X_1`.
fn a0_a1_eps(x: &[Complex64]) -> (f64, f64, f64) {
    (x[0].re, x[1].norm(), -x[1].arg())
}

/// Amplitudes of one-sided complex harmonics: `|N_0|` signed mean, then `|N_j|`.
fn amplitudes(harmonics: &[Complex64]) -> Vec<f64> {
    harmonics
        .iter()
        .enumerate()
        .map(|(j, c)| if j == 0 { c.re } else { c.norm() })
        .collect()
}

/// The one-sided harmonic series `Re Σ_j N_j e^{ijθ}`.
fn series(harmonics: &[Complex64], theta: f64) -> f64 {
    harmonics
        .iter()
        .enumerate()
        .map(|(j, c)| (c * Complex64::from_polar(1.0, j as f64 * theta)).re)
        .sum()
}

fn regime_json(r: Regime) -> Value {
    match r {
        Regime::NonStop => json!({ "kind": "non_stop", "stick_phases_per_period": 0 }),
        Regime::StickPhases { per_period } => {
            json!({ "kind": "stick_phases", "stick_phases_per_period": per_period })
        }
        Regime::Locked => json!({
            "kind": "locked",
            "stick_phases_per_period": null,
            "note": "eta^2 <= r: the suspension never slips; any offset inside the friction band is a steady state, so a0 is not unique",
        }),
    }
}

/// The summary fields and files of a steady-state result; `name` titles the plot.
pub fn outputs(r: &SteadyStateResult, name: &str) -> Result<StudyOutput, Error> {
    let cmp = &r.comparison;
    let num = &cmp.numeric;
    let g = cmp.groups;
    let mut warnings = Vec::new();
    warnings.extend(num.convergence.warning());
    let hb1_json = match &cmp.hb1 {
        Ok(h) => json!({ "a0": h.a0, "a1": h.a1, "eps": h.eps }),
        Err(reason) => {
            warnings.push(format!("first-order harmonic balance: {reason}"));
            json!({ "error": reason.to_string() })
        }
    };
    let mhb_json = match &cmp.mhb {
        Ok(m) => {
            let (a0, a1, eps) = a0_a1_eps(&m.displacement);
            json!({ "a0": a0, "a1": a1, "eps": eps, "harmonics": r.mhb_harmonics,
                    "newton_iterations": m.stats.iterations, "residual": m.stats.residual,
                    "friction_regularisation_width": m.stats.delta })
        }
        Err(reason) => {
            warnings.push(format!("multi-harmonic balance: {reason}"));
            json!({ "error": reason.to_string() })
        }
    };
    let (csv, traces) = force_table(r);
    let mut summary = serde_json::Map::new();
    summary.insert("hb1".into(), hb1_json);
    summary.insert(
        "numeric".into(),
        json!({ "a0": num.a0, "a1": num.a1, "eps": num.eps }),
    );
    summary.insert("mhb".into(), mhb_json);
    summary.insert("force_harmonics".into(), force_harmonics_json(r));
    summary.insert("periodicity_residual".into(), json!(num.residual));
    summary.insert("periods".into(), json!(num.periods));
    summary.insert("regime".into(), regime_json(num.regime));
    summary.insert(
        "hb1_existence".into(),
        json!({ "four_r_over_pi": 4.0 * g.r / std::f64::consts::PI, "eta_squared": g.eta * g.eta, "non_stop_solution": num.hb1_nonstop }),
    );
    summary.insert(
        "half_wave_symmetry".into(),
        half_wave_symmetry(&num.force_harmonics),
    );
    summary.insert(
        "integrator".into(),
        json!({ "steps": num.stats.steps, "rejected": num.stats.rejected, "rhs_evals": num.stats.rhs_evals, "events": num.stats.events }),
    );
    let plot = force_plot(r, name, traces);
    let [force_svg, force_png] = crate::output::svg_and_png("force", plot.to_svg()?)?;
    Ok(StudyOutput {
        summary,
        files: vec![csv.into_file("force.csv"), force_svg, force_png],
        warnings,
    })
}

/// Half-wave symmetry in the numerical force: even harmonics (Coulomb keeps them at zero) and
/// odd harmonics above the base (the bilinear damper's signature against HB1), each relative
/// to the base harmonic, and the mean force.
fn half_wave_symmetry(nf: &[f64]) -> Value {
    let base = nf.get(1).copied().unwrap_or(0.0);
    let max_rel = |pred: &dyn Fn(usize) -> bool| {
        (2..nf.len())
            .filter(|&j| pred(j))
            .map(|j| nf[j] / base)
            .fold(0.0, f64::max)
    };
    json!({
        "even_over_base_max": max_rel(&|j| j % 2 == 0),
        "odd_above_base_over_base_max": max_rel(&|j| j % 2 == 1),
        "mean_force": nf.first().copied().unwrap_or(0.0),
    })
}

/// The force's harmonic amplitudes 0..=`harmonics`: numeric, HB1's and the MHB's (null where
/// that balance failed).
fn force_harmonics_json(r: &SteadyStateResult) -> Value {
    let cmp = &r.comparison;
    let hb1_force = cmp
        .hb1
        .as_ref()
        .ok()
        .map(|h| h.force_harmonics(r.harmonics));
    let mhb_force: Option<Vec<f64>> = cmp.mhb.as_ref().ok().map(|m| {
        amplitudes(&m.force)
            .into_iter()
            .take(r.harmonics + 1)
            .collect()
    });
    json!({
        "numeric": cmp.numeric.force_harmonics,
        "hb1": hb1_force.as_ref().map(|f| amplitudes(f)),
        "mhb": mhb_force,
    })
}

/// The force waveforms over one period as `force.csv` (x [m], then n = F/(c û) numeric, HB1,
/// MHB, linear) and as the plot's traces in drawing order: linear, HB1, MHB, numeric.
fn force_table(r: &SteadyStateResult) -> (Csv, [Vec<(f64, f64)>; 4]) {
    let cmp = &r.comparison;
    let num = &cmp.numeric;
    let t0 = num.start.t;
    let mut csv = Csv::new(["x", "numeric", "hb1", "mhb", "linear"]);
    let mut traces: [Vec<(f64, f64)>; 4] = Default::default();
    for (&t, &n) in r.times.iter().zip(&r.force) {
        let x = r.speed * (t - t0);
        let theta = num.omega * t + r.road.phase;
        let hb1 = cmp.hb1.as_ref().map(|h| h.force(theta)).unwrap_or(f64::NAN);
        let mhb = cmp
            .mhb
            .as_ref()
            .map(|m| series(&m.force, theta))
            .unwrap_or(f64::NAN);
        let lin = r
            .linear
            .map(|g| (g * Complex64::from_polar(1.0, theta)).re)
            .unwrap_or(f64::NAN);
        csv.push(vec![x, n, hb1, mhb, lin]);
        for (trace, value) in traces.iter_mut().zip([lin, hb1, mhb, n]) {
            trace.push((x, value));
        }
    }
    (csv, traces)
}

/// The force plot of the paper's Figs 5–6: the exact curve as a wide pale band, the MHB on it,
/// the dashed HB1 on top (each stays visible), and residual panels against the exact curve.
fn force_plot(r: &SteadyStateResult, name: &str, traces: [Vec<(f64, f64)>; 4]) -> LinePlot {
    let g = r.comparison.groups;
    let [lin_t, hb1_t, mhb_t, num_t] = traces;
    let series = |label: String, points, color, width, dashed| Series {
        label,
        points,
        stroke: Stroke {
            color,
            width,
            dashed,
        },
    };
    LinePlot {
        title: format!(
            "{}: normalised tyre force n = F/(c û)  (β={:.3}, ζ={:.3}, r={:.3}, η={:.3})",
            name, g.beta, g.zeta, g.r, g.eta
        ),
        x_label: "x [m]".into(),
        y_label: "n [1]".into(),
        series: vec![
            series(
                "linear (ζ = r = 0)".into(),
                lin_t,
                RGBColor(60, 150, 60),
                1,
                true,
            ),
            series(
                "exact (time domain)".into(),
                num_t,
                RGBColor(185, 185, 185),
                7,
                false,
            ),
            series(
                format!("multi-harmonic HB (H = {})", r.mhb_harmonics),
                mhb_t,
                RGBColor(230, 60, 40),
                2,
                false,
            ),
            series(
                "first-order HB".into(),
                hb1_t,
                RGBColor(31, 119, 220),
                2,
                true,
            ),
        ],
        residuals: Some(Residuals {
            reference: 1,
            compared: vec![3, 2],
            reference_name: "exact".into(),
        }),
        log_y: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use washboard_compute::steady::compare;
    use washboard_harmonic::hb1::QuarterCarGroups;
    use washboard_road::HarmonicRoad;
    use washboard_scenario::SolverSpec;
    use washboard_vehicle::{QuarterCar, Suspension};

    fn car(zeta: f64, cubic: f64) -> QuarterCar {
        QuarterCar {
            mass: 1.0,
            suspension: Suspension {
                stiffness: 1.0,
                damping: 0.2,
                bilinear: zeta,
                friction: 0.0,
                cubic_stiffness: cubic,
            },
        }
    }

    /// A progressive spring (c₃ = 0.3 on the dimensionless car at η = 1.5, û = 1): the MHB
    /// balances the cubic term and converges to the time-domain steady state (the general DOPRI5
    /// path, tight tolerances) as H grows — geometrically for the smooth car, algebraically with
    /// the bilinear kink — and HB1 includes the Duffing term. Before the cubic term was balanced
    /// both were the answers for the car without it (off by ~10 %).
    #[test]
    fn cubic_spring_predictions_converge_to_the_time_domain() {
        let road = HarmonicRoad {
            amplitude: 1.0,
            wavelength: std::f64::consts::TAU,
            phase: 0.0,
        };
        let solver = SolverSpec {
            rtol: 1e-11,
            atol: 1e-13,
            ..SolverSpec::default()
        };
        // (ζ, largest error allowed at H = 16): the time domain's own error at these tolerances
        // is ~1e-9; the bilinear car's MHB error at H = 16 is ~2e-6 (README), kept within 1e-5.
        for (zeta, final_tol) in [(0.0, 1e-8), (0.5, 1e-5)] {
            let c = car(zeta, 0.3);
            let mut errors = Vec::new();
            for h in [1, 4, 8, 16] {
                let cmp = compare(&c, &road, 1.5, 4, h, &solver).unwrap();
                let num = &cmp.numeric;
                let mhb = cmp.mhb.as_ref().unwrap();
                let (_, a1, _) = a0_a1_eps(&mhb.displacement);
                errors.push((a1 - num.a1).abs() / num.a1);
                if h == 1 {
                    let hb1 = cmp.hb1.as_ref().unwrap();
                    let hb1_err = (hb1.a1 - num.a1).abs() / num.a1;
                    let linear = washboard_harmonic::solve_hb1(&QuarterCarGroups {
                        cubic: 0.0,
                        ..cmp.groups
                    })
                    .unwrap();
                    let without = (linear.a1 - num.a1).abs() / num.a1;
                    eprintln!(
                        "ζ = {zeta}: HB1 a1 error {hb1_err:e}, without the cubic term {without:e}"
                    );
                    assert!(
                        hb1_err < 0.1 * without,
                        "ζ = {zeta}: HB1 a1 error {hb1_err:e}, without the cubic term {without:e}"
                    );
                }
            }
            eprintln!("ζ = {zeta}: MHB a1 errors over H = 1, 4, 8, 16: {errors:?}");
            assert!(
                errors.windows(2).all(|w| w[1] < w[0]) && errors[3] < final_tol,
                "ζ = {zeta}: MHB a1 errors over H = 1, 4, 8, 16: {errors:?}"
            );
        }
    }
}
