//! Deformation laws: the permanent road increment Δu [m] a load N [N] leaves.
//!
//! Sign convention (docs/conventions.md, `washboard-vehicle`): `N = F`, the suspension element force,
//! positive in tension; `N < 0` presses the road down, so with `p > 0` a compressive load lowers
//! the road (`Δu < 0`).

use crate::{Ring, RoadError};

/// A law `Δu(N)` [m] applied at every road sample after each passage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeformationLaw {
    /// `Δu = p·N`, the paper's law.
    Linear {
        /// Compliance p [m/N] (p > 0 is physical; p = 0 is a rigid road).
        p: f64,
    },
    /// `Δu = p·sgn(N)·|N|^k`.
    Power {
        /// Coefficient p [m/N^k].
        p: f64,
        /// Exponent k [-], positive.
        exponent: f64,
    },
}

impl DeformationLaw {
    /// Checks the parameters: `p` finite; `exponent` positive and finite.
    pub fn validate(&self) -> Result<(), RoadError> {
        let p = match *self {
            Self::Linear { p } => p,
            Self::Power { p, exponent } => {
                if !(exponent.is_finite() && exponent > 0.0) {
                    return Err(RoadError::InvalidParameter {
                        name: "exponent",
                        value: exponent,
                        reason: "must be positive and finite",
                    });
                }
                p
            }
        };
        if p.is_finite() {
            Ok(())
        } else {
            Err(RoadError::InvalidParameter {
                name: "p",
                value: p,
                reason: "must be finite",
            })
        }
    }

    /// The increment Δu [m] for load `load` N [N] (no validation; see [`Self::validate`]).
    #[inline]
    pub fn increment(&self, load: f64) -> f64 {
        match *self {
            Self::Linear { p } => p * load,
            Self::Power { p, exponent } => {
                if load == 0.0 {
                    0.0
                } else {
                    p * load.signum() * load.abs().powf(exponent)
                }
            }
        }
    }

    /// Adds `Δu(N_i)` to every sample of `ring`; `loads` are the cell-mean normal forces N_i [N]
    /// per sample. On error the ring is unchanged.
    ///
    /// Errors: invalid parameters, `loads.len() != ring.len()`, a non-finite load, or a
    /// non-finite increment (overflow).
    pub fn apply(&self, ring: &mut Ring, loads: &[f64]) -> Result<(), RoadError> {
        self.validate()?;
        if loads.len() != ring.len() {
            return Err(RoadError::LengthMismatch {
                what: "loads vs ring samples",
                expected: ring.len(),
                got: loads.len(),
            });
        }
        // Two sweeps, no buffer: check every new sample first (the ring stays unchanged on
        // error), then write them (the increment is a pure function of the load, so the second
        // sweep computes the same values).
        for (index, (&load, &u)) in loads.iter().zip(ring.samples()).enumerate() {
            if !load.is_finite() {
                return Err(RoadError::NonFinite {
                    what: "load",
                    index,
                    value: load,
                });
            }
            if !(u + self.increment(load)).is_finite() {
                return Err(RoadError::NonFiniteIncrement { index, load });
            }
        }
        for (u, &load) in ring.samples_mut().iter_mut().zip(loads) {
            *u += self.increment(load);
        }
        Ok(())
    }
}
