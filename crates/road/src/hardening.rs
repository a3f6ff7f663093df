//! Local hardening: compaction makes a sample stiffer where the road has already settled.
//!
//! **Law.** The compliance of sample `i` is `p_i = p · (1 + S_i/s₀)^(−β)`, with `S_i ≥ 0` [m]
//! the sample's accumulated settlement, `s₀ > 0` [m] the settlement scale and `β ≥ 0` [-] the
//! exponent (`β = 0`: no hardening, `p_i = p` exactly). [`Hardening::factor`] is the factor
//! `(1 + S_i/s₀)^(−β)` ∈ (0, 1]; the caller multiplies the vertical law's increment by it
//! ([`Hardening::harden`]).
//!
//! **State.** `S_i` lives in [`HardeningState`], a plain `Vec<f64>` the caller checkpoints
//! ([`HardeningState::settled`], [`HardeningState::from_settled`]). After each pass,
//! [`HardeningState::accumulate`] adds the pass's settlement increment:
//!
//! `S_i ← S_i + max(0, −Δu_i)`,
//!
//! the *downward* displacement only: compaction is irreversible, so a sample lifted (by a
//! tension load of the dynamic basis, or by transported material) does not soften again. Feed it
//! the vertical law's (hardened) increment, not the transport or relaxation change, unless those
//! are meant to compact too. [`Hardening::settle`] does both steps (harden, then accumulate) in
//! one sweep.
//!
//! **Recursion.** Under a uniform compression `N_c` the per-pass recursion is
//! `S_{m+1} = S_m + p N_c (1 + S_m/s₀)^(−β)` (with the increment `Δu = −p N_c` hardened, then
//! accumulated).

use crate::RoadError;

/// The hardening law's parameters: settlement scale `s₀` [m] and exponent β [-].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hardening {
    /// Settlement scale `s₀` [m], positive: the settlement that halves the compliance for β = 1.
    pub settlement_scale: f64,
    /// Exponent β [-], non-negative (0: no hardening).
    pub exponent: f64,
}

impl Hardening {
    /// Checks `s₀` positive and finite and β non-negative and finite.
    pub fn validate(&self) -> Result<(), RoadError> {
        if !(self.settlement_scale.is_finite() && self.settlement_scale > 0.0) {
            return Err(RoadError::InvalidParameter {
                name: "settlement_scale",
                value: self.settlement_scale,
                reason: "must be positive and finite",
            });
        }
        if !(self.exponent.is_finite() && self.exponent >= 0.0) {
            return Err(RoadError::InvalidParameter {
                name: "exponent",
                value: self.exponent,
                reason: "must be non-negative and finite",
            });
        }
        Ok(())
    }

    /// The compliance factor `(1 + S/s₀)^(−β)` [-] at accumulated settlement `settled` S ≥ 0 [m]
    /// (no validation; see [`Self::validate`]). Exactly 1 for β = 0 or S = 0; β = ½, 1 and 2
    /// take a square root or divisions instead of `powf` (within an ulp or two of it, and several
    /// times faster: `powf` is the cost of a pass's hardening).
    #[inline]
    pub fn factor(&self, settled: f64) -> f64 {
        if self.exponent == 0.0 || settled == 0.0 {
            return 1.0;
        }
        let base = 1.0 + settled / self.settlement_scale;
        match self.exponent {
            0.5 => 1.0 / base.sqrt(),
            1.0 => 1.0 / base,
            2.0 => 1.0 / (base * base),
            beta => base.powf(-beta),
        }
    }

    /// Writes the factor of every sample of `state` into `factors` (one per sample).
    ///
    /// Errors: invalid parameters, or `factors.len() != state.len()`.
    pub fn factors_into(
        &self,
        state: &HardeningState,
        factors: &mut [f64],
    ) -> Result<(), RoadError> {
        self.validate()?;
        check_len("hardening factors vs state", state.len(), factors.len())?;
        for (f, &s) in factors.iter_mut().zip(&state.settled) {
            *f = self.factor(s);
        }
        Ok(())
    }

    /// Multiplies each increment `increments` Δu_i [m] (the unhardened vertical law's, one per
    /// sample) by its sample's factor: `Δu_i ← (1 + S_i/s₀)^(−β) Δu_i`. On error nothing is
    /// changed.
    ///
    /// Errors: invalid parameters, a length other than `state.len()`, or a non-finite increment.
    pub fn harden(&self, state: &HardeningState, increments: &mut [f64]) -> Result<(), RoadError> {
        self.validate()?;
        check_len(
            "hardened increments vs state",
            state.len(),
            increments.len(),
        )?;
        check_finite("increment", increments)?;
        for (du, &s) in increments.iter_mut().zip(&state.settled) {
            *du *= self.factor(s);
        }
        Ok(())
    }

    /// One pass's hardening in one sweep: [`Self::harden`] the increments `increments` Δu_i [m],
    /// then [`HardeningState::accumulate`] them (`S_i ← S_i + max(0, −Δu_i)` with the hardened
    /// Δu_i), the same values as the two calls. On error nothing is changed.
    ///
    /// Errors: invalid parameters, a length other than `state.len()`, a non-finite increment, or
    /// a settlement that would overflow.
    pub fn settle(
        &self,
        state: &mut HardeningState,
        increments: &mut [f64],
    ) -> Result<(), RoadError> {
        self.validate()?;
        check_len(
            "hardened increments vs state",
            state.len(),
            increments.len(),
        )?;
        // the hardened increment is at most the raw one in size (factor in (0, 1]), so a finite
        // raw increment and a finite S + |Δu| keep the result finite
        state.check_increments(increments)?;
        for (du, s) in increments.iter_mut().zip(state.settled.iter_mut()) {
            *du *= self.factor(*s);
            *s += (-*du).max(0.0);
        }
        Ok(())
    }
}

/// The accumulated settlement `S_i` [m] of every sample (the hardening's state, to checkpoint).
#[derive(Debug, Clone, PartialEq)]
pub struct HardeningState {
    settled: Vec<f64>,
}

impl HardeningState {
    /// A fresh road of `n_samples` samples: no settlement yet (`S_i = 0`).
    pub fn new(n_samples: usize) -> Self {
        Self {
            settled: vec![0.0; n_samples],
        }
    }

    /// A state from checkpointed settlements `S_i` [m].
    ///
    /// Errors: a value that is negative or not finite.
    pub fn from_settled(settled: Vec<f64>) -> Result<Self, RoadError> {
        if let Some((index, &value)) = settled
            .iter()
            .enumerate()
            .find(|(_, s)| !(s.is_finite() && **s >= 0.0))
        {
            return Err(RoadError::NonFinite {
                what: "settlement (must be finite and non-negative)",
                index,
                value,
            });
        }
        Ok(Self { settled })
    }

    /// The accumulated settlements `S_i` [m], one per sample.
    pub fn settled(&self) -> &[f64] {
        &self.settled
    }

    /// The settlements `S_i` [m], consuming the state (e.g. for a checkpoint).
    pub fn into_settled(self) -> Vec<f64> {
        self.settled
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.settled.len()
    }

    /// `true` for a state of no samples.
    pub fn is_empty(&self) -> bool {
        self.settled.is_empty()
    }

    /// Adds a pass's settlement: `S_i ← S_i + max(0, −Δu_i)` for the increments `increments`
    /// Δu_i [m] (one per sample; only downward ones count). On error nothing is changed.
    ///
    /// Errors: a length other than [`Self::len`], a non-finite increment, or a settlement that
    /// would overflow.
    pub fn accumulate(&mut self, increments: &[f64]) -> Result<(), RoadError> {
        check_len(
            "settlement increments vs state",
            self.len(),
            increments.len(),
        )?;
        self.check_increments(increments)?;
        for (s, &du) in self.settled.iter_mut().zip(increments) {
            *s += (-du).max(0.0);
        }
        Ok(())
    }

    /// Checks, in one pass, that every increment is finite and that `S_i + |Δu_i|` does not
    /// overflow (which bounds `S_i + max(0, −Δu_i)` after any factor in (0, 1]).
    fn check_increments(&self, increments: &[f64]) -> Result<(), RoadError> {
        for (index, (&s, &du)) in self.settled.iter().zip(increments).enumerate() {
            if !du.is_finite() {
                return Err(RoadError::NonFinite {
                    what: "increment",
                    index,
                    value: du,
                });
            }
            if !(s + du.abs()).is_finite() {
                return Err(RoadError::NonFinite {
                    what: "accumulated settlement",
                    index,
                    value: s + du.abs(),
                });
            }
        }
        Ok(())
    }
}

fn check_len(what: &'static str, expected: usize, got: usize) -> Result<(), RoadError> {
    if expected == got {
        Ok(())
    } else {
        Err(RoadError::LengthMismatch {
            what,
            expected,
            got,
        })
    }
}

fn check_finite(what: &'static str, values: &[f64]) -> Result<(), RoadError> {
    match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(RoadError::NonFinite { what, index, value }),
        None => Ok(()),
    }
}
