//! The plan of a mixed-traffic campaign: per class its contact patch and passage, and the
//! vehicle sequence (which class, at which speed, each pass), fixed before the first pass.
//!
//! # Determinism
//! Pass k (1-based) draws from its own stream: `ChaCha8Rng::seed_from_u64(seed)` with
//! `set_stream(k)`, so its draws are a function of `(seed, k)` alone — the same on every
//! platform, thread count and re-run, and the same prefix whatever `study.vehicles` is (a
//! resumed run with more vehicles regenerates the passes it already drove bit for bit; the
//! checkpoint needs no generator position). In each pass, in this order:
//! 1. `order: random`: one uniform u on (0, 1) picks the first class whose cumulative share
//!    exceeds u (shares normalised by their sum, in the scenario's order);
//! 2. the speed: none for a fixed speed; `uniform`: `min + (max − min)·u`; `normal`: Marsaglia's
//!    polar method (pairs u₁, u₂ on (−1, 1) until `s = u₁² + u₂²` lies in (0, 1); the first
//!    normal `u₁ √(−2 ln s / s)` only), repeated until `mean + std·z` lies in [min, max]
//!    (rejection: exactly the normal truncated to [min, max]; the scenario check guarantees the
//!    interval holds at least 10⁻³ of the mass, and [`MAX_REJECTIONS`] bounds the loop).
//!
//! A uniform is `(⌊r/2¹¹⌋ + ½)·2⁻⁵³` of the raw `u64` r; `ln` is [`crate::detmath::ln`]
//! (basic IEEE operations only) and `sqrt` is correctly rounded, so the speeds are bit-identical
//! on every platform.
//!
//! # Cyclic order
//! Largest deficit first (a Bresenham-like apportionment): pass n takes the class i with the
//! largest `n·sᵢ − cᵢ`, cᵢ its passes among the first n − 1 (ties, to [`CYCLIC_TIE`]: the first
//! class). Every
//! deficit stays above −1 (the chosen one had the largest, at least 1/m of the sum 1, before
//! losing 1), so `cᵢ(n) < n·sᵢ + 1`: when all `D·sᵢ` are whole (shares 0.7/0.2/0.1, D = 10),
//! `cᵢ(D) ≤ D·sᵢ` with the counts summing to D gives `cᵢ(D) = D·sᵢ` exactly, the deficits
//! return to 0 and the pattern repeats with period D.

use crate::TheoryError;
use crate::pass_theory::{PassTheory, TheoryClass};
use crate::road_laws::RoadLaws;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};
use washboard_error::{Error, ScenarioError};
use washboard_harmonic::linear::LinearVehicle;
use washboard_passage::{DriverChoice, Passage, PassageConfig, Vehicle};
use washboard_road::{ContactPatch, RigidWheel};
use washboard_scenario::traffic::{
    SpeedSpec, TrafficOrder, TrafficSpec, class_scenario, under_class,
};
use washboard_scenario::{Scenario, VehicleSpec};

/// Most rejected normal draws for one speed before the campaign gives up (the interval holds
/// at least 10⁻³ of the mass, so the chance of reaching this is below e⁻¹⁰⁰⁰).
pub const MAX_REJECTIONS: usize = 1_000_000;

/// Deficits closer than this count as equal in the cyclic order (the rounding of `n·sᵢ` for
/// n ≤ 10⁵ passes is below 10⁻¹¹; a deficit never comes closer than 1/D to another one that is
/// not equal in exact arithmetic, for any cycle D below 10⁹).
pub const CYCLIC_TIE: f64 = 1e-9;

/// One pass of the sequence: its class and speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draw {
    /// Index of the class in the scenario's `traffic.classes`.
    pub class: usize,
    /// Speed [m/s].
    pub speed: f64,
}

/// One class, planned.
#[derive(Clone)]
pub struct ClassPlan {
    /// Its name.
    pub name: String,
    /// Its share, normalised by the sum of the shares.
    pub share: f64,
    /// The vehicle.
    pub vehicle: VehicleSpec,
    /// Its speed law.
    pub speed: SpeedSpec,
    /// The contact patch through which its wheel sees the road.
    pub patch: ContactPatch,
    /// Its passage at the fixed speed (for a speed distribution: at the reference speed, used
    /// for the checks and the checkpoint's warm-start check; each pass builds its own).
    pub passage: Passage,
    /// Sum of its static wheel loads [N].
    pub static_total: f64,
    /// The linear part of its vehicle (for the fleet's linear prediction), or why there is none.
    pub linear: Result<LinearVehicle, TheoryError>,
    /// Most pieces per half knot interval of the exact path over its speeds (1 on the general
    /// integrator).
    pub pieces: usize,
    /// Its road laws (its own `traction` in the transport, if it has one).
    pub laws: RoadLaws,
    /// Its rigid wheel, if it has one.
    pub rigid_wheel: Option<RigidWheel>,
    /// Its rigid wheel's shifted deposit per pass `E` [m²] (0: none).
    pub envelope: f64,
    model: Vehicle,
    choice: DriverChoice,
}

impl std::fmt::Debug for ClassPlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ClassPlan")
            .field("name", &self.name)
            .field("share", &self.share)
            .field("speed", &self.speed)
            .finish_non_exhaustive()
    }
}

impl ClassPlan {
    /// The class's passage at `speed` [m/s]: its own for a fixed speed, else built into `slot`
    /// (a speed distribution: one passage configuration per pass; building one costs about
    /// 0.3 µs against the milliseconds of a pass, benches/traffic.rs, so it is not cached —
    /// continuous speeds never repeat).
    pub fn passage_at<'a>(
        &'a self,
        speed: f64,
        slot: &'a mut Option<Passage>,
    ) -> Result<&'a Passage, Error> {
        if self.speed.is_fixed() {
            return Ok(&self.passage);
        }
        let config = PassageConfig {
            speed,
            ..*self.passage.config()
        };
        let passage = Passage::new(&self.model, config, self.choice).map_err(|source| {
            Error::ClassPassage {
                class: self.name.clone(),
                speed,
                source,
            }
        })?;
        Ok(slot.insert(passage))
    }
}

/// The traffic of a multipass plan.
#[derive(Debug, Clone)]
pub struct FleetPlan {
    /// Seed of the draws.
    pub seed: u64,
    /// How the classes follow each other.
    pub order: TrafficOrder,
    /// The classes.
    pub classes: Vec<ClassPlan>,
    /// Pass k's class and speed at `sequence[k − 1]`, for every planned pass.
    pub sequence: Vec<Draw>,
}

/// A uniform on (0, 1) from the raw stream: 53 high bits, centred in their cell (never 0 or 1).
fn uniform(rng: &mut ChaCha8Rng) -> f64 {
    const SCALE: f64 = 1.0 / (1u64 << 53) as f64;
    ((rng.next_u64() >> 11) as f64 + 0.5) * SCALE
}

/// One speed of `law` from `rng` (module docs); `None` after [`MAX_REJECTIONS`] draws.
pub fn draw_speed(law: &SpeedSpec, rng: &mut ChaCha8Rng) -> Option<f64> {
    match *law {
        SpeedSpec::Fixed(v) => Some(v),
        SpeedSpec::Uniform { min, max } => Some(min + (max - min) * uniform(rng)),
        SpeedSpec::Normal {
            mean,
            std,
            min,
            max,
        } => {
            for _ in 0..MAX_REJECTIONS {
                let (u1, u2) = (2.0 * uniform(rng) - 1.0, 2.0 * uniform(rng) - 1.0);
                let s = u1 * u1 + u2 * u2;
                if s >= 1.0 || s == 0.0 {
                    continue;
                }
                let z = u1 * (-2.0 * crate::detmath::ln(s) / s).sqrt();
                let v = mean + std * z;
                if (min..=max).contains(&v) {
                    return Some(v);
                }
            }
            None
        }
    }
}

/// The generator of pass `pass` (1-based): its own stream of the seed.
pub fn pass_rng(seed: u64, pass: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(pass as u64);
    rng
}

/// The class and speed of passes 1..=`passes` of `traffic` (module docs). Errors only when a
/// normal speed was rejected [`MAX_REJECTIONS`] times (the scenario check makes that
/// practically impossible).
pub fn sequence(traffic: &TrafficSpec, passes: usize) -> Result<Vec<Draw>, Error> {
    let total: f64 = traffic.classes.iter().map(|c| c.share).sum();
    let shares: Vec<f64> = traffic.classes.iter().map(|c| c.share / total).collect();
    let mut counts = vec![0usize; shares.len()];
    let mut out = Vec::with_capacity(passes);
    for pass in 1..=passes {
        let mut rng = pass_rng(traffic.seed, pass);
        let class = match traffic.order {
            TrafficOrder::Random => {
                let u = uniform(&mut rng);
                let mut cumulative = 0.0;
                shares
                    .iter()
                    .position(|s| {
                        cumulative += s;
                        u < cumulative
                    })
                    .unwrap_or(shares.len() - 1)
            }
            TrafficOrder::Cyclic => {
                let n = pass as f64;
                let mut best = 0;
                let mut best_deficit = f64::NEG_INFINITY;
                for (i, s) in shares.iter().enumerate() {
                    let deficit = n * s - counts[i] as f64;
                    // Exact ties (0.7·10 − 7 = 0.2·10 − 2) come out of the rounding of n·sᵢ a
                    // few ulps apart: within CYCLIC_TIE they are ties, and the first class wins.
                    if deficit > best_deficit + CYCLIC_TIE {
                        (best, best_deficit) = (i, deficit);
                    }
                }
                best
            }
        };
        counts[class] += 1;
        let law = &traffic.classes[class].speed;
        let speed = draw_speed(law, &mut rng).ok_or_else(|| {
            Error::study_value("traffic", format!(
                "traffic.classes[{class}].speed: no speed in [min, max] after {MAX_REJECTIONS} normal draws at pass {pass}"
            ))
        })?;
        out.push(Draw { class, speed });
    }
    Ok(out)
}

/// An error of a one-class plan, moved under the class's fields.
fn moved(e: Error, class: usize) -> Error {
    match e {
        Error::Invalid(e) => Error::Invalid(under_class(e, class)),
        other => other,
    }
}

impl FleetPlan {
    /// Plans the traffic of `s` for `passes` passes: every class alone through
    /// [`super::MultipassPlan::new`] (every check of one vehicle, its errors naming the class's
    /// fields), a speed distribution's passage also at both ends of its range, and the sequence.
    pub fn new(s: &Scenario, traffic: &TrafficSpec, passes: usize) -> Result<Self, Error> {
        let total: f64 = traffic.classes.iter().map(|c| c.share).sum();
        let mut classes = Vec::with_capacity(traffic.classes.len());
        for (i, class) in traffic.classes.iter().enumerate() {
            if class.traction.is_some() && s.deposition.laws.transport.is_none() {
                return Err(Error::Invalid(ScenarioError::new(
                    format!("traffic.classes[{i}].traction"),
                    "a class's traction acts through deformation.transport: add it (coefficient, rolling_resistance), or drop the traction",
                )));
            }
            let one = class_scenario(s, i, class.speed.reference());
            let plan = super::MultipassPlan::new(&one).map_err(|e| moved(e, i))?;
            let model = super::multipass::passage_vehicle(&one).map_err(|e| moved(e, i))?;
            let choice = super::multipass::driver_choice(&one);
            let mut pieces = plan.passage.exact_subintervals().unwrap_or(1);
            if !class.speed.is_fixed() {
                for (v, end) in [(class.speed.min(), "min"), (class.speed.max(), "max")] {
                    crate::scales::check(&one, v).map_err(|e| moved(e, i))?;
                    let config = PassageConfig {
                        speed: v,
                        ..*plan.passage.config()
                    };
                    let at_end = |message: String| {
                        Error::Invalid(ScenarioError::new(
                            format!("traffic.classes[{i}].speed.{end}"),
                            message,
                        ))
                    };
                    let p =
                        Passage::new(&model, config, choice).map_err(|e| at_end(e.to_string()))?;
                    crate::solver::check_stiffness(&p, &one.solver).map_err(at_end)?;
                    pieces = pieces.max(p.exact_subintervals().unwrap_or(1));
                }
            }
            classes.push(ClassPlan {
                name: class.name.clone(),
                share: class.share / total,
                vehicle: class.vehicle,
                speed: class.speed,
                static_total: plan.passage.static_loads().iter().sum(),
                patch: plan.patch,
                passage: plan.passage,
                linear: plan.linear,
                pieces,
                laws: plan.laws,
                rigid_wheel: plan.rigid_wheel,
                envelope: plan.envelope,
                model,
                choice,
            });
        }
        Ok(Self {
            seed: traffic.seed,
            order: traffic.order,
            classes,
            sequence: sequence(traffic, passes)?,
        })
    }

    /// Most pieces per half knot interval over the classes (the cost of a pass).
    pub fn pieces(&self) -> usize {
        self.classes.iter().map(|c| c.pieces).max().unwrap_or(1)
    }
}

impl FleetPlan {
    /// The fleet's linear theory of a pass ([`crate::pass_theory`]) under the factor `p` [m/N]
    /// on a ring of spacing `Δx` [m]: each class with its share, linear part, reference speed,
    /// contact length, transport (its own traction) and rigid wheel; the relaxation is added by
    /// the caller ([`PassTheory::with_diffusivity`]). Its growth is the share-weighted geometric mean of the classes'
    /// factors, `exp Σ_c s_c ln|g_c(k)|` — the long-run growth per pass of a sequence with these
    /// shares (exact for fixed speeds: the factors of a linear vehicle multiply, whatever their
    /// order; a speed distribution enters by its reference speed only).
    ///
    /// # Errors
    /// A class without a linear part (why, named with the class).
    pub fn theory(&self, p: f64, spacing: f64) -> Result<PassTheory<'_>, TheoryError> {
        let classes = self
            .classes
            .iter()
            .map(|c| {
                let linear = c.linear.as_ref().map_err(|e| TheoryError::Class {
                    name: c.name.clone(),
                    source: Box::new(e.clone()),
                })?;
                Ok(TheoryClass {
                    name: &c.name,
                    share: c.share,
                    linear,
                    speed: c.speed.reference(),
                    contact_length: c.vehicle.contact_length(),
                    transport: c.laws.transport.map_or(0.0, |t| t.flux_per_load()),
                    envelope: c.envelope,
                })
            })
            .collect::<Result<_, TheoryError>>()?;
        Ok(PassTheory {
            classes,
            p,
            spacing,
            diffusivity: 0.0,
        })
    }
}

impl FleetPlan {
    /// True for one class at one fixed speed: one vehicle (the one-vehicle reports hold).
    pub fn is_one_vehicle(&self) -> bool {
        self.classes.len() == 1 && self.classes[0].speed.is_fixed()
    }
}
