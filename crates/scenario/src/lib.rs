//! The scenario contract (docs/scenarios.md): JSON → validated [`Scenario`].
//!
//! Parsing keeps the dotted path of every field so that each error names it
//! (`vehicle.front.suspension.stiffness: must be > 0, got -4`). Unknown fields are errors.
//! `--set PATH=VALUE` overrides are applied to the JSON tree before parsing, so they are
//! validated exactly like the file's own values.

use serde::Deserialize;
use washboard_error::ScenarioError;
use washboard_vehicle::{ContactLaw, HalfCar, QuarterCar, Wheel};

pub mod deposition;
pub mod groups;
pub mod ignored;
pub mod json;
pub mod limits;
mod overrides;
mod parse;
pub mod path;
mod road;
pub mod road_laws;
mod road_samples;
pub mod stability;
pub mod stop;
pub mod track;
pub mod traffic;
mod vehicle;
mod wheel;
pub use deposition::{DepositionSpec, LoadBasis};
pub use overrides::apply_override;
pub use parse::from_value;
use parse::{count, finite, join, parse_at, positive, split_tag, unknown_kind};
use road::RawRoad;
pub use road_laws::{HardeningSpec, RelaxationSpec, RoadLawsSpec, TransportSpec};

/// A validated scenario, SI units throughout.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Name of the run (defaults to the file stem); the default output folder is `out/<name>/`.
    pub name: String,
    /// Free text: what the scenario reproduces and which parameters were chosen.
    pub description: Option<String>,
    /// The vehicle. With `traffic`: the first class's vehicle (the reference vehicle of the
    /// dimensionless groups and of every check of one vehicle).
    pub vehicle: VehicleSpec,
    /// The road ring.
    pub road: RoadSpec,
    /// Vehicle speed v [m/s]. With `traffic`: the first class's reference speed
    /// ([`traffic::SpeedSpec::reference`]).
    pub speed: f64,
    /// Mixed traffic in place of the top-level `vehicle` and `speed` (`multipass` only).
    pub traffic: Option<traffic::TrafficSpec>,
    /// The permanent deformation law Δu(N) (default: linear with p = 0, a rigid road).
    pub deformation: DeformationSpec,
    /// How the lap's loads enter the law: `deformation.load` and `deformation.decay`.
    pub deposition: DepositionSpec,
    /// Solver settings.
    pub solver: SolverSpec,
    /// Gravitational acceleration g [m/s²] for the static wheel load (default 9.81).
    pub gravity: f64,
    /// What to compute.
    pub study: StudySpec,
}

/// The vehicle model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VehicleSpec {
    /// The quarter car of the paper's §3.
    QuarterCar {
        /// Mass and suspension (with a wheel: the sprung body and the suspension between body
        /// and wheel).
        car: QuarterCar,
        /// Tyre contact patch length a [m] (0: point contact).
        contact_length: f64,
        /// The unsprung wheel and its tyre (`None`: the paper's lumped model).
        wheel: Option<Wheel>,
        /// How the wheel meets the road (`vehicle.contact`, default unilateral).
        contact: ContactLaw,
        /// The rigid wheel's radius R [m] where `vehicle.contact_model` is `"rigid_wheel"`
        /// (the wheel follows the road's envelope, point contact); `None`: the patch.
        rigid_wheel: Option<f64>,
    },
    /// The pitch-plane half car of the paper's §2.
    HalfCar {
        /// Mass, inertia, axles (with wheels: the sprung body).
        car: HalfCar,
        /// Tyre contact patch length a [m] (0: point contact).
        contact_length: f64,
        /// The front and rear wheels with their tyres (`None`: the paper's lumped model).
        wheels: Option<[Wheel; 2]>,
        /// How the wheels meet the road (`vehicle.contact`, default unilateral).
        contact: ContactLaw,
    },
}

impl VehicleSpec {
    /// Tyre contact patch length a [m].
    pub fn contact_length(&self) -> f64 {
        match self {
            VehicleSpec::QuarterCar { contact_length, .. }
            | VehicleSpec::HalfCar { contact_length, .. } => *contact_length,
        }
    }

    /// How the wheels meet the road.
    pub fn contact(&self) -> ContactLaw {
        match self {
            VehicleSpec::QuarterCar { contact, .. } | VehicleSpec::HalfCar { contact, .. } => {
                *contact
            }
        }
    }

    /// The rigid wheel's radius R [m] (`vehicle.contact_model: "rigid_wheel"`), if any.
    pub fn rigid_wheel(&self) -> Option<f64> {
        match self {
            VehicleSpec::QuarterCar { rigid_wheel, .. } => *rigid_wheel,
            VehicleSpec::HalfCar { .. } => None,
        }
    }

    /// True when the vehicle has wheels and tyres (the two-mass models).
    pub fn has_wheels(&self) -> bool {
        match self {
            VehicleSpec::QuarterCar { wheel, .. } => wheel.is_some(),
            VehicleSpec::HalfCar { wheels, .. } => wheels.is_some(),
        }
    }

    /// True when every suspension element is linear (no ζ, R or cubic term).
    pub fn is_linear(&self) -> bool {
        match self {
            VehicleSpec::QuarterCar { car, .. } => car.suspension.is_linear(),
            VehicleSpec::HalfCar { car, .. } => {
                car.front.suspension.is_linear() && car.rear.suspension.is_linear()
            }
        }
    }

    /// Total mass m [kg] carried by the wheels (static load m·g; the wheels' own masses
    /// included).
    pub fn mass(&self) -> f64 {
        match self {
            VehicleSpec::QuarterCar { car, wheel, .. } => car.mass + wheel.map_or(0.0, |w| w.mass),
            VehicleSpec::HalfCar { car, wheels, .. } => {
                car.mass + wheels.map_or(0.0, |[f, r]| f.mass + r.mass)
            }
        }
    }
}

/// The road ring: `ring_wavelengths` base wavelengths, `samples_per_wavelength` samples each
/// (given so, or derived from `road.length` and `road.spacing`: see `scenario/road.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct RoadSpec {
    /// The initial profile.
    pub profile: ProfileSpec,
    /// Number n_w of base wavelengths on the ring.
    pub ring_wavelengths: usize,
    /// Samples per base wavelength.
    pub samples_per_wavelength: usize,
}

impl RoadSpec {
    /// Sample spacing Δx [m].
    pub fn spacing(&self) -> f64 {
        self.profile.wavelength() / self.samples_per_wavelength as f64
    }

    /// Number of samples on the ring.
    pub fn samples(&self) -> usize {
        self.ring_wavelengths * self.samples_per_wavelength
    }

    /// Base wavenumber Ω_w = 2π/λ [rad/m].
    pub fn wavenumber(&self) -> f64 {
        std::f64::consts::TAU / self.profile.wavelength()
    }
}

/// The initial road profile.
#[derive(Debug, Clone, PartialEq)]
pub enum ProfileSpec {
    /// `u0(x) = amplitude · cos(2π x / wavelength + phase)`.
    Harmonic {
        /// Base wavelength λ [m].
        wavelength: f64,
        /// Amplitude û [m].
        amplitude: f64,
        /// Phase φ [rad].
        phase: f64,
    },
    /// A measured profile read from a text file of `x, u` rows (or of rows with more columns,
    /// two of them picked by `columns`), any spacing, resampled onto the ring as one period
    /// (see `washboard_road::import`).
    File {
        /// Path of the CSV file (relative paths are relative to the scenario file).
        path: std::path::PathBuf,
        /// Base wavelength λ [m] whose harmonics are tracked (default with `road.length`: the
        /// ring length).
        wavelength: f64,
        /// Reference amplitude û [m] for the dimensionless groups (default: the base harmonic's).
        amplitude: Option<f64>,
        /// Unit of each column (`road.profile.unit`: `"m"`, default, or `"mm"` for both, or
        /// `{"x": …, "u": …}`).
        unit: washboard_road::ColumnUnits,
        /// The columns holding x and u (`road.profile.columns`; `None`: exactly two columns
        /// `x, u`).
        columns: Option<washboard_road::Columns>,
    },
    /// A measured profile given inline (`road.profile.x`, `.u`: lists, e.g. NumPy arrays from
    /// Python), read as a file profile's two columns are: strictly increasing x, any spacing,
    /// resampled onto the ring as one period.
    Samples {
        /// Positions [m], strictly increasing (at least 4).
        x: Vec<f64>,
        /// Elevations [m], one per position.
        u: Vec<f64>,
        /// Base wavelength λ [m] whose harmonics are tracked (default with `road.length`: the
        /// ring length).
        wavelength: f64,
        /// Reference amplitude û [m] for the dimensionless groups (default: the base harmonic's).
        amplitude: Option<f64>,
    },
    /// An ISO 8608 random road (`washboard_road::iso8608`).
    Iso8608 {
        /// PSD `G_d(n0)` [m³], waviness, seed, band [m] and amplitude law.
        road: washboard_road::Iso8608Road,
        /// The class `road.profile.class` named, if the PSD was given that way.
        class: Option<washboard_road::RoughnessClass>,
        /// Base wavelength λ [m] whose harmonics are tracked (default: the ring length, so that
        /// harmonic j is the ring mode of wavelength L/j).
        wavelength: f64,
    },
}

impl ProfileSpec {
    /// Base wavelength λ [m].
    pub fn wavelength(&self) -> f64 {
        match self {
            ProfileSpec::Harmonic { wavelength, .. }
            | ProfileSpec::File { wavelength, .. }
            | ProfileSpec::Samples { wavelength, .. }
            | ProfileSpec::Iso8608 { wavelength, .. } => *wavelength,
        }
    }

    /// Reference amplitude û [m] where it is known from the scenario alone.
    pub fn amplitude(&self) -> Option<f64> {
        match self {
            ProfileSpec::Harmonic { amplitude, .. } => Some(*amplitude),
            ProfileSpec::File { amplitude, .. } | ProfileSpec::Samples { amplitude, .. } => {
                *amplitude
            }
            ProfileSpec::Iso8608 { .. } => None,
        }
    }
}

/// The permanent deformation law applied after every passage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DeformationSpec {
    /// `Δu = p·N`, p [m/N].
    Linear {
        /// Deformation factor p [m/N].
        p: f64,
    },
    /// `Δu = p·sgn(N)·|N|^k`, p [m/N^k].
    Power {
        /// Deformation factor p [m/N^k].
        p: f64,
        /// Exponent k [-].
        exponent: f64,
    },
}

impl DeformationSpec {
    /// The factor p (its units depend on the law).
    pub fn p(&self) -> f64 {
        match self {
            DeformationSpec::Linear { p } | DeformationSpec::Power { p, .. } => *p,
        }
    }
}

/// Which integrator drives the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverMethod {
    /// The exact per-interval propagation for the piecewise-linear quarter car, else Dopri5.
    Auto,
    /// Exact per-knot-interval propagation (quarter car without cubic spring only).
    Exact,
    /// Event-aware Dormand–Prince 5(4).
    Dopri5,
    /// Event-aware Dormand–Prince 8(5,3).
    Dop853,
}

/// Approach laps of a transient passage by default (`solver.approach_laps`): two laps from
/// the static entry state let the entry transient of a damped car decay by the square of its
/// per-lap factor before the recorded lap (docs/numerics.md).
pub const DEFAULT_APPROACH_LAPS: usize = 2;

/// What a multipass passage records (`solver.passage`; see docs/numerics.md, "Passages").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PassageChoice {
    /// The periodic lap where one is found within `solver.max_laps`, else the transient one
    /// (with a warning and a count in the summary): the default.
    Auto,
    /// The periodic lap of the vehicle circling the ring; a run stops where none is found.
    Periodic,
    /// The lap after `solver.approach_laps` laps from the vehicle's static entry state: what one
    /// vehicle leaves on a road whose motion need not settle.
    Transient,
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSpec {
    /// Relative tolerance of the adaptive integrator.
    pub rtol: f64,
    /// Absolute tolerance of the adaptive integrator [state units].
    pub atol: f64,
    /// Integrator choice.
    pub method: SolverMethod,
    /// Relative residual at which a lap (period) start state counts as repeating.
    pub steady_tol: f64,
    /// Most run-in laps (periods) before a steady state is declared not found.
    pub max_laps: usize,
    /// What a multipass passage records: periodic, transient or auto (the default).
    pub passage: PassageChoice,
    /// Laps of the ring a transient passage drives from its entry state before the recorded
    /// one (default 2).
    pub approach_laps: usize,
}

impl Default for SolverSpec {
    fn default() -> Self {
        // rtol 1e-9 / atol 1e-12 give ≥ 8 correct digits on the reference problems (see the
        // integrator's tests); a steady-state residual of 1e-10 lies below that.
        Self {
            rtol: 1e-9,
            atol: 1e-12,
            method: SolverMethod::Auto,
            steady_tol: 1e-10,
            max_laps: 500,
            passage: PassageChoice::Auto,
            approach_laps: DEFAULT_APPROACH_LAPS,
        }
    }
}

/// A dimensionless group that a map varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MapGroup {
    /// η: varies the speed.
    Eta,
    /// μ = J/(m s_f²): varies the inertia.
    Mu,
    /// ξ = c_r/c_f: varies the rear stiffness (d_r/c_r kept).
    Xi,
    /// γ = s_r/s_f: varies the rear distance.
    Gamma,
    /// β̂ = 2κβ: varies both dampings, d/c equal.
    BetaHat,
}

/// A dimensionless group of the quarter car that `hb_validation` varies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QuarterGroup {
    /// η = vΩ_w/ω0: varies the speed.
    Eta,
    /// β = d/(m ω0): varies the damping.
    Beta,
    /// ζ: the bilinear ratio.
    Zeta,
    /// r = R/(c û): varies the friction force.
    R,
}

/// One axis of a map: `n` values of `group` from `from` to `to`, evenly spaced.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis<G> {
    /// The group varied along this axis.
    pub group: G,
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// Number of values (≥ 2).
    pub n: usize,
}

impl<G> Axis<G> {
    /// The `n` evenly spaced values `from + step·i` from `from` to `to`, each rounded to 15
    /// significant digits: the value a user writes (0.9, not `8·0.1 + 0.1` =
    /// 0.9000000000000001), never further than 5·10⁻¹⁶ relative from the computed grid point.
    pub fn values(&self) -> Vec<f64> {
        let step = (self.to - self.from) / (self.n - 1) as f64;
        (0..self.n)
            .map(|i| decimal(self.from + step * i as f64))
            .collect()
    }
}

/// `x` rounded to 15 significant digits (the nearest double of its short decimal form, where it
/// has one); non-finite values as they are.
fn decimal(x: f64) -> f64 {
    format!("{x:.14e}").parse().unwrap_or(x)
}

/// What a map shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
pub enum MapQuantity {
    /// The amplification V.
    #[serde(rename = "V")]
    Amplification,
    /// sgn(V − 1).
    #[serde(rename = "growth_sign")]
    GrowthSign,
    /// The phase shift Δε [rad].
    #[serde(rename = "delta_eps")]
    DeltaEps,
}

/// The study to run and its own inputs.
#[derive(Debug, Clone, PartialEq)]
pub enum StudySpec {
    /// V and Δε of one passage (linear vehicle).
    Amplification,
    /// A quantity over two dimensionless groups.
    Map {
        /// What is shown.
        quantity: MapQuantity,
        /// Horizontal axis.
        x: Axis<MapGroup>,
        /// Vertical axis.
        y: Axis<MapGroup>,
    },
    /// The quarter car's steady state on the harmonic road, numeric and harmonic balance.
    SteadyState {
        /// Force harmonics 0..H reported.
        harmonics: usize,
        /// Harmonics of the multi-harmonic balance.
        mhb_harmonics: usize,
    },
    /// First-order and multi-harmonic balance against the time domain over two groups.
    HbValidation {
        /// Horizontal axis.
        x: Axis<QuarterGroup>,
        /// Vertical axis.
        y: Axis<QuarterGroup>,
        /// Force harmonics 0..H compared.
        harmonics: usize,
        /// Harmonics of the multi-harmonic balance.
        mhb_harmonics: usize,
    },
    /// K vehicles, one after another, each deforming the road.
    Multipass {
        /// Number of vehicles K.
        vehicles: usize,
        /// Harmonics 1..H of the base wavenumber tracked (also the multi-harmonic balance's H in
        /// the cascade prediction).
        harmonics: usize,
        /// When the run ends before K vehicles (see [`stop`]).
        stop: stop::StopSpec,
        /// Write the road after every this many vehicles to `roads.csv` (`None`: no snapshots).
        snapshot_every: Option<usize>,
        /// Represented passes per simulated passage M ≥ 1 (`study.passes_per_vehicle`; `vehicles`
        /// counts simulated passages, K·M are represented).
        passes_per_vehicle: usize,
        /// The modes the cascade follows (`study.track`, resolved to the road's default).
        track: track::TrackSpec,
    },
    /// The linear per-pass growth of a flat road's modes against speed, and the critical speed
    /// below which every mode decays.
    Stability(stability::StabilitySpec),
}

impl StudySpec {
    /// The study's `type` string as written in scenarios and summaries.
    pub fn kind(&self) -> &'static str {
        match self {
            StudySpec::Amplification => "amplification",
            StudySpec::Map { .. } => "map",
            StudySpec::SteadyState { .. } => "steady_state",
            StudySpec::HbValidation { .. } => "hb_validation",
            StudySpec::Multipass { .. } => "multipass",
            StudySpec::Stability(_) => "stability",
        }
    }
}

#[cfg(test)]
mod lib_tests;
