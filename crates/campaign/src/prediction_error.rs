//! Why an analytic prediction of the cascade is not available (the Display text is what the
//! summary's `predictions.<name>.error` says).

use washboard_harmonic::HarmonicError;
use washboard_plan::TheoryError;

/// Why a prediction ([`crate::Prediction`]) has no tables.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PredictionError {
    /// The power law has no linear factor to predict with.
    #[error("predictions need the linear deformation law")]
    PowerLaw,
    /// A decay makes the law's factor change every pass.
    #[error(
        "deformation.decay changes the law's factor every pass; the predictions assume a constant p"
    )]
    Decay,
    /// Hardening makes the law's factor change every pass.
    #[error(
        "deformation.hardening changes the law's factor every pass; the linear prediction assumes a constant p"
    )]
    Hardening,
    /// The harmonic-balance cascades know the vertical law only, not the road laws.
    #[error(
        "the harmonic-balance cascades model the vertical law alone, not deformation.relaxation, .transport or .hardening"
    )]
    VerticalLawOnly,
    /// Neither harmonic balance (the lumped quarter car) nor the linear theory (a linear
    /// vehicle) applies to the vehicle.
    #[error(
        "harmonic balance is implemented for the lumped quarter car (no wheel) and the linear theory for linear vehicles; this vehicle has neither"
    )]
    NoModel,
    /// The harmonic-balance cascades assume one vehicle; traffic has only the linear one.
    #[error(
        "the harmonic-balance cascades assume one quarter car at one speed; with traffic only the linear cascade (the product of each pass's linear factor) is predicted"
    )]
    OneVehicleOnly,
    /// Traffic class `name` is not linear, so the fleet has no linear cascade.
    #[error("the linear cascade needs every traffic class linear; `{name}` is not")]
    NonlinearClass {
        /// The class's name.
        name: String,
    },
    /// The linear theory of a pass has no value (no linear part, a gain that does not exist).
    #[error(transparent)]
    Theory(#[from] TheoryError),
    /// The harmonic crate's cascade or groups failed.
    #[error(transparent)]
    Harmonic(#[from] HarmonicError),
}

#[cfg(test)]
mod tests {
    use super::PredictionError;
    use serde_json::json;
    use washboard_plan::MultipassPlan;

    /// A two-class fleet on a harmonic ring: `car` with the bilinear damping ζ = `bilinear`,
    /// `truck` linear, under the deformation law `law`.
    fn fleet_plan(bilinear: f64, law: serde_json::Value) -> MultipassPlan {
        let car = |mass: f64, bilinear: f64| {
            json!({ "type": "quarter_car", "mass": mass, "contact_length": 0.5,
                    "suspension": { "stiffness": 1.0, "damping": 0.3, "bilinear": bilinear } })
        };
        let v = json!({
            "road": { "profile": { "type": "harmonic", "wavelength": 6.0, "amplitude": 1.0 },
                      "ring_wavelengths": 2, "samples_per_wavelength": 16 },
            "deformation": law,
            "study": { "type": "multipass", "vehicles": 2, "harmonics": 2 },
            "traffic": { "seed": 1, "classes": [
                { "name": "car", "share": 0.5, "vehicle": car(1.0, bilinear), "speed": 0.8 },
                { "name": "truck", "share": 0.5, "vehicle": car(2.0, 0.0), "speed": 0.6 } ] }
        });
        MultipassPlan::new(&washboard_scenario::from_value(v, "t").unwrap()).unwrap()
    }

    fn errors(plan: &MultipassPlan) -> Vec<(&'static str, Option<String>)> {
        let fleet = plan.fleet.as_ref().expect("traffic");
        crate::fleet::predictions(plan, fleet, &plan.initial, 2)
            .into_iter()
            .map(|p| (p.name, p.result.err().map(|e| e.to_string())))
            .collect()
    }

    #[test]
    fn a_nonlinear_class_is_named_and_harmonic_balance_refused() {
        let plan = fleet_plan(0.5, json!({ "law": "linear", "p": 0.01 }));
        let fleet = plan.fleet.as_ref().unwrap();
        let p = crate::fleet::predictions(&plan, fleet, &plan.initial, 2);
        let name = String::from("car");
        assert_eq!(p[0].result, Err(PredictionError::NonlinearClass { name }));
        assert_eq!(
            errors(&plan),
            [
                (
                    "linear",
                    Some("the linear cascade needs every traffic class linear; `car` is not".into())
                ),
                ("hb1", Some("the harmonic-balance cascades assume one quarter car at one speed; with traffic only the linear cascade (the product of each pass's linear factor) is predicted".into())),
            ]
        );
    }

    #[test]
    fn a_linear_fleet_has_its_cascade_and_the_power_law_none() {
        let linear = fleet_plan(0.0, json!({ "law": "linear", "p": 0.01 }));
        assert_eq!(errors(&linear)[0], ("linear", None));
        let power = fleet_plan(0.0, json!({ "law": "power", "p": 0.01, "exponent": 1.5 }));
        assert_eq!(
            errors(&power),
            [(
                "linear",
                Some("predictions need the linear deformation law".into())
            )]
        );
    }
}
