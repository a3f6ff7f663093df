//! The root error type and its mapping to the CLI's exit codes.

use std::path::PathBuf;

/// A bad value in a scenario: the dotted field path and what is wrong with it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{message}", if path.is_empty() { String::new() } else { format!("{path}: ") })]
pub struct ScenarioError {
    /// Dotted path of the offending field, e.g. `vehicle.front.suspension.stiffness`.
    pub path: String,
    /// What is wrong, with the value found.
    pub message: String,
}

impl ScenarioError {
    /// A new error at `path`.
    pub fn new(path: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            path: path.into(),
            message: message.into(),
        }
    }
}

/// Everything that can go wrong in washboard's root crate.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scenario (or a `--set` override) is invalid: exit code 2.
    #[error("{file}: {source}")]
    Scenario {
        /// The scenario file.
        file: PathBuf,
        /// The field and the problem.
        source: ScenarioError,
    },
    /// The scenario is invalid where the file is not known here (the plan stage): exit code 2.
    /// [`Error::in_file`] names the file.
    #[error("{0}")]
    Invalid(ScenarioError),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Vehicle `vehicle` (1-based) of a campaign failed its passage: exit code 1.
    #[error("vehicle {vehicle}: {source}{diagnosis}")]
    Vehicle {
        /// The vehicle number.
        vehicle: usize,
        /// Why, from the passages before it (empty when nothing is known).
        diagnosis: String,
        /// What went wrong.
        source: washboard_passage::PassageError,
    },
    /// A passage failed outside a campaign.
    #[error(transparent)]
    Passage(#[from] washboard_passage::PassageError),
    /// The road crate failed.
    #[error(transparent)]
    Road(#[from] washboard_road::RoadError),
    /// The spectrum crate failed.
    #[error(transparent)]
    Spectrum(#[from] washboard_spectrum::SpectrumError),
    /// The harmonic-balance or linear-response crate failed.
    #[error(transparent)]
    Harmonic(#[from] washboard_harmonic::HarmonicError),
    /// The integrator failed.
    #[error(transparent)]
    Integrator(#[from] washboard_integrator::IntegratorError),
    /// The vehicle crate failed (exact or general path).
    #[error(transparent)]
    Hybrid(#[from] washboard_vehicle::hybrid::HybridError),
    /// A JSON text could not be written.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// The output folder is held by another run (its lock file exists and its process is
    /// alive): exit code 2.
    #[error(
        "{}: in use by another washboard run ({holder}); wait for it or choose another --out (the lock {} of a run that was killed on this host is taken over automatically once its process is gone; one from another host or container is not: delete it once that run is dead)",
        dir.display(),
        lock.display()
    )]
    OutputInUse {
        /// The output folder.
        dir: PathBuf,
        /// Who holds it: the lock file's pid, command and start time.
        holder: String,
        /// The lock file.
        lock: PathBuf,
    },
    /// A step of a study failed (`study` names it, e.g. `map` or `force trace`): exit code 1.
    #[error("{study}: {source}")]
    Study {
        /// The study or step.
        study: &'static str,
        /// Why (a crate's error, or the bad value as a [`ScenarioError`]).
        source: Box<Error>,
    },
    /// A study or option that needs something the scenario does not give (e.g. a linear
    /// deformation law, a quarter car): exit code 1.
    #[error("{what} needs {needs}")]
    Needs {
        /// What needs it (a study, `resume`).
        what: String,
        /// What it needs.
        needs: &'static str,
    },
    /// A study's computation was called with another study's scenario (a library misuse).
    #[error("{study}: the scenario's study is not `{study}`")]
    WrongStudy {
        /// The study that was called.
        study: &'static str,
    },
    /// A vehicle's loads or the road increments left the f64 range: exit code 1.
    #[error("vehicle {vehicle}: {source}: {why}")]
    Overflow {
        /// The vehicle number (1-based).
        vehicle: usize,
        /// The road crate's error naming the sample.
        source: washboard_road::RoadError,
        /// Why, and the cure.
        why: String,
    },
    /// The checkpoint writer thread panicked or stopped.
    #[error("the checkpoint writer {0}")]
    CheckpointWriter(&'static str),
    /// A JSON file could not be parsed.
    #[error("{}: {source}", path.display())]
    JsonFile {
        /// The file.
        path: PathBuf,
        /// The parser's error.
        source: serde_json::Error,
    },
    /// A sweep case panicked (the panic's message): exit code 101 for that case.
    #[error("panicked: {0}")]
    Panicked(String),
    /// The sweep's worker threads could not be started.
    #[error("cannot start {jobs} worker threads: {source}")]
    Threads {
        /// Threads asked for.
        jobs: usize,
        /// Rayon's error.
        source: rayon::ThreadPoolBuildError,
    },
    /// `merge` found cases that have not finished: exit code 1.
    #[error("{missing} of {total} cases have not finished (status `missing` in the table)")]
    SweepIncomplete {
        /// Cases without a result.
        missing: usize,
        /// Cases in the sweep.
        total: usize,
    },
    /// Some cases of a sweep failed: exit code 1.
    #[error(
        "{failed} of {selected} cases failed (exit code and first error line in case.json and sweep.csv)"
    )]
    SweepFailed {
        /// Failed cases.
        failed: usize,
        /// Cases run.
        selected: usize,
    },
    /// A plot could not be drawn or rendered.
    #[error(transparent)]
    Plot(#[from] washboard_plot::PlotError),
    /// A traffic class's passage could not be built at a drawn speed: exit code 1.
    #[error("traffic class `{class}` at {speed} m/s: {source}")]
    ClassPassage {
        /// The class name.
        class: String,
        /// The drawn speed [m/s].
        speed: f64,
        /// Why.
        source: washboard_passage::PassageError,
    },
    /// An OpenCRG file could not be formatted.
    #[error("{file}: {source}")]
    Crg {
        /// The file name.
        file: String,
        /// The road crate's error.
        source: washboard_road::RoadError,
    },
    /// A measured road file (`x,u` lines) has a line that is not two numbers.
    #[error("{}: not an x,u line: `{line}`", path.display())]
    RoadLine {
        /// The file.
        path: PathBuf,
        /// The line.
        line: String,
    },
}

impl Error {
    /// A failed step `study` of a study, with its cause.
    pub fn study(study: &'static str, source: impl Into<Error>) -> Self {
        Error::Study {
            study,
            source: Box::new(source.into()),
        }
    }

    /// A failed step `study` whose cause is a bad value (`message`, naming the field where
    /// there is one).
    pub fn study_value(study: &'static str, message: impl Into<String>) -> Self {
        Self::study(study, Error::Invalid(ScenarioError::new("", message)))
    }
}

impl Error {
    /// The CLI exit code of this error: 2 for bad input, 1 for a failed run.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Scenario { .. } | Error::Invalid(_) | Error::OutputInUse { .. } => 2,
            _ => 1,
        }
    }

    /// Names `file` in an [`Error::Invalid`] (making it an [`Error::Scenario`]); other errors
    /// are returned unchanged.
    pub fn in_file(self, file: impl Into<PathBuf>) -> Self {
        match self {
            Error::Invalid(source) => Error::Scenario {
                file: file.into(),
                source,
            },
            e => e,
        }
    }

    /// An I/O error at `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}
