//! The `stability` study's plan: the speeds and wavelengths it scans, and the linear theory of a
//! pass ([`crate::pass_theory`]) it evaluates at each of them — each traffic class's linear
//! part, share and contact length, the law's factor p, the ring's spacing and the road laws.
//!
//! **Assumptions** (each stated where a user meets it, in docs/numerics.md):
//! - a flat road: a mode's growth is the linear theory's about the flat, unsettled road, so the
//!   vehicle's linear part governs (ζ, R, cubic terms dropped; a warning says so where the
//!   vehicle has them), a fresh road has decay and hardening factor 1, and the slope limit
//!   (`repose_angle`), which acts only on slopes steeper than tan θ_r, never acts;
//! - every traffic class drives at each scanned speed (a speed limit for the whole fleet); a
//!   fleet's factor is the share-weighted geometric mean of the classes' factors
//!   ([`PassTheory::growth`]);
//! - the linear law Δu = −p·N (the power law has no per-mode factor: refused here).

use crate::linear_p;
use crate::multipass::linear_part;
use crate::pass_theory::{PassTheory, TheoryClass};
use crate::road_laws::RoadLaws;
use washboard_error::{Error, ScenarioError};
use washboard_harmonic::linear::LinearVehicle;
use washboard_scenario::Scenario;
use washboard_scenario::stability::StabilitySpec;

/// One vehicle class of the study (the scenario's vehicle alone without traffic).
#[derive(Debug, Clone)]
pub struct StabilityClass {
    /// The class's name (empty for a single vehicle).
    pub name: String,
    /// Its share of the passes [-].
    pub share: f64,
    /// Its linear part.
    pub linear: LinearVehicle,
    /// Its contact length a [m] (0: point contact).
    pub contact_length: f64,
    /// Its transport's `κ(C_rr − τ)` [m²/N] per pass (its own traction, if it has one).
    pub transport: f64,
    /// Its rigid wheel's shifted deposit per pass `E = p·m g·R_Δ` [m²] under the total load
    /// (0: the patch, or the dynamic load).
    pub envelope: f64,
}

/// Everything a `stability` study runs on.
#[derive(Debug, Clone)]
pub struct StabilityPlan {
    /// The scanned speeds [m/s], increasing.
    pub speeds: Vec<f64>,
    /// The scanned wavelengths [m], increasing.
    pub wavelengths: Vec<f64>,
    /// True when the wavelengths are the ring's modes L/j (j = 1..=N/2).
    pub ring_modes: bool,
    /// The ring's length L [m] (its longest mode).
    pub ring_length: f64,
    /// The classes.
    pub classes: Vec<StabilityClass>,
    /// The law's factor p [m/N].
    pub p: f64,
    /// The ring's sample spacing Δx [m] (the cell of point contact's load window).
    pub spacing: f64,
    /// The road laws (the relaxation enters the theory; the transport per class).
    pub laws: RoadLaws,
    /// What the study's assumptions drop from this scenario (printed and in the summary).
    pub warnings: Vec<String>,
}

fn invalid(path: &str, message: impl Into<String>) -> Error {
    Error::Invalid(ScenarioError::new(path, message))
}

impl StabilityPlan {
    /// Resolves the study `spec` of the validated scenario `s`.
    ///
    /// # Errors
    /// The power law (no per-mode factor), a vehicle without a linear part (named with its
    /// class), invalid road laws.
    pub fn new(s: &Scenario, spec: &StabilitySpec) -> Result<Self, Error> {
        let p = linear_p(s)?;
        let laws = RoadLaws::new(&s.deposition.laws, s.deposition.load)?;
        let mut warnings = Vec::new();
        let classes = match &s.traffic {
            None => vec![class(s, String::new(), 1.0, "vehicle", &mut warnings)?],
            Some(t) => t
                .classes
                .iter()
                .enumerate()
                .map(|(i, c)| {
                    let one =
                        washboard_scenario::traffic::class_scenario(s, i, c.speed.reference());
                    let path = format!("traffic.classes[{i}].vehicle");
                    class(&one, c.name.clone(), c.share, &path, &mut warnings)
                })
                .collect::<Result<_, _>>()?,
        };
        let spacing = s.road.spacing();
        let samples = s.road.samples();
        let ring_length = spacing * samples as f64;
        let (wavelengths, ring_modes) = match spec.wavelengths {
            Some(band) => (band.geometric(), false),
            // Bins N/2 down to 1: the wavelengths L/j in increasing order (L/j, not 2π/k_j,
            // so that a mode's wavelength reads as the ring's length over its index).
            None => (
                (1..=samples / 2)
                    .rev()
                    .map(|j| ring_length / j as f64)
                    .collect(),
                true,
            ),
        };
        if wavelengths.is_empty() {
            return Err(invalid(
                "road",
                format!("a ring of {samples} samples resolves no mode"),
            ));
        }
        Ok(Self {
            speeds: spec.speed.linear(),
            wavelengths,
            ring_modes,
            ring_length,
            classes,
            p,
            spacing,
            laws,
            warnings,
        })
    }

    /// The linear theory of one pass with every class at `speed` [m/s].
    pub fn theory(&self, speed: f64) -> PassTheory<'_> {
        PassTheory {
            classes: self
                .classes
                .iter()
                .map(|c| TheoryClass {
                    name: &c.name,
                    share: c.share,
                    linear: &c.linear,
                    speed,
                    contact_length: c.contact_length,
                    transport: c.transport,
                    envelope: c.envelope,
                })
                .collect(),
            p: self.p,
            spacing: self.spacing,
            diffusivity: 0.0,
        }
        .with_diffusivity(self.laws.diffusivity)
    }
}

/// One class of the study from its one-vehicle scenario `one` (its vehicle, its traction).
fn class(
    one: &Scenario,
    name: String,
    share: f64,
    path: &str,
    warnings: &mut Vec<String>,
) -> Result<StabilityClass, Error> {
    let vehicle = &one.vehicle;
    let laws = RoadLaws::new(&one.deposition.laws, one.deposition.load)?;
    let (_, envelope) = crate::rigid_wheel::rigid_wheel_of(one, vehicle.mass() * one.gravity, 1)?;
    let linear = linear_part(vehicle).map_err(|e| invalid(path, e.to_string()))?;
    if !vehicle.is_linear() {
        warnings.push(format!(
            "{path}: the stability of a flat road uses the suspension's linear part (bilinear, friction and cubic terms dropped)"
        ));
    }
    Ok(StabilityClass {
        name,
        share,
        linear,
        contact_length: vehicle.contact_length(),
        transport: laws.transport.map_or(0.0, |t| t.flux_per_load()),
        envelope,
    })
}
