//! The spectral cascade: the road's harmonics predicted pass by pass under K identical
//! quarter cars, by first-order HB or the multi-harmonic balance.

use super::*;

/// Which harmonic balance drives the spectral cascade.
#[derive(Debug, Clone, PartialEq)]
pub enum HbOrder {
    /// First-order HB ([`solve_hb1`]): the wheel sees only the road's base harmonic; the force
    /// spectrum (harmonics 0..H) is hb1's closed form, scaled to the base amplitude and phase.
    First,
    /// Multi-harmonic balance with these settings (`harmonics` must equal the cascade's):
    /// the whole tracked road spectrum goes into [`MhbSolver`].
    Multi(MhbConfig),
}

/// Input of [`predict_cascade`]. All amplitudes are in units of û, the amplitude that `r` is
/// normalised by (with the default initial road: the initial base amplitude).
#[derive(Debug, Clone, PartialEq)]
pub struct CascadeConfig {
    /// Quarter-car groups; `eta` for the base wavenumber, `r = R/(c û)`.
    pub groups: QuarterCarGroups,
    /// Deformation group `p̂ = p·c` [-]: `Δu = p̂ n` in units of û.
    pub p_hat: f64,
    /// Number of vehicles K.
    pub vehicles: usize,
    /// Tracked harmonics H ≥ 1 of the base wavenumber.
    pub harmonics: usize,
    /// The harmonic balance used for each passage.
    pub order: HbOrder,
    /// Optional factors `f_0..=f_H` of what the wheel sees (length H + 1, index = harmonic): it
    /// sees `f_j U_j` (a contact patch: `sinc(j Ω_w a/2)`; point contact: 1). `None`: all 1.
    pub seen_transfer: Option<Vec<f64>>,
    /// Optional factors `l_0..=l_H` of the load window (length H + 1): the force is spread as
    /// `Δu_j = p̂ l_j N_j` (a patch: its `sinc(j Ω_w a/2)`; point contact: the cell mean
    /// `sinc(j Ω_w Δx/2)`). `None`: the seen factors (a patch, both filters equal).
    pub load_transfer: Option<Vec<f64>>,
    /// Initial road `U_0..=U_H` (length H + 1); `None`: `u0 = cos θ` (U_1 = 1).
    pub initial: Option<Vec<Complex64>>,
}

/// The road after each vehicle of [`predict_cascade`].
#[derive(Debug, Clone, PartialEq)]
pub struct CascadeResult {
    /// K + 1 rows (row 0 the initial road, row k after k vehicles), H columns (harmonic 1..H):
    /// amplitudes `A_j` \[û\] of `u(x) = Σ_j A_j cos(j Ω_w x + φ_j)`.
    pub amplitudes: Vec<Vec<f64>>,
    /// Same shape: phases `φ_j` \[rad\] in (−π, π] (0 where A_j = 0).
    pub phases: Vec<Vec<f64>>,
    /// K + 1 rows of the complex harmonics `U_0..=U_H = A_j e^{iφ_j}` \[û\] (U_0 the mean level).
    pub spectra: Vec<Vec<Complex64>>,
    /// Newton iterations of each passage (0 for first order), length K.
    pub newton_iterations: Vec<usize>,
    /// Per passage: whether the MHB balanced the exact `sgn(x')` (false for first order, for
    /// r = 0, and where it fell back to the regularised friction), length K.
    pub exact_friction: Vec<bool>,
}

/// Per-harmonic factors `0..=h` of `name`: the given ones (length h + 1, finite), or all 1.
fn factors(name: &'static str, given: Option<&[f64]>, h: usize) -> Result<Vec<f64>, HarmonicError> {
    match given {
        Some(f) => {
            check_len(name, f.len(), h + 1)?;
            if let Some(bad) = f.iter().find(|v| !v.is_finite()) {
                return Err(invalid(name, *bad, "factors must be finite"));
            }
            Ok(f.to_vec())
        }
        None => Ok(vec![1.0; h + 1]),
    }
}

/// Spectral pass-by-pass prediction of the road's harmonics under K identical quarter cars.
///
/// Conventions (docs/conventions.md): road `u(x) = Re Σ_j U_j e^{ijΩ_w x}`, the vehicle drives towards +x
/// and is at x at time x/v, so `θ = ητ = Ω_w x`; each passage adds `Δu = p̂·n(θ)` (n < 0 where
/// the wheel presses harder: the road goes down). Each passage is a steady state of the
/// current road, which is rigid during it (paper §1).
///
/// First order: with the base harmonic seen `f_1 U_1 = A e^{iφ}`, the force is
/// `N_j = A Ñ_j(r/A, κ₃A²) e^{ijφ}` — the linear and bilinear terms are homogeneous of degree 1,
/// so only r and the cubic spring rescale ([`QuarterCarGroups::for_amplitude`]). Multi: [`MhbSolver::solve`] on `f_j U_j`, warm-started from the previous
/// passage.
///
/// Errors: invalid inputs; [`HarmonicError::CascadeFailed`] naming the vehicle whose passage
/// had no solution (e.g. the friction sticks once the base amplitude has decayed).
pub fn predict_cascade(config: &CascadeConfig) -> Result<CascadeResult, HarmonicError> {
    let g = config.groups;
    g.validate()?;
    let h = config.harmonics;
    if h == 0 {
        return Err(invalid("harmonics", 0.0, "must be >= 1"));
    }
    if !config.p_hat.is_finite() {
        return Err(invalid("p_hat", config.p_hat, "must be finite"));
    }
    let seen = factors("seen_transfer", config.seen_transfer.as_deref(), h)?;
    let load = match &config.load_transfer {
        Some(_) => factors("load_transfer", config.load_transfer.as_deref(), h)?,
        None => seen.clone(),
    };
    let mut road = match &config.initial {
        Some(u) => {
            check_len("initial", u.len(), h + 1)?;
            u.clone()
        }
        None => {
            let mut u = vec![Complex64::new(0.0, 0.0); h + 1];
            u[1] = Complex64::new(1.0, 0.0);
            u
        }
    };
    let mut solver = match &config.order {
        HbOrder::First => None,
        HbOrder::Multi(mc) => {
            if mc.harmonics != h {
                return Err(HarmonicError::LengthMismatch {
                    what: "order.harmonics",
                    expected: h,
                    got: mc.harmonics,
                });
            }
            Some(MhbSolver::new(mc.clone())?)
        }
    };
    let mut spectra = Vec::with_capacity(config.vehicles + 1);
    spectra.push(road.clone());
    let mut newton_iterations = Vec::with_capacity(config.vehicles);
    let mut exact_friction = Vec::with_capacity(config.vehicles);
    let mut previous: Option<Vec<Complex64>> = None;
    for vehicle in 1..=config.vehicles {
        let fail = |e: HarmonicError| HarmonicError::CascadeFailed {
            vehicle,
            source: Box::new(e),
        };
        let seen: Vec<Complex64> = road.iter().zip(&seen).map(|(u, f)| u * *f).collect();
        let force = match solver.as_mut() {
            None => {
                newton_iterations.push(0);
                exact_friction.push(false);
                first_order_force(&g, seen[1], h).map_err(fail)?
            }
            Some(s) => {
                let sol = s.solve(&g, &seen, previous.as_deref()).map_err(fail)?;
                newton_iterations.push(sol.stats.iterations);
                exact_friction.push(sol.stats.exact_friction);
                previous = Some(sol.displacement);
                sol.force
            }
        };
        for ((u, n), f) in road.iter_mut().zip(&force).zip(&load) {
            *u += *n * (config.p_hat * f);
        }
        spectra.push(road.clone());
    }
    let amplitudes = spectra
        .iter()
        .map(|row| row[1..].iter().map(|c| c.norm()).collect())
        .collect();
    let phases = spectra
        .iter()
        .map(|row| row[1..].iter().map(|c| c.arg()).collect())
        .collect();
    Ok(CascadeResult {
        amplitudes,
        phases,
        spectra,
        newton_iterations,
        exact_friction,
    })
}

/// hb1 force harmonics 0..=h for the base road harmonic `u1 = A e^{iφ}` (zero road: zero force).
fn first_order_force(
    g: &QuarterCarGroups,
    u1: Complex64,
    h: usize,
) -> Result<Vec<Complex64>, HarmonicError> {
    let amp = u1.norm();
    if amp == 0.0 {
        return Ok(vec![Complex64::new(0.0, 0.0); h + 1]);
    }
    let s = solve_hb1(&g.for_amplitude(amp))?;
    let phi = u1.arg();
    Ok(s.force_harmonics(h)
        .into_iter()
        .enumerate()
        .map(|(j, n)| n * Complex64::from_polar(amp, j as f64 * phi))
        .collect())
}
