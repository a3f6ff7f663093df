//! The analytic harmonic road `u(x) = û cos(Ω_w x + φ)`.

use crate::RoadProfile;
use std::f64::consts::TAU;

/// A harmonic road `u(x) = amplitude · cos(2π x / wavelength + phase)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HarmonicRoad {
    /// Amplitude û [m].
    pub amplitude: f64,
    /// Wavelength λ [m].
    pub wavelength: f64,
    /// Phase φ [rad] at x = 0.
    pub phase: f64,
}

impl HarmonicRoad {
    /// Wavenumber `Ω_w = 2π/λ` [rad/m].
    pub fn wavenumber(&self) -> f64 {
        TAU / self.wavelength
    }
}

impl RoadProfile for HarmonicRoad {
    fn elevation(&self, x: f64) -> f64 {
        self.amplitude * (self.wavenumber() * x + self.phase).cos()
    }

    fn slope(&self, x: f64) -> f64 {
        -self.amplitude * self.wavenumber() * (self.wavenumber() * x + self.phase).sin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_is_the_derivative_of_elevation() {
        let road = HarmonicRoad {
            amplitude: 0.01,
            wavelength: 2.0,
            phase: 0.3,
        };
        let (x, h) = (0.7, 1e-6);
        let fd = (road.elevation(x + h) - road.elevation(x - h)) / (2.0 * h);
        // central difference error ~ h² u''' ≈ 1e-12·0.3; relative 1e-8 is generous and meaningful
        assert!((fd - road.slope(x)).abs() <= 1e-8 * road.slope(x).abs());
    }
}
