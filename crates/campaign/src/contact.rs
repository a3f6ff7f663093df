//! The rigid wheel's pass (`vehicle.contact_model: "rigid_wheel"`): the wheel sees the road's
//! envelope, and each load lands where the disc touches.
//!
//! **What the wheel sees.** Before the lap, the envelope `y_c(x_i)` of the ring
//! ([`washboard_road::RigidWheel`]) replaces the road the passage reads (point contact: no patch).
//!
//! **Where the loads land.** The load of wheel position `x_i` acts at its contact point
//! `x_{c_i} + δ_i` (`c_i` the contact sample, `δ_i` within ±Δx/2 the parabolic refinement of
//! [`washboard_road::RigidWheel::contact_offsets_into`]). It is deposited in two parts:
//! - exactly at the contact sample `c_i`: the loads are relocated sample by sample (a bridged
//!   trough receives nothing, the crests beside it everything), so the total is kept;
//! - the remainder `δ_i` by the first-order Taylor term of a shifted delta,
//!   `Δu_i δ(x − x_c − δ) ≈ Δu_i δ(x − x_c) − Δu_i δ_i δ'(x − x_c)`: the flux
//!   `q_j = w Σ_{i → j} Δu_i δ_i` [m²] (w the step's weight, Δu_i the law's unweighted increment
//!   of load i), whose increment `−∂q/∂x` the road laws take spectrally with the transport.
//!
//! About a flat road the contact stays on its sample (slopes below Δx/(2R)), `δ_i ≈ R_Δ u'_i`, and
//! under the total load the static load's remainder is a diffusion of `p·ΣS·R_Δ` per pass
//! ([`washboard_plan::pass_theory::PassTheory::envelope_change`]); under the dynamic load it is
//! of second order. The Taylor term assumes `|δ_i|` small against the wavelengths that matter
//! (it is at most Δx/2, the relocation takes the rest).

use washboard_road::{Deposition, LoadBasis, RigidWheel, RoadError, WheelEnvelope};

/// The buffers of the rigid wheel's pass, sized once for a ring of n samples.
#[derive(Debug, Clone, Default)]
pub struct RigidWheelWork {
    envelope: WheelEnvelope,
    offsets: Vec<f64>,
    /// The loads relocated to their contact samples [N] (the passage's convention).
    moved: Vec<f64>,
    /// Wheel positions landing on each sample.
    counts: Vec<f64>,
    ones: Vec<f64>,
    /// The shifted deposit's flux `q_j` [m²].
    flux: Vec<f64>,
}

impl RigidWheelWork {
    /// Buffers for a ring of `n` samples.
    pub fn new(n: usize) -> Self {
        Self {
            moved: vec![0.0; n],
            counts: vec![0.0; n],
            ones: vec![1.0; n],
            flux: vec![0.0; n],
            ..Self::default()
        }
    }

    /// The envelope of `samples` (the road before this pass) written into `seen`, with each
    /// position's contact and offset kept for [`Self::relocate`].
    ///
    /// Errors: a non-finite sample, lengths other than the wheel's ring.
    pub fn see(
        &mut self,
        wheel: &RigidWheel,
        samples: &[f64],
        seen: &mut [f64],
    ) -> Result<(), RoadError> {
        wheel.envelope_into(samples, &mut self.envelope)?;
        wheel.contact_offsets_into(samples, &self.envelope, &mut self.offsets)?;
        seen.copy_from_slice(&self.envelope.elevation);
        Ok(())
    }

    /// The lap's `loads` [N] (per wheel position, the passage's convention) relocated to their
    /// contact samples, and the flux of their remainders for step `step` (module docs). Under
    /// the total load the relocated loads keep the total compression of each sample:
    /// `ΣS − moved_j = Σ_{i→j} (ΣS − load_i)`.
    ///
    /// Errors: a non-finite load.
    pub fn relocate(
        &mut self,
        deposition: &Deposition,
        loads: &[f64],
        step: usize,
    ) -> Result<(&[f64], &[f64]), RoadError> {
        let contact = &self.envelope.contact;
        washboard_road::deposit_at_contact(contact, loads, &mut self.moved)?;
        if deposition.basis == LoadBasis::Total {
            washboard_road::deposit_at_contact(contact, &self.ones, &mut self.counts)?;
            for (moved, count) in self.moved.iter_mut().zip(&self.counts) {
                *moved += deposition.static_load * (1.0 - count);
            }
        }
        let weight = deposition.weight(step);
        self.flux.fill(0.0);
        for ((&c, &load), &delta) in contact.iter().zip(loads).zip(&self.offsets) {
            self.flux[c] += weight * deposition.increment(load).0 * delta;
        }
        Ok((&self.moved, &self.flux))
    }
}
