//! How one passage's loads become the road's permanent deformation: which force the law reads
//! (the dynamic force or the whole contact force), the decay of the settlement rate with the
//! pass number, and pass scaling (one simulated passage standing for M identical ones).
//!
//! **Load basis** ([`LoadBasis`]). The lap's load of sample i, `load_i` [N], is the window-mean
//! *dynamic* wheel force, tension positive, summed over the wheels (`washboard-passage`'s lap).
//! - `Dynamic` (the paper's): the law reads `N = load_i` as it is, `Δu = law(N)` with the signs
//!   of [`DeformationLaw`].
//! - `Total`: the law reads the whole contact force, compression positive,
//!   `N_i = Σ_w S_w − load_i` (`Σ_w S_w` [N] the static wheel loads of every wheel that crosses
//!   the sample: for a half car both wheels cross every sample, so both add), and settles the
//!   road under it: `Δu = −p·N` (linear) or `Δu = −p·N^k` (power). A wheel in flight carries
//!   nothing, so `N_i = 0` there. A negative total load is a glued (bilateral) wheel pulling the
//!   road up, which a compressive settlement law cannot describe: it is **set to zero** (no
//!   settlement there) and **counted** ([`Deposited::clamped`]); a value within
//!   [`CLAMP_ROUND_OFF`]·Σ S_w below zero is the round-off of a zero (flight) load and is set
//!   to zero without being counted.
//!
//! **Decay** (`b` in (0, 1]): the n-th represented pass is given the factor `n^(b−1)`, so the
//! settlement after n passes under a constant load grows as `Σ_{j≤n} j^(b−1) ≈ n^b / b` (the
//! permanent-deformation power law ε_p ∝ N^b of pavement rutting models); `b = 1` is none.
//!
//! **Pass scaling** (`M ≥ 1`): simulated step k stands for the represented passes
//! `(k−1)M+1 ..= kM`. The loads are held fixed over those M passes (the road is not fed back
//! between them), so "Δu applied M times" is `Δu_i = w_k · Δu(N_i)` with the exact weight
//! `w_k = Σ_{n=(k−1)M+1}^{kM} n^(b−1)` (= M without decay). For `M = 1` and `b = 1` the
//! increment is the law's own, bit for bit.

use crate::{DeformationLaw, Ring, RoadError};

/// A total load below zero by at most this fraction of `Σ_w S_w` is taken as the round-off of a
/// zero (flight) load: set to zero and not counted as clamped. The window means come from
/// momentum differences, whose round-off relative to the static load is ~ε|ẏ|/(gΔt), far below
/// this for any resolved lap.
pub const CLAMP_ROUND_OFF: f64 = 1e-9;

/// Which force the deformation law reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadBasis {
    /// The window-mean dynamic force, tension positive (the paper's; the law's signs).
    Dynamic,
    /// The whole contact force `Σ_w S_w − load`, compression positive; the road settles under
    /// it (`Δu = −p·N` or `−p·N^k`).
    Total,
}

impl LoadBasis {
    /// The scenario spelling (`"dynamic"` or `"total"`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Dynamic => "dynamic",
            Self::Total => "total",
        }
    }
}

/// The law, the force it reads, the decay and the pass scaling: everything that turns one
/// simulated passage's loads into the road's increment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deposition {
    /// The deformation law.
    pub law: DeformationLaw,
    /// Which force it reads.
    pub basis: LoadBasis,
    /// The static loads of every wheel that crosses a sample, summed, `Σ_w S_w` [N] (used by
    /// [`LoadBasis::Total`]).
    pub static_load: f64,
    /// Decay exponent b in (0, 1] (1: no decay).
    pub decay: f64,
    /// Represented passes per simulated passage M ≥ 1.
    pub passes_per_step: usize,
}

/// What one application did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deposited {
    /// The weight `w_k` the law's increment was multiplied by [-].
    pub weight: f64,
    /// Samples whose total load was negative beyond round-off and was set to zero (always 0
    /// for [`LoadBasis::Dynamic`]).
    pub clamped: usize,
}

/// `Σ_{n=first}^{first+count−1} n^(b−1)` [-], summed term by term with Neumaier's compensated
/// summation (its error is a few ulps of the sum, independent of `count`). `b = 1` gives
/// `count` exactly.
pub fn decay_weight(first: usize, count: usize, b: f64) -> f64 {
    if b == 1.0 {
        return count as f64;
    }
    let (mut sum, mut compensation) = (0.0_f64, 0.0_f64);
    for n in first..first + count {
        let term = (n as f64).powf(b - 1.0);
        let t = sum + term;
        compensation += if sum.abs() >= term.abs() {
            (sum - t) + term
        } else {
            (term - t) + sum
        };
        sum = t;
    }
    sum + compensation
}

impl Deposition {
    /// The paper's deposition: the law on the dynamic load, no decay, no scaling.
    pub fn plain(law: DeformationLaw) -> Self {
        Self {
            law,
            basis: LoadBasis::Dynamic,
            static_load: 0.0,
            decay: 1.0,
            passes_per_step: 1,
        }
    }

    /// Checks the law, `decay` in (0, 1], `passes_per_step ≥ 1` and, for the total load, a
    /// finite positive `static_load`.
    pub fn validate(&self) -> Result<(), RoadError> {
        self.law.validate()?;
        if !(self.decay > 0.0 && self.decay <= 1.0) {
            return Err(RoadError::InvalidParameter {
                name: "decay",
                value: self.decay,
                reason: "must be in (0, 1]",
            });
        }
        if self.passes_per_step == 0 {
            return Err(RoadError::InvalidParameter {
                name: "passes_per_step",
                value: 0.0,
                reason: "must be at least 1",
            });
        }
        if self.basis == LoadBasis::Total
            && !(self.static_load.is_finite() && self.static_load > 0.0)
        {
            return Err(RoadError::InvalidParameter {
                name: "static_load",
                value: self.static_load,
                reason: "must be positive and finite for the total load",
            });
        }
        Ok(())
    }

    /// The weight `w_k` of simulated step `step` k ≥ 1 (see the module's pass scaling).
    pub fn weight(&self, step: usize) -> f64 {
        let m = self.passes_per_step;
        decay_weight((step - 1) * m + 1, m, self.decay)
    }

    /// The unweighted increment Δu [m] of one pass for the lap load `load` [N] (tension
    /// positive, as the lap reports it), and whether a negative total load was clamped.
    #[inline]
    pub fn increment(&self, load: f64) -> (f64, bool) {
        match self.basis {
            LoadBasis::Dynamic => (self.law.increment(load), false),
            LoadBasis::Total => {
                let total = self.static_load - load;
                let clamped = total < -CLAMP_ROUND_OFF * self.static_load;
                let n = total.max(0.0);
                let du = match self.law {
                    DeformationLaw::Linear { p } => -p * n,
                    DeformationLaw::Power { p, exponent } => {
                        if n == 0.0 {
                            0.0
                        } else {
                            -p * n.powf(exponent)
                        }
                    }
                };
                (du, clamped)
            }
        }
    }

    /// Adds the increment of simulated step `step` k ≥ 1 to every sample of `ring` from the
    /// lap's loads `loads` [N] (one per sample). For the dynamic load with weight 1 (M = 1,
    /// b = 1) this is exactly [`DeformationLaw::apply`]. On error the ring is unchanged.
    ///
    /// Errors: invalid parameters, `step == 0`, `loads.len() != ring.len()`, a non-finite load,
    /// or a non-finite increment (overflow).
    pub fn apply(
        &self,
        ring: &mut Ring,
        loads: &[f64],
        step: usize,
    ) -> Result<Deposited, RoadError> {
        self.validate()?;
        if step == 0 {
            return Err(RoadError::InvalidParameter {
                name: "step",
                value: 0.0,
                reason: "simulated steps count from 1",
            });
        }
        let weight = self.weight(step);
        if self.basis == LoadBasis::Dynamic && weight == 1.0 {
            self.law.apply(ring, loads)?;
            return Ok(Deposited { weight, clamped: 0 });
        }
        if loads.len() != ring.len() {
            return Err(RoadError::LengthMismatch {
                what: "loads vs ring samples",
                expected: ring.len(),
                got: loads.len(),
            });
        }
        // Check every new value first, then write: the ring is untouched on error and no
        // buffer is allocated (the increment is recomputed, deterministically).
        let mut clamped = 0;
        for (index, (&load, &u)) in loads.iter().zip(ring.samples()).enumerate() {
            if !load.is_finite() {
                return Err(RoadError::NonFinite {
                    what: "load",
                    index,
                    value: load,
                });
            }
            let (du, was_clamped) = self.increment(load);
            clamped += usize::from(was_clamped);
            if !(u + weight * du).is_finite() {
                return Err(RoadError::NonFiniteIncrement { index, load });
            }
        }
        for (u, &load) in ring.samples_mut().iter_mut().zip(loads) {
            *u += weight * self.increment(load).0;
        }
        Ok(Deposited { weight, clamped })
    }
}
