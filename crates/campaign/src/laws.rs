//! One step's deposition with the road laws (relaxation, transport, hardening; see
//! `washboard_plan::road_laws` for the order and the pass scaling), on buffers sized once.
//!
//! Without laws the step is [`Deposition::apply`] alone, bit for bit as before.

use washboard_plan::road_laws::RoadLaws;
use washboard_road::{Deposited, Deposition, HardeningState, Relaxation, Ring, RoadError};

/// The buffers of the road laws: the spectral engine (built once, only where relaxation or
/// transport acts), the compression loads and the vertical increments (one per sample).
#[derive(Debug)]
pub struct LawWork {
    relaxation: Option<Relaxation>,
    compression: Vec<f64>,
    increments: Vec<f64>,
}

impl LawWork {
    /// The buffers of the road laws on a ring of `n` samples at spacing `Δx` [m] (empty without
    /// laws): the spectral engine where some pass relaxes or transports (`spectral`) or drives
    /// a rigid wheel (a flux every pass), the compression loads with `transport` or a rigid
    /// wheel, the increments with `hardening`.
    pub fn new(
        spectral: bool,
        transport: bool,
        hardening: bool,
        n: usize,
        spacing: f64,
        rigid_wheel: bool,
    ) -> Result<Self, RoadError> {
        let relaxation = if spectral || rigid_wheel {
            Some(Relaxation::new(n, spacing)?)
        } else {
            None
        };
        let len = |needed: bool| if needed { n } else { 0 };
        Ok(Self {
            relaxation,
            compression: vec![0.0; len(transport || rigid_wheel)],
            increments: vec![0.0; len(hardening)],
        })
    }
}

/// The vertical increment of step `step`, hardened by `settled` and accumulated into it, added
/// to `ring`. On error the ring is unchanged (the settlement may have been accumulated: the
/// campaign stops on any error, and a resume starts from the last checkpoint).
fn hardened(
    deposition: &Deposition,
    laws: &RoadLaws,
    ring: &mut Ring,
    loads: &[f64],
    step: usize,
    settled: &mut HardeningState,
    increments: &mut [f64],
) -> Result<Deposited, RoadError> {
    deposition.validate()?;
    if loads.len() != ring.len() {
        return Err(RoadError::LengthMismatch {
            what: "loads vs ring samples",
            expected: ring.len(),
            got: loads.len(),
        });
    }
    let weight = deposition.weight(step);
    let mut clamped = 0;
    for (index, (du, &load)) in increments.iter_mut().zip(loads).enumerate() {
        if !load.is_finite() {
            return Err(RoadError::NonFinite {
                what: "load",
                index,
                value: load,
            });
        }
        let (increment, was_clamped) = deposition.increment(load);
        clamped += usize::from(was_clamped);
        *du = weight * increment;
    }
    if let Some(h) = &laws.hardening {
        h.settle(settled, increments)?;
    }
    for (index, (u, du)) in ring.samples().iter().zip(increments.iter()).enumerate() {
        if !(u + du).is_finite() {
            return Err(RoadError::NonFiniteIncrement {
                index,
                load: loads[index],
            });
        }
    }
    for (u, du) in ring.samples_mut().iter_mut().zip(increments.iter()) {
        *u += du;
    }
    Ok(Deposited { weight, clamped })
}

/// One step: the vertical law (hardened where the plan hardens), then transport and relaxation
/// in one round trip, then the slope limit. `passes` is the step's represented passes M;
/// `envelope_flux` a rigid wheel's shifted-deposit flux [m²] per sample (see
/// [`crate::contact`]), added to the transport's.
#[allow(clippy::too_many_arguments)]
pub fn deposit(
    deposition: &Deposition,
    laws: &RoadLaws,
    passes: usize,
    ring: &mut Ring,
    loads: &[f64],
    step: usize,
    settled: Option<&mut HardeningState>,
    envelope_flux: Option<&[f64]>,
    work: &mut LawWork,
) -> Result<Deposited, RoadError> {
    let deposited = match settled {
        Some(state) if laws.hardening.is_some() => hardened(
            deposition,
            laws,
            ring,
            loads,
            step,
            state,
            &mut work.increments,
        )?,
        _ => deposition.apply(ring, loads, step)?,
    };
    if let Some(relaxation) = &mut work.relaxation {
        let diffusivity = laws.step_diffusivity(passes);
        if let Some(flux) = envelope_flux {
            // q = κ(C_rr − τ)·N_c + the shifted deposit's flux, in one round trip.
            let kappa = laws
                .transport
                .map_or(0.0, |_| laws.step_transport(passes).flux_per_load());
            for ((q, &load), &f) in work.compression.iter_mut().zip(loads).zip(flux) {
                *q = kappa * (deposition.static_load - load).max(0.0) + f;
            }
            relaxation.apply_with_flux(ring.samples_mut(), diffusivity, 1.0, &work.compression)?;
        } else if laws.transport.is_some() {
            // N_c = Σ S_w − load, compression positive, 0 where a wheel flies (clamped).
            for (n, &load) in work.compression.iter_mut().zip(loads) {
                *n = (deposition.static_load - load).max(0.0);
            }
            let transport = laws.step_transport(passes);
            relaxation.apply_with_transport(
                ring.samples_mut(),
                diffusivity,
                &transport,
                &work.compression,
            )?;
        } else {
            relaxation.apply(ring.samples_mut(), diffusivity)?;
        }
    }
    if let Some(tan) = laws.tan_repose {
        let spacing = ring.spacing();
        washboard_road::limit_slope(ring.samples_mut(), spacing, tan)?;
    }
    Ok(deposited)
}
