//! Each study's part of the plan: what it runs on, checked, and its cost proxies (pushed onto
//! the plan's [`Cost`], checked by [`crate::Plan::with_options`] unless forced).

use crate::cost::{self, Cost};
use crate::linear::LinearPassagePlan;
use crate::{
    MultipassPlan, PlanOptions, StudyPlan, harmonic_quarter_car, invalid, linear_vehicle, stability,
};
use washboard_error::Error;
use washboard_scenario::groups::set_group;
use washboard_scenario::stability::StabilitySpec;
use washboard_scenario::{Axis, MapGroup, QuarterGroup, Scenario};

/// `amplification`: the linear vehicle, whose one passage must have a finite response.
pub(crate) fn amplification(s: &Scenario) -> Result<StudyPlan, Error> {
    let linear = linear_vehicle(&s.vehicle)?;
    // The one passage must have a finite response: an undamped car excited exactly
    // at a natural frequency has none (bad input for this study, not a failed run).
    linear
        .passage_gain(s.speed, s.road.wavenumber())
        .map_err(|e| invalid("speed", e.to_string()))?;
    Ok(StudyPlan::Amplification {
        linear,
        passage: LinearPassagePlan::of(s)?,
    })
}

/// `map`: the base linear vehicle, both axes set at every value, the grid's size.
pub(crate) fn map(
    s: &Scenario,
    x: &Axis<MapGroup>,
    y: &Axis<MapGroup>,
    cost: &mut Cost,
) -> Result<StudyPlan, Error> {
    let passage = LinearPassagePlan::of(s)?;
    let base = passage.base;
    linear_vehicle(&base.vehicle)?;
    check_axes(x, y, |group, v| set_group(&mut base.clone(), group, v))?;
    cost.push(
        "study.x.n",
        "map grid points (x.n · y.n)",
        x.n as u128 * y.n as u128,
        cost::MAP_POINTS_MAX,
    );
    Ok(StudyPlan::Map { passage })
}

/// A grid's two axes: different groups (else bad input naming `study.y.group`), and every
/// value of each accepted by `set` (else bad input naming `study.x` or `study.y`), before any
/// work.
fn check_axes<G: PartialEq + Copy>(
    x: &Axis<G>,
    y: &Axis<G>,
    set: impl Fn(G, f64) -> Result<(), washboard_error::ScenarioError>,
) -> Result<(), Error> {
    if x.group == y.group {
        return Err(invalid(
            "study.y.group",
            "the two axes must vary different groups",
        ));
    }
    for (axis, path) in [(x, "study.x"), (y, "study.y")] {
        for v in axis.values() {
            set(axis.group, v).map_err(|e| invalid(path, e.message))?;
        }
    }
    Ok(())
}

/// `steady_state`: the lumped quarter car on the harmonic road.
pub(crate) fn steady_state(s: &Scenario) -> Result<StudyPlan, Error> {
    let (car, road) = harmonic_quarter_car(s)?;
    Ok(StudyPlan::SteadyState { car, road })
}

/// `hb_validation`: the quarter car, both axes set at every value, the grid's work.
pub(crate) fn hb_validation(
    s: &Scenario,
    x: &Axis<QuarterGroup>,
    y: &Axis<QuarterGroup>,
    harmonics: usize,
    mhb_harmonics: usize,
    cost: &mut Cost,
) -> Result<StudyPlan, Error> {
    let (car, road) = harmonic_quarter_car(s)?;
    check_axes(x, y, |group, v| {
        washboard_scenario::groups::set_quarter_group(
            &mut car.clone(),
            &mut s.speed.clone(),
            &road,
            group,
            v,
        )
    })?;
    cost.push(
        "study.x.n",
        "grid points × harmonics (x.n · y.n · (harmonics + mhb_harmonics))",
        x.n as u128 * y.n as u128 * (harmonics + mhb_harmonics) as u128,
        cost::VALIDATION_WORK_MAX,
    );
    Ok(StudyPlan::HbValidation { car, road })
}

/// `multipass`: the ring's memory and the passes' work (checked before the ring is built),
/// the [`MultipassPlan`], and the initial ring's samples (for the run identity).
pub(crate) fn multipass(
    s: &Scenario,
    vehicles: usize,
    snapshot_every: Option<usize>,
    passes_per_vehicle: usize,
    options: PlanOptions,
    cost: &mut Cost,
) -> Result<(StudyPlan, Vec<f64>), Error> {
    let samples = s.road.samples() as u128;
    cost.push(
        "road.samples_per_wavelength",
        "ring samples",
        samples,
        cost::RING_SAMPLES_MAX,
    );
    if let Some(every) = snapshot_every {
        cost.push(
            "study.snapshot_every",
            "road snapshots × ring samples (held in memory)",
            samples * (vehicles / every + 1) as u128,
            cost::SNAPSHOT_SAMPLES_MAX,
        );
    }
    if s.deposition.decay != 1.0 {
        cost.push(
            "study.passes_per_vehicle",
            "represented passes whose decay factors are summed (vehicles × passes_per_vehicle)",
            vehicles as u128 * passes_per_vehicle as u128,
            cost::DECAY_TERMS_MAX,
        );
    }
    if !options.force {
        cost.check().map_err(Error::Invalid)?;
    }
    let plan = MultipassPlan::new(s)?;
    // The exact path splits each half knot interval where it is long against the
    // car's periods (very low speed, very long waves): each piece is a sub-step.
    let pieces = match &plan.fleet {
        Some(fleet) => fleet.pieces(),
        None => plan.passage.exact_subintervals().unwrap_or(1),
    } as u128;
    cost.push(
        if pieces > 1 {
            "speed"
        } else {
            "study.vehicles"
        },
        "ring samples × sub-steps per sample × vehicles",
        samples * pieces * vehicles as u128,
        cost::PASS_WORK_MAX,
    );
    let ring = plan.ring.snapshot();
    Ok((StudyPlan::Multipass(Box::new(plan)), ring))
}

/// `stability`: the scan's size (checked first), then the [`stability::StabilityPlan`].
pub(crate) fn stability(
    s: &Scenario,
    spec: &StabilitySpec,
    options: PlanOptions,
    cost: &mut Cost,
) -> Result<StudyPlan, Error> {
    let classes = s.traffic.as_ref().map_or(1, |t| t.classes.len());
    let wavelengths = match spec.wavelengths {
        Some(band) => band.n,
        None => s.road.samples() / 2,
    };
    cost.push(
        "study.speed.n",
        "speeds × wavelengths × classes",
        spec.speed.n as u128 * wavelengths as u128 * classes as u128,
        cost::STABILITY_POINTS_MAX,
    );
    if !options.force {
        cost.check().map_err(Error::Invalid)?;
    }
    Ok(StudyPlan::Stability(Box::new(
        stability::StabilityPlan::new(s, spec)?,
    )))
}
