//! Material transport along the road (the Exner law), per pass.
//!
//! **Law.** A tyre pressing the road with the compression-positive contact load `N_c(x)` [N]
//! exerts on it the horizontal force `T(x) = (C_rr − τ)·N_c(x)` [N], positive in `+x` (the
//! driving direction): rolling resistance `C_rr` [-] pushes the surface material forward, a
//! traction coefficient `τ` [-] (driving wheel) pushes it backward. The material flux of one pass
//! is `q = κ·T` [m²] with the mobility `κ` [m²/N per pass], and mass conservation (Exner) gives
//! the road's change `Δu = −∂q/∂x` [m] on the periodic ring.
//!
//! **Load convention.** `N_c` is compression positive: `N_c = −N` in the vehicle convention
//! (`N < 0` presses the road down). With the lap's load basis of [`crate::deposition`] it is the
//! *total* contact load `N_c,i = Σ_w S_w − load_i`, clamped at 0 where a wheel flies (as
//! [`crate::Deposition::increment`] does for [`crate::LoadBasis::Total`]). Because the derivative
//! below removes the mean exactly, a uniform offset of `N_c` changes nothing: the negated
//! dynamic load `−load_i` gives the same `Δu` (to round-off) as the total load wherever no wheel
//! flies (no clamping).
//!
//! **Discrete derivative: spectral, exact per ring mode.** The loads per sample are cell means
//! `N̄_i = (1/Δx)∫_cell N_c`, and the road's increment per sample is, as for the vertical law
//! ([`crate::DeformationLaw`], `Δu_i = p·N̄_i`), the cell mean of the continuous increment. For a
//! load band-limited below the Nyquist wavenumber π/Δx, the cell mean multiplies mode `k` by
//! `sinc(kΔx/2)` and the derivative multiplies it by `ik`; the two commute, so the cell mean of
//! `−∂q/∂x` is exactly `−ik` times the cell-mean flux's mode:
//!
//! `Δû_k = −i k · κ (C_rr − τ) · N̂̄_k`,  i.e. [`transport_factor`]`(k, Δx) = −i k`,
//!
//! with `k = 2πj/L` the signed wavenumber of ring mode `j` (see
//! [`crate::relaxation::mode_wavenumber`]). Consequences, exact in exact arithmetic:
//! - the mean is conserved (the factor vanishes at `k = 0`), so a uniform flux changes nothing;
//! - a load mode `N̄ = A cos(kx + φ)` gives `Δu = κ (C_rr − τ) A k sin(kx + φ)`;
//! - the **Nyquist mode** (`n` even, `k_N = π/Δx`) gets factor 0: its samples `(−1)^i` are a
//!   cosine whose derivative, a sine at `π/Δx`, vanishes at every sample (and a non-zero
//!   imaginary factor there would make the road complex).
//!
//! A finite-volume face-flux form (`Δu_i = −(q_{i+½} − q_{i−½})/Δx` with interpolated faces)
//! would have a factor such as `−i sin(kΔx)/Δx` (centred) that is only a second-order
//! approximation of the spectral one; the spectral form is the exact one for the cell-mean
//! convention, and it is what [`crate::relaxation::Relaxation`] applies.
//!
//! The transform is done by [`crate::relaxation::Relaxation::apply_with_transport`], in the same
//! FFT round trip as the relaxation; [`Transport`] holds the law's parameters.

use crate::RoadError;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The transport law's parameters: mobility κ [m²/N per pass], rolling resistance `C_rr` [-]
/// and traction coefficient τ [-]; the flux of one pass is `q = κ (C_rr − τ) N_c` [m²].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transport {
    /// Mobility κ [m²/N per pass], non-negative: the flux per unit horizontal force.
    pub mobility: f64,
    /// Rolling-resistance coefficient `C_rr` [-], non-negative.
    pub rolling_resistance: f64,
    /// Traction coefficient τ [-] (driving force over contact load; negative when braking).
    pub traction: f64,
}

impl Transport {
    /// Checks κ ≥ 0 and `C_rr` ≥ 0 (both finite), τ finite, and a finite product
    /// `κ (C_rr − τ)`.
    pub fn validate(&self) -> Result<(), RoadError> {
        for (name, value) in [
            ("mobility", self.mobility),
            ("rolling_resistance", self.rolling_resistance),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(RoadError::InvalidParameter {
                    name,
                    value,
                    reason: "must be non-negative and finite",
                });
            }
        }
        if !self.traction.is_finite() {
            return Err(RoadError::InvalidParameter {
                name: "traction",
                value: self.traction,
                reason: "must be finite",
            });
        }
        let c = self.flux_per_load();
        if !c.is_finite() {
            return Err(RoadError::InvalidParameter {
                name: "mobility",
                value: self.mobility,
                reason: "times (rolling_resistance - traction) must be finite",
            });
        }
        Ok(())
    }

    /// The horizontal force coefficient `C_rr − τ` [-]: `T = (C_rr − τ) N_c`.
    pub fn force_coefficient(&self) -> f64 {
        self.rolling_resistance - self.traction
    }

    /// `κ (C_rr − τ)` [m²/N]: the flux of one pass per newton of compression load.
    pub fn flux_per_load(&self) -> f64 {
        self.mobility * self.force_coefficient()
    }

    /// `true` when the law moves nothing (`κ (C_rr − τ) = 0`).
    pub fn is_inactive(&self) -> bool {
        self.flux_per_load() == 0.0
    }

    /// The horizontal force on the road `T = (C_rr − τ) N_c` [N] (positive in +x) for the
    /// compression-positive load `compression` N_c [N].
    pub fn horizontal_force(&self, compression: f64) -> f64 {
        self.force_coefficient() * compression
    }

    /// The flux of one pass `q = κ T` [m²] for the compression-positive load N_c [N].
    pub fn flux(&self, compression: f64) -> f64 {
        self.flux_per_load() * compression
    }
}

/// Relative tolerance on `|k|·Δx = π` that identifies the Nyquist wavenumber despite the
/// rounding of `k = 2π j / L` at `j = n/2` (the nearest in-band mode has `|k|Δx = π(1 − 2/n)`,
/// far from it for any ring below 10⁸ samples).
pub const NYQUIST_TOLERANCE: f64 = 1e-9;

/// The transport's per-mode transfer function [1/m]: the road mode's change is
/// `Δû_k = transport_factor(k, Δx) · κ (C_rr − τ) · N̂_c,k`, with `k` [rad/m] the signed
/// wavenumber and `Δx` [m] the spacing. It is `−i k` for `|k|Δx < π`, and 0 at and beyond the
/// Nyquist wavenumber `π/Δx` (within [`NYQUIST_TOLERANCE`]), which the ring cannot carry as a
/// travelling mode. Hermitian: `factor(−k) = conj(factor(k))`, so a real load gives a real road.
pub fn transport_factor(k: f64, spacing: f64) -> Complex64 {
    if (k * spacing).abs() >= PI * (1.0 - NYQUIST_TOLERANCE) {
        Complex64::new(0.0, 0.0)
    } else {
        Complex64::new(0.0, -k)
    }
}
