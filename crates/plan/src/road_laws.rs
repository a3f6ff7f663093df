//! The road laws of a multipass plan, resolved once: relaxation (with the slope limit), Exner
//! transport and local hardening (`deformation.relaxation`, `.transport`, `.hardening`; see the
//! scenario crate's `road_laws` for the fields and docs/numerics.md for the physics).
//!
//! **Order within a pass** (what the campaign applies, and what [`crate::pass_theory`]
//! linearises): (1) the vertical law's increment, hardened sample by sample with the
//! settlement accumulated so far, then the settlement accumulated; (2) the transport increment
//! of the compression-positive load `N_c` added and the sum relaxed, in one FFT round trip
//! ([`washboard_road::Relaxation::apply_with_transport`]); (3) the slope limit.
//!
//! **Pass scaling** (`study.passes_per_vehicle` M): a step stands for M passes with its loads
//! held fixed, so the transport of a step is M times a pass's (mobility `M·κ`) and its
//! relaxation `M·D` (exact for the diffusion alone: `exp(−D k²)^M`); the decay acts on the
//! vertical law only. With M = 1 the step is one pass.

use washboard_error::{Error, ScenarioError};
use washboard_road::{Hardening, Transport};
use washboard_scenario::{LoadBasis, RoadLawsSpec};

/// The road laws of one simulated step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RoadLaws {
    /// The diffusivity of one pass `D + D_t·Δt` [m²] (0: none).
    pub diffusivity: f64,
    /// The slope limit `tan θ_r` [-], if any.
    pub tan_repose: Option<f64>,
    /// The transport law of one pass, if any.
    pub transport: Option<Transport>,
    /// The hardening law, if any (total load only).
    pub hardening: Option<Hardening>,
}

fn invalid(path: &str, e: impl std::fmt::Display) -> Error {
    Error::Invalid(ScenarioError::new(path, e.to_string()))
}

impl RoadLaws {
    /// Resolves the scenario's laws (`spec`) for the load basis `basis`, checking each with the
    /// road crate's own validation (errors name the field).
    pub fn new(spec: &RoadLawsSpec, basis: LoadBasis) -> Result<Self, Error> {
        let mut laws = Self::default();
        if let Some(r) = &spec.relaxation {
            laws.diffusivity = r.per_pass();
            if !(laws.diffusivity.is_finite() && laws.diffusivity >= 0.0) {
                return Err(invalid(
                    "deformation.relaxation",
                    format!(
                        "diffusivity + per_second·interval must be finite and ≥ 0, got {}",
                        laws.diffusivity
                    ),
                ));
            }
            laws.tan_repose = r.tan_repose();
        }
        if let Some(t) = &spec.transport {
            let transport = Transport {
                mobility: t.coefficient,
                rolling_resistance: t.rolling_resistance,
                traction: t.traction,
            };
            transport
                .validate()
                .map_err(|e| invalid("deformation.transport", e))?;
            laws.transport = Some(transport);
        }
        if let Some(h) = &spec.hardening {
            if basis != LoadBasis::Total {
                return Err(invalid(
                    "deformation.hardening",
                    "needs deformation.load = \"total\"",
                ));
            }
            let hardening = Hardening {
                settlement_scale: h.settlement_scale,
                exponent: h.exponent,
            };
            hardening
                .validate()
                .map_err(|e| invalid("deformation.hardening", e))?;
            laws.hardening = Some(hardening);
        }
        Ok(laws)
    }

    /// True when no law acts (the road is the vertical law's alone, bit for bit as before).
    pub fn is_none(&self) -> bool {
        *self == Self::default()
    }

    /// True when a step needs the spectral round trip (relaxation or transport).
    pub fn is_spectral(&self) -> bool {
        self.diffusivity > 0.0 || self.transport.is_some_and(|t| !t.is_inactive())
    }

    /// The diffusivity of a step of `passes` represented passes [m²].
    pub fn step_diffusivity(&self, passes: usize) -> f64 {
        self.diffusivity * passes as f64
    }

    /// The transport of a step of `passes` represented passes (mobility times M; an inactive
    /// law where there is none).
    pub fn step_transport(&self, passes: usize) -> Transport {
        match self.transport {
            Some(t) => Transport {
                mobility: t.mobility * passes as f64,
                ..t
            },
            None => Transport {
                mobility: 0.0,
                rolling_resistance: 0.0,
                traction: 0.0,
            },
        }
    }
}
