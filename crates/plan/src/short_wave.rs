//! The short-wave report of a multipass plan: the linear per-pass growth factor at its largest
//! over the ring's resolved modes, and at the base wavenumber.

use crate::TheoryError;
use crate::pass_theory::PassTheory;
use crate::road_laws::RoadLaws;
use washboard_harmonic::linear::LinearVehicle;
use washboard_scenario::Scenario;

/// The linear per-pass growth factor `|1 + p G(k) T(k)|` ([`crate::pass_theory`]; a fleet's
/// share-weighted geometric mean) at its largest over the resolved wavenumbers of the ring
/// (bins 1..=N/2), with where it lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortWave {
    /// The largest growth factor [-].
    pub max_growth_factor: f64,
    /// Its wavenumber [rad/m].
    pub wavenumber: f64,
    /// Its FFT bin.
    pub bin: usize,
    /// True when it lies at the Nyquist bin N/2.
    pub at_nyquist: bool,
    /// The growth factor at the base wavenumber [-].
    pub base_growth_factor: f64,
}

/// The report of the scenario's one vehicle class with its road laws and rigid-wheel deposit.
pub(crate) fn short_wave(
    s: &Scenario,
    linear: &LinearVehicle,
    laws: &RoadLaws,
    envelope: f64,
) -> Result<ShortWave, TheoryError> {
    let theory = PassTheory::single(
        linear,
        s.speed,
        s.vehicle.contact_length(),
        s.deformation.p(),
        s.road.spacing(),
    )
    .with_laws(laws)
    .with_envelope(envelope);
    ShortWave::of(&theory, s)
}

impl ShortWave {
    /// The report of `theory` over the ring of `s`: its per-pass growth factor
    /// ([`PassTheory::growth`]) at its largest over bins 1..=N/2 and at the base wavenumber.
    ///
    /// # Errors
    /// A gain that does not exist (named with its class).
    pub fn of(theory: &PassTheory<'_>, s: &Scenario) -> Result<Self, TheoryError> {
        let m = theory
            .max_over_ring(s.road.samples(), s.road.wavenumber(), |t, k| t.growth(k))
            .map_err(|e| TheoryError::ShortWave(Box::new(e)))?;
        Ok(Self {
            max_growth_factor: m.max,
            wavenumber: m.wavenumber,
            bin: m.bin,
            at_nyquist: m.at_nyquist,
            base_growth_factor: m.base,
        })
    }
}
