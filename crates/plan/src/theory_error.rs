//! Why the linear theory of a pass ([`crate::pass_theory`]) has no value: the family of errors
//! of the vehicle's linear part, the passage gain, the short-wave report and the pass-scaling
//! estimate, each with the context its caller names (the Display text is the report's).

use washboard_harmonic::HarmonicError;

/// Why a linear-theory quantity (a linear part, a per-pass factor, a report over the ring) does
/// not exist.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TheoryError {
    /// The vehicle has no linear part: its linear response refused it.
    #[error("linear response: {0}")]
    LinearResponse(HarmonicError),
    /// A passage gain that does not exist (an undamped resonance, an operating point out of
    /// its domain).
    #[error(transparent)]
    Gain(HarmonicError),
    /// A ring of `samples` samples resolves no wavenumber (bins 1..=N/2 are empty).
    #[error("a ring of {samples} samples resolves no wavenumber")]
    NoWavenumber {
        /// The ring's samples N.
        samples: usize,
    },
    /// The power law has no per-mode factor, so no linear growth factor bounds pass scaling.
    #[error("the power law has no linear growth factor to bound it by")]
    PowerLaw,
    /// The error of traffic class `name`.
    #[error("class `{name}`: {source}")]
    Class {
        /// The class's name.
        name: String,
        /// Its error.
        source: Box<TheoryError>,
    },
    /// The error of a factor at a drawn speed `speed` [m/s].
    #[error("at {speed} m/s: {source}")]
    AtSpeed {
        /// The speed [m/s].
        speed: f64,
        /// The error there.
        source: Box<TheoryError>,
    },
    /// The error of the short-wave report's growth factor over the ring.
    #[error("short-wave growth: {0}")]
    ShortWave(Box<TheoryError>),
    /// The error of the pass-scaling estimate's passage gain over the ring.
    #[error("passage gain: {0}")]
    PassageGain(Box<TheoryError>),
}

impl TheoryError {
    /// The error named with traffic class `name` (unchanged for the unnamed single vehicle,
    /// `name` empty).
    pub fn in_class(self, name: &str) -> Self {
        match name {
            "" => self,
            name => Self::Class {
                name: name.to_owned(),
                source: Box::new(self),
            },
        }
    }

    /// The error of a factor at the drawn speed `speed` [m/s].
    pub fn at_speed(self, speed: f64) -> Self {
        Self::AtSpeed {
            speed,
            source: Box::new(self),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::TheoryError;
    use crate::pass_theory::{PassTheory, TheoryClass};
    use washboard_harmonic::linear::LinearVehicle;
    use washboard_vehicle::{QuarterCar, Suspension};

    fn linear(damping: f64) -> LinearVehicle {
        LinearVehicle::quarter(&QuarterCar {
            mass: 1.0,
            suspension: Suspension::linear(1.0, damping),
        })
        .unwrap()
    }

    /// Two classes at 1 m/s, the second undamped: at k = 1 rad/m it is driven at its natural
    /// frequency √(c/m) = 1 rad/s, where its gain does not exist.
    fn fleet<'a>(damped: &'a LinearVehicle, bare: &'a LinearVehicle) -> PassTheory<'a> {
        let class = |name, linear| TheoryClass {
            name,
            share: 0.5,
            linear,
            speed: 1.0,
            contact_length: 0.0,
            transport: 0.0,
            envelope: 0.0,
        };
        PassTheory {
            classes: vec![class("light", damped), class("bare", bare)],
            p: 0.01,
            spacing: 0.1,
            diffusivity: 0.0,
        }
    }

    const SINGULAR: &str =
        "the linear response is singular at angular frequency 1 rad/s (undamped resonance)";

    #[test]
    fn a_missing_gain_names_its_class() {
        let (damped, bare) = (linear(0.5), linear(0.0));
        let theory = fleet(&damped, &bare);
        assert!(theory.change(0, 1.0).is_ok());
        let e = theory.growth(1.0).unwrap_err();
        assert_eq!(e.to_string(), format!("class `bare`: {SINGULAR}"));
        // A single vehicle's class has no name: the gain's own text.
        let single = PassTheory::single(&bare, 1.0, 0.0, 0.01, 0.1);
        assert_eq!(single.change(0, 1.0).unwrap_err().to_string(), SINGULAR);
    }

    #[test]
    fn the_context_variants_prefix_the_text_their_callers_wrote() {
        let (damped, bare) = (linear(0.5), linear(0.0));
        let inner = fleet(&damped, &bare).rms_change(1.0).unwrap_err();
        let gain = TheoryError::PassageGain(Box::new(inner.clone()));
        assert_eq!(
            gain.to_string(),
            format!("passage gain: class `bare`: {SINGULAR}")
        );
        let short = TheoryError::ShortWave(Box::new(inner.clone()));
        assert_eq!(
            short.to_string(),
            format!("short-wave growth: class `bare`: {SINGULAR}")
        );
        assert_eq!(
            inner.at_speed(2.5).to_string(),
            format!("at 2.5 m/s: class `bare`: {SINGULAR}")
        );
    }

    #[test]
    fn a_ring_without_modes_is_refused() {
        let damped = linear(0.5);
        let theory = PassTheory::single(&damped, 1.0, 0.0, 0.01, 0.1);
        let e = theory
            .max_over_ring(1, 1.0, |t, k| t.growth(k))
            .unwrap_err();
        assert_eq!(e, TheoryError::NoWavenumber { samples: 1 });
        assert_eq!(e.to_string(), "a ring of 1 samples resolves no wavenumber");
    }
}
