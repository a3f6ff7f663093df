//! What a mixed-traffic campaign reports beside the one-vehicle result: the classes, the
//! sequence driven, and the linear cascade predicted for that sequence.
//!
//! **Prediction.** A linear vehicle maps the road's harmonic j, `U_j`, to
//! `(1 + p G(v, jΩ_w) T(jΩ_w)) U_j` in one pass (G the passage gain, T the per-pass transfer of
//! `washboard_plan::pass_theory`: `sinc²(k a/2)` for a patch, `sinc(k Δx/2)` for point contact):
//! for a sequence of vehicles the prediction after k passes is the product of the
//! factors of passes 1..k, each with its class's vehicle, patch and the pass's speed. It assumes
//! every class linear and the linear law Δu = p·N; the first- and multi-harmonic balance
//! cascades assume one quarter car at one speed and are left out for traffic (with the reason).

use super::{Prediction, PredictionError};
use num_complex::Complex64;
use washboard_plan::traffic::{Draw, FleetPlan};
use washboard_plan::{MultipassPlan, TheoryError};
use washboard_spectrum::Harmonic;

/// One class as the summary reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassSummary {
    /// Its name.
    pub name: String,
    /// Its share (normalised).
    pub share: f64,
    /// Passes it drove.
    pub passes: usize,
}

/// The traffic of a finished campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct TrafficResult {
    /// Seed of the draws.
    pub seed: u64,
    /// `random` or `cyclic`.
    pub order: &'static str,
    /// The classes, in the scenario's order.
    pub classes: Vec<ClassSummary>,
    /// Class and speed of each pass driven (`sequence[k − 1]` for vehicle k).
    pub sequence: Vec<Draw>,
    /// True for one class at one fixed speed (one vehicle: its own predictions and short-wave
    /// report hold).
    pub one_vehicle: bool,
}

impl TrafficResult {
    /// The class name of vehicle k (1-based).
    pub fn class_name(&self, vehicle: usize) -> &str {
        &self.classes[self.sequence[vehicle - 1].class].name
    }
}

/// The traffic of the first `vehicles` passes of `fleet`.
pub fn summary(fleet: &FleetPlan, vehicles: usize) -> TrafficResult {
    let sequence = fleet.sequence[..vehicles].to_vec();
    let classes = fleet
        .classes
        .iter()
        .enumerate()
        .map(|(i, c)| ClassSummary {
            name: c.name.clone(),
            share: c.share,
            passes: sequence.iter().filter(|d| d.class == i).count(),
        })
        .collect();
    TrafficResult {
        seed: fleet.seed,
        order: fleet.order.name(),
        classes,
        sequence,
        one_vehicle: fleet.is_one_vehicle(),
    }
}

/// The linear cascade of the sequence driven (module docs), or why there is none.
fn linear(
    plan: &MultipassPlan,
    fleet: &FleetPlan,
    p: f64,
    initial: &[Harmonic],
    vehicles: usize,
) -> Result<washboard_harmonic::CascadeTables, PredictionError> {
    if let Some(c) = fleet.classes.iter().find(|c| !c.vehicle.is_linear()) {
        return Err(PredictionError::NonlinearClass {
            name: c.name.clone(),
        });
    }
    let harmonics = initial.len();
    let omega_w = plan.ring.wavenumber();
    let base = initial[0].amplitude;
    if plan.laws.hardening.is_some() {
        return Err(PredictionError::Hardening);
    }
    // With relaxation and transport: each pass's factor of the pass theory (slope limit
    // assumed inactive).
    let theory = fleet
        .theory(p, plan.ring.spacing())?
        .with_diffusivity(plan.laws.diffusivity);
    // Per class and harmonic the factor 1 + z at a fixed speed (computed once).
    let mut fixed: Vec<Option<Vec<Complex64>>> = Vec::with_capacity(fleet.classes.len());
    let factor = |class: usize, speed: f64, j: usize| -> Result<Complex64, TheoryError> {
        theory
            .factor_at(class, speed, j as f64 * omega_w)
            .map_err(|e| e.at_speed(speed))
    };
    for (i, c) in fleet.classes.iter().enumerate() {
        fixed.push(if c.speed.is_fixed() {
            let v = c.speed.reference();
            Some(
                (1..=harmonics)
                    .map(|j| factor(i, v, j))
                    .collect::<Result<_, _>>()?,
            )
        } else {
            None
        });
    }
    let mut u: Vec<Complex64> = initial.iter().map(|h| h.coefficient).collect();
    let row = |u: &[Complex64]| -> (Vec<f64>, Vec<f64>) {
        (
            u.iter().map(|c| 2.0 * c.norm() / base).collect(),
            u.iter().map(|c| c.arg()).collect(),
        )
    };
    let (mut amps, mut phases) = (Vec::with_capacity(vehicles + 1), Vec::new());
    let (a, ph) = row(&u);
    amps.push(a);
    phases.push(ph);
    for draw in &fleet.sequence[..vehicles] {
        for (j, uj) in u.iter_mut().enumerate() {
            *uj *= match &fixed[draw.class] {
                Some(f) => f[j],
                None => factor(draw.class, draw.speed, j + 1)?,
            };
        }
        let (a, ph) = row(&u);
        amps.push(a);
        phases.push(ph);
    }
    Ok((amps, phases))
}

/// The predictions of a traffic campaign (module docs).
pub fn predictions(
    plan: &MultipassPlan,
    fleet: &FleetPlan,
    initial: &[Harmonic],
    vehicles: usize,
) -> Vec<Prediction> {
    let Some(p) = plan.linear_p else {
        return vec![Prediction {
            name: "linear",
            result: Err(PredictionError::PowerLaw),
        }];
    };
    vec![
        Prediction {
            name: "linear",
            result: linear(plan, fleet, p, initial, vehicles),
        },
        Prediction {
            name: "hb1",
            result: Err(PredictionError::OneVehicleOnly),
        },
    ]
}
