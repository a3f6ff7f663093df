//! The crate's error type.

use std::path::PathBuf;

/// Everything that can go wrong in `washboard-road`; every variant names the offending value.
#[derive(Debug, thiserror::Error)]
pub enum RoadError {
    /// A scalar parameter is out of its domain (non-finite, non-positive, …).
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Name of the parameter as in the API (e.g. `"spacing"`).
        name: &'static str,
        /// The value given.
        value: f64,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// Fewer samples than the operation needs.
    #[error("{what} needs at least {min} samples, got {got}")]
    TooFewSamples {
        /// The operation or object (e.g. `"periodic cubic spline"`).
        what: &'static str,
        /// The minimum number of samples.
        min: usize,
        /// The number given.
        got: usize,
    },
    /// Two sequences that must have the same length do not.
    #[error("length mismatch in {what}: expected {expected}, got {got}")]
    LengthMismatch {
        /// What was compared (e.g. `"loads vs ring samples"`).
        what: &'static str,
        /// The required length.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// The sample count is not a whole number of base wavelengths.
    #[error(
        "{samples} samples are not a whole number of samples per wavelength for {ring_wavelengths} ring wavelengths"
    )]
    NotDivisible {
        /// Number of samples N.
        samples: usize,
        /// Number of base wavelengths n_w on the ring.
        ring_wavelengths: usize,
    },
    /// An input value (sample or load) is NaN or infinite.
    #[error("non-finite {what} at index {index}: {value}")]
    NonFinite {
        /// What the value is (`"sample"`, `"load"`, …).
        what: &'static str,
        /// Its index in the input slice.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A computed result would be NaN or infinite (overflow); nothing was changed.
    #[error("deformation law gives a non-finite increment at sample {index} (load {load} N)")]
    NonFiniteIncrement {
        /// Sample index.
        index: usize,
        /// The load N [N] there.
        load: f64,
    },
    /// An iterative method did not meet its tolerance within its iteration bound; the input
    /// may have been partly processed (see the method's documentation).
    #[error("{what} did not converge within {limit} iterations")]
    NoConvergence {
        /// The method (e.g. `"slope limit"`).
        what: &'static str,
        /// The iteration bound that was reached.
        limit: usize,
    },
    /// An index (e.g. a contact sample) lies outside the ring.
    #[error("{what}: index {index} at position {position} is outside 0..{len}")]
    IndexOutOfRange {
        /// What the index is (e.g. `"contact sample"`).
        what: &'static str,
        /// Where in the input slice it was found.
        position: usize,
        /// The index given.
        index: usize,
        /// The number of samples.
        len: usize,
    },
    /// Reading or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A profile path names something other than a regular file (a FIFO, a device such as
    /// `/dev/zero`, a folder): reading it could block forever or never end.
    #[error("{path}: not a regular file ({kind}); a profile must be a regular CSV file")]
    NotARegularFile {
        /// The path.
        path: PathBuf,
        /// What it is instead (`"a FIFO"`, `"a device"`, `"a folder"`, …).
        kind: &'static str,
    },
    /// A profile file is larger than [`crate::io::MAX_PROFILE_BYTES`].
    #[error("{path}: {size} bytes exceed the profile size limit of {limit} bytes")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size, or the bytes read before the limit was hit [bytes].
        size: u64,
        /// The limit [bytes].
        limit: u64,
    },
    /// A CSV line could not be understood.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The x column of a CSV profile is not equally spaced.
    #[error(
        "{path}:{line}: x = {x} breaks the equal spacing (expected {expected}, spacing {spacing})"
    )]
    UnequalSpacing {
        /// The file.
        path: PathBuf,
        /// 1-based line number of the first violation.
        line: usize,
        /// The x found there [m].
        x: f64,
        /// The x equal spacing requires there [m].
        expected: f64,
        /// The spacing Δx from the first and last x [m].
        spacing: f64,
    },
}
