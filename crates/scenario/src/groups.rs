//! The dimensionless groups of docs/conventions.md, and their inverse: setting one group
//! on a scenario's vehicle or speed (what a `map` study varies).
//!
//! Quarter car (paper §3): `ω0² = c/m`, `beta = d/(m ω0)`, `zeta`, `r = R/(c û)`,
//! `eta = v Ω_w/ω0`, `p_hat = p·c`; also `beta_hat = 2β` (the half car's `2κβ` with `κ = ω0`,
//! `β = d/c`), the damping group a quarter-car map varies.
//!
//! Half car (paper §2): `κ² = c_f/m`, `β = d_f/c_f` (= `d_r/c_r` required; otherwise both are
//! reported as `beta_hat_front`, `beta_hat_rear` and `beta_hat` is `null`), `beta_hat = 2κβ`,
//! `eta = vΩ_w/(2κ)`, `mu = J/(m s_f²)`, `xi = c_r/c_f`, `gamma = s_r/s_f`, `p_hat = p·c_f`,
//! `kappa` [rad/s] and `wheelbase_phase = Ω_w (s_f + s_r)` [rad], which the paper leaves unstated
//! but V depends on.
//!
//! `p_hat` for the power law `Δu = p·sgn(N)|N|^k` is `p c^k û^(k−1)` (the normalised road change
//! per normalised force `n = N/(c û)`), `null` where û is unknown. Non-finite values are `null`.
//!
//! The inverse ([`set_group`]): `eta` sets the speed, `mu` the inertia, `xi` the rear stiffness
//! (rear `d_r/c_r` kept), `gamma` the rear distance (so the wheelbase phase moves with it), and
//! `beta_hat` both dampings with `d/c` equal. No group changes `m`, `c_f` or `s_f`, so the
//! groups commute (to round-off: `d_r` may differ in the last bit): a map's result does not depend
//! on the order its two axes are set.

use crate::{DeformationSpec, MapGroup, QuarterGroup, Scenario, VehicleSpec};
use serde_json::{Map, Value};
use washboard_error::ScenarioError;
use washboard_road::HarmonicRoad;
use washboard_vehicle::QuarterCar;

/// Relative tolerance for `d_r/c_r = d_f/c_f`: a few ulps of the divisions that give them.
const RATIO_TOL: f64 = 1e-12;

/// The quarter car's groups (NaN where a value is unknown, e.g. `r` without an amplitude).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCarGroups {
    /// β = d/(m ω0) [-].
    pub beta: f64,
    /// ζ [-].
    pub zeta: f64,
    /// r = R/(c û) [-].
    pub r: f64,
    /// η = v Ω_w/ω0 [-].
    pub eta: f64,
    /// p̂ [-].
    pub p_hat: f64,
    /// β̂ = 2β [-].
    pub beta_hat: f64,
    /// ω0 = √(c/m) [rad/s].
    pub omega0: f64,
}

/// The half car's groups (NaN where a value is unknown).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfCarGroups {
    /// η = v Ω_w/(2κ) [-].
    pub eta: f64,
    /// μ = J/(m s_f²) [-].
    pub mu: f64,
    /// ξ = c_r/c_f [-].
    pub xi: f64,
    /// γ = s_r/s_f [-].
    pub gamma: f64,
    /// β̂ = 2κβ [-]; NaN when `d_f/c_f ≠ d_r/c_r` (then the two below are set).
    pub beta_hat: f64,
    /// `2κ d_f/c_f` and `2κ d_r/c_r` where they differ.
    pub beta_hat_axles: Option<(f64, f64)>,
    /// p̂ = p c_f [-].
    pub p_hat: f64,
    /// κ = √(c_f/m) [rad/s].
    pub kappa: f64,
    /// Ω_w (s_f + s_r) [rad].
    pub wheelbase_phase: f64,
}

/// A scenario's dimensionless groups, typed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Groups {
    /// Quarter-car groups.
    QuarterCar(QuarterCarGroups),
    /// Half-car groups.
    HalfCar(HalfCarGroups),
}

impl Groups {
    /// The groups of `scenario` (see the module docs).
    pub fn of(scenario: &Scenario) -> Self {
        let wavenumber = scenario.road.wavenumber();
        let amplitude = scenario.road.profile.amplitude();
        match &scenario.vehicle {
            VehicleSpec::QuarterCar { car, .. } => {
                let s = &car.suspension;
                let omega0 = (s.stiffness / car.mass).sqrt();
                let beta = s.damping / (car.mass * omega0);
                Groups::QuarterCar(QuarterCarGroups {
                    beta,
                    zeta: s.bilinear,
                    r: amplitude.map_or(f64::NAN, |u| s.friction / (s.stiffness * u)),
                    eta: scenario.speed * wavenumber / omega0,
                    p_hat: p_hat(&scenario.deformation, s.stiffness, amplitude),
                    beta_hat: 2.0 * beta,
                    omega0,
                })
            }
            VehicleSpec::HalfCar { car, .. } => {
                let (f, r) = (&car.front.suspension, &car.rear.suspension);
                let kappa = (f.stiffness / car.mass).sqrt();
                let beta_f = f.damping / f.stiffness;
                let beta_r = r.damping / r.stiffness;
                let equal = (beta_f - beta_r).abs() <= RATIO_TOL * beta_f.abs().max(beta_r.abs());
                Groups::HalfCar(HalfCarGroups {
                    eta: scenario.speed * wavenumber / (2.0 * kappa),
                    mu: car.inertia / (car.mass * car.front.distance.powi(2)),
                    xi: r.stiffness / f.stiffness,
                    gamma: car.rear.distance / car.front.distance,
                    beta_hat: if equal {
                        2.0 * kappa * beta_f
                    } else {
                        f64::NAN
                    },
                    beta_hat_axles: (!equal)
                        .then_some((2.0 * kappa * beta_f, 2.0 * kappa * beta_r)),
                    p_hat: p_hat(&scenario.deformation, f.stiffness, amplitude),
                    kappa,
                    wheelbase_phase: wavenumber * car.wheelbase(),
                })
            }
        }
    }

    /// The groups as the JSON object of `summary.json` and `check` (non-finite values `null`).
    pub fn to_json(&self) -> Value {
        let mut g = Map::new();
        let mut put = |k: &str, v: f64| {
            g.insert(k.to_string(), Value::from(v));
        };
        match self {
            Groups::QuarterCar(q) => {
                put("beta", q.beta);
                put("zeta", q.zeta);
                put("r", q.r);
                put("eta", q.eta);
                put("p_hat", q.p_hat);
                put("beta_hat", q.beta_hat);
                put("omega0", q.omega0);
            }
            Groups::HalfCar(h) => {
                put("eta", h.eta);
                put("mu", h.mu);
                put("xi", h.xi);
                put("gamma", h.gamma);
                put("beta_hat", h.beta_hat);
                if let Some((front, rear)) = h.beta_hat_axles {
                    put("beta_hat_front", front);
                    put("beta_hat_rear", rear);
                }
                put("p_hat", h.p_hat);
                put("kappa", h.kappa);
                put("wheelbase_phase", h.wheelbase_phase);
            }
        }
        Value::Object(g)
    }
}

/// The scenario's dimensionless groups as a JSON object (see the module docs for the keys).
pub fn dimensionless_groups(scenario: &Scenario) -> Value {
    Groups::of(scenario).to_json()
}

fn p_hat(law: &DeformationSpec, stiffness: f64, amplitude: Option<f64>) -> f64 {
    match *law {
        DeformationSpec::Linear { p } => p * stiffness,
        DeformationSpec::Power { p, exponent } => amplitude.map_or(f64::NAN, |u| {
            p * stiffness.powf(exponent) * u.powf(exponent - 1.0)
        }),
    }
}

/// The part of a scenario that a map's groups act on: the vehicle, the speed v [m/s] and the road
/// wavenumber Ω_w [rad/m] (which no group changes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// The vehicle.
    pub vehicle: VehicleSpec,
    /// Speed v [m/s].
    pub speed: f64,
    /// Road base wavenumber Ω_w = 2π/λ [rad/m].
    pub wavenumber: f64,
}

impl OperatingPoint {
    /// The scenario's vehicle, speed and base wavenumber.
    pub fn of(scenario: &Scenario) -> Self {
        Self {
            vehicle: scenario.vehicle,
            speed: scenario.speed,
            wavenumber: scenario.road.wavenumber(),
        }
    }
}

/// The paper's symbol of a group, for plot axes (`η`, `μ`, `ξ`, `γ`, `β̂`).
pub fn symbol(group: MapGroup) -> &'static str {
    match group {
        MapGroup::Eta => "η",
        MapGroup::Mu => "μ",
        MapGroup::Xi => "ξ",
        MapGroup::Gamma => "γ",
        MapGroup::BetaHat => "β̂",
    }
}

/// The group's key in `groups` and in `map.csv` (`eta`, `mu`, `xi`, `gamma`, `beta_hat`).
pub fn key(group: MapGroup) -> &'static str {
    match group {
        MapGroup::Eta => "eta",
        MapGroup::Mu => "mu",
        MapGroup::Xi => "xi",
        MapGroup::Gamma => "gamma",
        MapGroup::BetaHat => "beta_hat",
    }
}

/// A quarter-car group's key in `summary.json` and `validation.csv` (`eta`, `beta`, `zeta`, `r`).
pub fn quarter_key(group: QuarterGroup) -> &'static str {
    match group {
        QuarterGroup::Eta => "eta",
        QuarterGroup::Beta => "beta",
        QuarterGroup::Zeta => "zeta",
        QuarterGroup::R => "r",
    }
}

/// The paper's symbol of a quarter-car group, for plot axes.
pub fn quarter_symbol(group: QuarterGroup) -> &'static str {
    match group {
        QuarterGroup::Eta => "η",
        QuarterGroup::Beta => "β",
        QuarterGroup::Zeta => "ζ",
        QuarterGroup::R => "r",
    }
}

fn bad(path: &str, group: MapGroup, value: f64, why: &str) -> ScenarioError {
    ScenarioError::new(path, format!("setting {} = {value}: {why}", key(group)))
}

/// Sets dimensionless `group` to `value` on `point` (see the module docs for which parameter
/// each group moves). Errors name the parameter that would become invalid: a negative or
/// non-finite value, a group a quarter car does not have (`mu`, `xi`, `gamma`), or a base vehicle
/// whose reference values make the group undefined (`s_f = 0`, `c_f = 0`).
pub fn set_group(
    point: &mut OperatingPoint,
    group: MapGroup,
    value: f64,
) -> Result<(), ScenarioError> {
    if !(value.is_finite() && value >= 0.0) {
        return Err(bad(
            "study",
            group,
            value,
            "a group value must be finite and >= 0",
        ));
    }
    let k = point.wavenumber;
    match (&mut point.vehicle, group) {
        (VehicleSpec::QuarterCar { car, .. }, MapGroup::Eta) => {
            let omega0 = car.natural_frequency();
            point.speed = value * omega0 / k;
        }
        (VehicleSpec::QuarterCar { car, .. }, MapGroup::BetaHat) => {
            // β = d/(m ω0) = β̂/2.
            car.suspension.damping = 0.5 * value * car.mass * car.natural_frequency();
        }
        (VehicleSpec::QuarterCar { .. }, _) => {
            return Err(bad(
                "vehicle.type",
                group,
                value,
                "a quarter car has only eta and beta_hat",
            ));
        }
        (VehicleSpec::HalfCar { car, .. }, g) => {
            let c_f = car.front.suspension.stiffness;
            if !(c_f > 0.0 && car.front.distance > 0.0) {
                return Err(bad(
                    "vehicle.front",
                    g,
                    value,
                    "the half-car groups need c_f > 0 and s_f > 0",
                ));
            }
            let kappa = (c_f / car.mass).sqrt();
            match g {
                MapGroup::Eta => point.speed = value * 2.0 * kappa / k,
                MapGroup::Mu => car.inertia = value * car.mass * car.front.distance.powi(2),
                MapGroup::Xi => {
                    let rear = &mut car.rear.suspension;
                    let ratio = if rear.stiffness > 0.0 {
                        rear.damping / rear.stiffness
                    } else {
                        car.front.suspension.damping / c_f
                    };
                    rear.stiffness = value * c_f;
                    rear.damping = ratio * rear.stiffness;
                }
                MapGroup::Gamma => car.rear.distance = value * car.front.distance,
                MapGroup::BetaHat => {
                    let beta = value / (2.0 * kappa);
                    car.front.suspension.damping = beta * c_f;
                    car.rear.suspension.damping = beta * car.rear.suspension.stiffness;
                }
            }
        }
    }
    Ok(())
}

/// Sets `group` to `value` on a whole scenario (its vehicle and speed), as [`set_group`] does.
pub fn set_scenario_group(
    scenario: &mut Scenario,
    group: MapGroup,
    value: f64,
) -> Result<(), ScenarioError> {
    let mut point = OperatingPoint::of(scenario);
    set_group(&mut point, group, value)?;
    scenario.vehicle = point.vehicle;
    scenario.speed = point.speed;
    Ok(())
}

/// Sets dimensionless `group` to `value` on a quarter car at `speed` v [m/s] on `road` (see the
/// `hb_validation` study for which parameter each group moves: η the speed, β the damping, ζ
/// the bilinear ratio, r the friction force).
///
/// # Errors
/// A value outside the group's domain (η > 0; β, r ≥ 0; |ζ| ≤ 1; all finite), or a car without
/// positive mass and stiffness.
pub fn set_quarter_group(
    car: &mut QuarterCar,
    speed: &mut f64,
    road: &HarmonicRoad,
    group: QuarterGroup,
    value: f64,
) -> Result<(), ScenarioError> {
    let s = &mut car.suspension;
    if !(car.mass > 0.0 && s.stiffness > 0.0) {
        return Err(ScenarioError::new(
            "vehicle",
            "the groups need mass > 0 and stiffness > 0",
        ));
    }
    let ok = value.is_finite()
        && match group {
            QuarterGroup::Eta => value > 0.0,
            QuarterGroup::Beta | QuarterGroup::R => value >= 0.0,
            QuarterGroup::Zeta => value.abs() <= 1.0,
        };
    if !ok {
        let key = match group {
            QuarterGroup::Eta => "eta",
            QuarterGroup::Beta => "beta",
            QuarterGroup::Zeta => "zeta",
            QuarterGroup::R => "r",
        };
        return Err(ScenarioError::new(
            "study",
            format!("{key} = {value} is outside its domain (eta > 0; beta, r >= 0; |zeta| <= 1)"),
        ));
    }
    let omega0 = (s.stiffness / car.mass).sqrt();
    match group {
        QuarterGroup::Eta => *speed = value * omega0 / road.wavenumber(),
        QuarterGroup::Beta => s.damping = value * car.mass * omega0,
        QuarterGroup::Zeta => s.bilinear = value,
        QuarterGroup::R => s.friction = value * s.stiffness * road.amplitude,
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::from_value;
    use serde_json::json;

    fn half_car_scenario(dr: f64) -> Scenario {
        from_value(
            json!({
                "vehicle": { "type": "half_car", "mass": 700.0, "inertia": 1000.0,
                    "front": { "distance": 1.2, "suspension": { "stiffness": 25000.0, "damping": 2000.0 } },
                    "rear": { "distance": 1.4, "suspension": { "stiffness": 22000.0, "damping": dr } } },
                "road": { "profile": { "type": "harmonic", "wavelength": 4.0, "amplitude": 0.01 },
                    "ring_wavelengths": 1, "samples_per_wavelength": 64 },
                "speed": 10.0,
                "deformation": { "law": "linear", "p": 2e-5 },
                "study": { "type": "amplification" }
            }),
            "t",
        )
        .unwrap()
    }

    const ALL: [MapGroup; 5] = [
        MapGroup::Eta,
        MapGroup::Mu,
        MapGroup::Xi,
        MapGroup::Gamma,
        MapGroup::BetaHat,
    ];

    /// Setting a group and reading the groups back returns the value (round-off only: a few
    /// operations each way, 1e-12 relative) and leaves the other groups unchanged.
    #[test]
    fn set_then_read_back_round_trips() {
        let base = half_car_scenario(2000.0 * 22.0 / 25.0);
        let before = dimensionless_groups(&base);
        for g in ALL {
            for value in [0.3, 1.0, 1.7] {
                let mut s = base.clone();
                set_scenario_group(&mut s, g, value).unwrap();
                let after = dimensionless_groups(&s);
                let got = after[key(g)].as_f64().unwrap();
                assert!(
                    (got - value).abs() < 1e-12 * value,
                    "{}: {got} vs {value}",
                    key(g)
                );
                for other in ALL.iter().filter(|o| **o != g) {
                    let (a, b) = (after[key(*other)].as_f64(), before[key(*other)].as_f64());
                    let same = (a.unwrap() - b.unwrap()).abs() <= 1e-12 * b.unwrap().abs();
                    assert!(same, "{} moved {}", key(g), key(*other));
                }
            }
        }
    }

    /// No group moves m, c_f or s_f, so setting two groups commutes, to round-off (`d_r` is
    /// `ratio·c_r` one way and `β·c_r` the other: 1 ulp; 1e-14 relative allows a few).
    #[test]
    fn groups_commute() {
        let base = OperatingPoint::of(&half_car_scenario(1760.0));
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * a.abs().max(b.abs());
        for a in ALL {
            for b in ALL.iter().copied().filter(|b| *b != a) {
                let (mut p, mut q) = (base, base);
                set_group(&mut p, a, 0.8).unwrap();
                set_group(&mut p, b, 1.3).unwrap();
                set_group(&mut q, b, 1.3).unwrap();
                set_group(&mut q, a, 0.8).unwrap();
                let (VehicleSpec::HalfCar { car: x, .. }, VehicleSpec::HalfCar { car: y, .. }) =
                    (p.vehicle, q.vehicle)
                else {
                    panic!("half car expected")
                };
                let pairs = [
                    (p.speed, q.speed),
                    (x.inertia, y.inertia),
                    (x.rear.distance, y.rear.distance),
                    (x.rear.suspension.stiffness, y.rear.suspension.stiffness),
                    (x.rear.suspension.damping, y.rear.suspension.damping),
                    (x.front.suspension.damping, y.front.suspension.damping),
                ];
                assert!(
                    pairs.iter().all(|(u, v)| close(*u, *v)),
                    "{} then {}",
                    key(a),
                    key(b)
                );
            }
        }
    }

    #[test]
    fn unequal_damping_ratios_report_both() {
        let g = dimensionless_groups(&half_car_scenario(1000.0));
        assert!(g["beta_hat"].is_null());
        let kappa = (25000.0f64 / 700.0).sqrt();
        let front = g["beta_hat_front"].as_f64().unwrap();
        assert!((front - 2.0 * kappa * 2000.0 / 25000.0).abs() < 1e-14);
        assert!(g["beta_hat_rear"].as_f64().is_some());
    }

    #[test]
    fn bad_values_are_errors() {
        let mut p = OperatingPoint::of(&half_car_scenario(1760.0));
        assert!(set_group(&mut p, MapGroup::Mu, -1.0).is_err());
        assert!(set_group(&mut p, MapGroup::Eta, f64::NAN).is_err());
    }
}
