//! Tolerant import of measured road profiles, resampled onto the ring.
//!
//! # Reading
//! Text of `x, u` rows in the stated [`LengthUnit`] (both columns, or one per column:
//! [`ColumnUnits`]), or of rows with more columns of which [`Columns`] picks x and u (by
//! 0-based index or header name: a survey `x, left, right` read one wheel path at a time), with
//! - any spacing: `x` only has to increase strictly;
//! - an optional header: a first non-blank line whose first field is not a number;
//! - separators `,`, `;`, spaces or tabs (runs of them count as one); `.` as decimal point;
//! - blank lines and lines starting with `#` ignored.
//!
//! Errors name the source and the 1-based line: a line without exactly two fields (with
//! [`Columns`]: without as many fields as the first data line), a field that
//! is not a number, NaN or infinity, an `x` that does not increase, fewer than 4 points (the last
//! line is named).
//!
//! # Onto the ring: how the ends are joined
//! The file's first point is put at ring position 0 and the profile is treated as **one period**
//! of the ring, length `L`, sampled at `x_i = i·L/N` by linear interpolation between the measured
//! points (it reproduces every measured value, adds no overshoot, and is exact to the precision
//! the file was written with — see the tests). Two cases, with `x0`/`x_last` the first/last `x`
//! and `S = x_last − x0` the span:
//! - `L ≤ S` (**truncated**): points beyond `x0 + L` are not used; the ring closes by joining
//!   `u(x0 + L)` (interpolated) to `u(x0)`.
//! - `S < L ≤ S + 2·h̄` (**bridged**, `h̄ = S/(points − 1)` the mean spacing): the gap from the
//!   last point to `x0 + L` is bridged by the straight line to the first point. A file written
//!   as one period without repeating its first point (`L = S + Δx`, the format of
//!   [`crate::io`]) is of this kind, and then reproduced sample for sample.
//!
//! A longer ring than that is an error (nothing to fill it with), and so is a span shorter than
//! one ring spacing.
//!
//! **What a non-periodic profile costs.** If the profile's ends do not meet, the ring carries a
//! step `J = u_end − u(x0)` (`u_end` the value at `x0 + L`, or the last point's when bridged) at
//! its seam: the resampled road is a periodic road plus a sawtooth of height `J`, which adds the
//! variance `J²/12` and, in every ring mode `m`, an amplitude `|J|/(π m)` (a `1/n²` PSD like the
//! `w = 2` roughness itself, so it biases the long waves most), and a slope spike `≈ J/Δx` the
//! IRI quarter car sees once per lap. [`JoinReport`] gives `J`, `J²/12` and the road's own
//! variance, so the caller can say how much of the spectrum is the seam.

use crate::{Ring, RoadError};
use std::path::Path;

/// The unit of both columns of a measured profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LengthUnit {
    /// Metres.
    #[default]
    Metre,
    /// Millimetres.
    Millimetre,
}

impl LengthUnit {
    /// `"m"` or `"mm"`; `None` otherwise.
    pub fn from_symbol(symbol: &str) -> Option<Self> {
        match symbol {
            "m" => Some(LengthUnit::Metre),
            "mm" => Some(LengthUnit::Millimetre),
            _ => None,
        }
    }

    /// `"m"` or `"mm"`: the symbol [`LengthUnit::from_symbol`] reads.
    pub fn symbol(self) -> &'static str {
        match self {
            LengthUnit::Metre => "m",
            LengthUnit::Millimetre => "mm",
        }
    }

    /// Metres per unit.
    pub fn metres(self) -> f64 {
        match self {
            LengthUnit::Metre => 1.0,
            LengthUnit::Millimetre => 1e-3,
        }
    }
}

/// A measured profile in metres: strictly increasing `x`, at least 4 points.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredProfile {
    /// Positions [m], strictly increasing.
    pub x: Vec<f64>,
    /// Elevations [m].
    pub u: Vec<f64>,
    /// 1-based line of each point in the source.
    pub lines: Vec<usize>,
    /// The source named in errors (the file path, or any label).
    pub source: std::path::PathBuf,
}

/// How the profile was fitted onto the ring (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JoinReport {
    /// Ring length L [m].
    pub ring_length: f64,
    /// Span S = x_last − x0 of the measured points [m].
    pub span: f64,
    /// Measured points beyond `x0 + L`, not used (truncated case).
    pub points_dropped: usize,
    /// Length bridged from the last point to `x0 + L` [m] (0 when truncated).
    pub gap: f64,
    /// The step at the seam `J = u_end − u(x0)` [m].
    pub jump: f64,
    /// `J²/12` [m²]: the variance the seam's sawtooth adds.
    pub seam_variance: f64,
    /// Variance of the resampled ring profile [m²] (seam included).
    pub variance: f64,
}

impl JoinReport {
    /// A warning when the seam's sawtooth carries more than `fraction` of the ring's variance
    /// (e.g. 0.01), saying how large the step is; `None` otherwise.
    pub fn warning(&self, fraction: f64) -> Option<String> {
        let share = if self.variance > 0.0 {
            self.seam_variance / self.variance
        } else {
            0.0
        };
        (share > fraction).then(|| {
            format!(
                "the measured profile's ends differ by {:.3e} m: the ring's seam adds a sawtooth of variance J²/12 = {:.3e} m², {:.1} % of the road's {:.3e} m² (every ring mode m gains |J|/(πm)); give a periodic profile or a road.length where its ends meet",
                self.jump,
                self.seam_variance,
                100.0 * share,
                self.variance
            )
        })
    }
}

/// A column of a measured profile: its 0-based index on a line, or its name in the header line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Column {
    /// The 0-based index of the field on each line.
    Index(usize),
    /// The field of the header line (split like the data lines) that holds this name.
    Name(String),
}

impl std::fmt::Display for Column {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Column::Index(i) => write!(f, "{i}"),
            Column::Name(name) => write!(f, "{name:?}"),
        }
    }
}

/// Which columns of a file with more than two hold the profile's `x` and `u`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Columns {
    /// The column of the position x (default the first, index 0).
    pub x: Column,
    /// The column of the elevation u (default the second, index 1).
    pub u: Column,
}

impl Default for Columns {
    fn default() -> Self {
        Columns {
            x: Column::Index(0),
            u: Column::Index(1),
        }
    }
}

/// The unit of each column of a measured profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ColumnUnits {
    /// Unit of the positions x.
    pub x: LengthUnit,
    /// Unit of the elevations u.
    pub u: LengthUnit,
}

impl ColumnUnits {
    /// The same unit for both columns.
    pub fn both(unit: LengthUnit) -> Self {
        ColumnUnits { x: unit, u: unit }
    }
}

/// Which column of the profile a [`ColumnError`] is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// The positions.
    X,
    /// The elevations.
    U,
}

impl Axis {
    /// `"x"` or `"u"`.
    pub fn name(self) -> &'static str {
        match self {
            Axis::X => "x",
            Axis::U => "u",
        }
    }
}

/// Why a measured profile could not be read.
#[derive(Debug)]
pub enum ImportError {
    /// A line of the file is wrong ([`RoadError::Parse`], naming the file and the line).
    Road(RoadError),
    /// A picked column does not exist in the file.
    Column(ColumnError),
}

impl std::fmt::Display for ImportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ImportError::Road(e) => e.fmt(f),
            ImportError::Column(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for ImportError {}

/// A picked column that the file does not have: an index past its last column, a name its
/// header does not hold, a name in a file without a header, or x and u on the same column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnError {
    /// The file.
    pub source: std::path::PathBuf,
    /// Which pick is wrong (`x` or `u`).
    pub axis: Axis,
    /// What is wrong, naming the file's columns.
    pub message: String,
}

impl std::fmt::Display for ColumnError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{}: column {}: {}",
            self.source.display(),
            self.axis.name(),
            self.message
        )
    }
}

/// Parses a measured profile from `text` in `unit` (both columns); `source` names it in errors
/// (see the module doc for the rules). Every line holds exactly the two fields `x, u`.
///
/// Errors: [`RoadError::Parse`] naming `source` and the line.
pub fn parse_measured(
    text: &str,
    source: &Path,
    unit: LengthUnit,
) -> Result<MeasuredProfile, RoadError> {
    parse_measured_columns(text, source, None, ColumnUnits::both(unit)).map_err(|e| match e {
        ImportError::Road(e) => e,
        // Without picked columns no column error arises; kept as a parse error all the same.
        ImportError::Column(e) => RoadError::Parse {
            path: e.source,
            line: 0,
            message: e.message,
        },
    })
}

/// Parses a measured profile whose x and u stand in `columns` of a file with any number of
/// columns (`None`: exactly the two columns `x, u`, as [`parse_measured`]), each in its own unit.
///
/// With `columns`, the first data line fixes the number of fields every data line must have; a
/// [`Column::Name`] is looked up among the header's fields (the header is split like the data
/// lines); the other columns are not read (they may hold anything). `x` is scaled by
/// `units.x.metres()`, `u` by `units.u.metres()` (a multiplication by 1 for metres, so a file
/// in metres is read bit for bit as written).
///
/// Errors: [`ImportError::Road`] ([`RoadError::Parse`] naming `source` and the line) or
/// [`ImportError::Column`] naming the pick and the file's columns.
pub fn parse_measured_columns(
    text: &str,
    source: &Path,
    columns: Option<&Columns>,
    units: ColumnUnits,
) -> Result<MeasuredProfile, ImportError> {
    let err = |line: usize, message: String| {
        ImportError::Road(RoadError::Parse {
            path: source.to_path_buf(),
            line,
            message,
        })
    };
    let (x_scale, u_scale) = (units.x.metres(), units.u.metres());
    let (mut x, mut u, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    let mut first_content = true;
    let mut last_line = 0;
    let mut header: Option<Vec<String>> = None;
    // With picked columns: (x index, u index, fields per line, the line that fixed them).
    let mut picked: Option<(usize, usize, usize, usize)> = None;
    for (idx, raw) in text.lines().enumerate() {
        let line_no = idx + 1;
        last_line = line_no;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line
            .split(|c: char| c == ',' || c == ';' || c.is_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        if std::mem::replace(&mut first_content, false)
            && fields.first().is_none_or(|f| f.parse::<f64>().is_err())
        {
            header = Some(fields.iter().map(|f| f.to_string()).collect());
            continue; // header
        }
        let (xi, ui) = match columns {
            None => {
                if fields.len() != 2 {
                    let hint = if fields.len() > 2 {
                        " (pick two of them with road.profile.columns)"
                    } else {
                        ""
                    };
                    return Err(err(
                        line_no,
                        format!(
                            "expected 2 fields `x, u` (separated by `,`, `;` or blanks), found {}{hint}",
                            fields.len()
                        ),
                    ));
                }
                (0, 1)
            }
            Some(columns) => {
                let (xi, ui, n, at) = match picked {
                    Some(p) => p,
                    None => {
                        let n = fields.len();
                        let resolve = |column: &Column, axis: Axis| {
                            resolve_column(column, axis, n, header.as_deref(), source)
                        };
                        let xi = resolve(&columns.x, Axis::X)?;
                        let ui = resolve(&columns.u, Axis::U)?;
                        if xi == ui {
                            return Err(ImportError::Column(ColumnError {
                                source: source.to_path_buf(),
                                axis: Axis::U,
                                message: format!(
                                    "{} is column {ui}, the column of x too",
                                    columns.u
                                ),
                            }));
                        }
                        let p = (xi, ui, n, line_no);
                        picked = Some(p);
                        p
                    }
                };
                if fields.len() != n {
                    return Err(err(
                        line_no,
                        format!(
                            "expected {n} fields as on line {at} (separated by `,`, `;` or blanks), found {}",
                            fields.len()
                        ),
                    ));
                }
                (xi, ui)
            }
        };
        let mut values = [0.0; 2];
        for (v, (field, name)) in values
            .iter_mut()
            .zip([fields[xi], fields[ui]].iter().zip(["x", "u"]))
        {
            *v = field
                .parse::<f64>()
                .map_err(|e| err(line_no, format!("{name} = {field:?} is not a number: {e}")))?;
            if !v.is_finite() {
                return Err(err(line_no, format!("{name} = {field} is not finite")));
            }
        }
        let (xv, uv) = (values[0] * x_scale, values[1] * u_scale);
        if let (Some(&prev), Some(&prev_line)) = (x.last(), lines.last())
            && xv <= prev
        {
            return Err(err(
                line_no,
                format!(
                    "x = {} must increase (line {prev_line} has x = {})",
                    values[0],
                    prev / x_scale
                ),
            ));
        }
        x.push(xv);
        u.push(uv);
        lines.push(line_no);
    }
    if x.len() < 4 {
        return Err(err(
            last_line.max(1),
            format!("a profile needs at least 4 points, found {}", x.len()),
        ));
    }
    Ok(MeasuredProfile {
        x,
        u,
        lines,
        source: source.to_path_buf(),
    })
}

/// The 0-based index of `column` on lines of `n` fields, with the file's `header` if it has one.
fn resolve_column(
    column: &Column,
    axis: Axis,
    n: usize,
    header: Option<&[String]>,
    source: &Path,
) -> Result<usize, ImportError> {
    let fail = |message: String| {
        ImportError::Column(ColumnError {
            source: source.to_path_buf(),
            axis,
            message,
        })
    };
    let names = || match header {
        Some(h) => format!("header: {}", h.join(", ")),
        None => "no header line".to_string(),
    };
    match column {
        Column::Index(i) if *i < n => Ok(*i),
        Column::Index(i) => Err(fail(format!(
            "index {i} out of range: the file has {n} column{} (0 … {}; {})",
            if n == 1 { "" } else { "s" },
            n.saturating_sub(1),
            names()
        ))),
        Column::Name(name) => {
            let Some(h) = header else {
                return Err(fail(format!(
                    "no column named {name:?}: the file has no header line (its first line is data); pick the column by its 0-based index"
                )));
            };
            match h.iter().position(|f| f == name) {
                Some(i) if i < n => Ok(i),
                Some(i) => Err(fail(format!(
                    "{name:?} is column {i} of the header, but the data lines have {n} fields"
                ))),
                None => Err(fail(format!("no column named {name:?} ({})", names()))),
            }
        }
    }
}

impl MeasuredProfile {
    /// Span `x_last − x0` [m].
    pub fn span(&self) -> f64 {
        self.x[self.x.len() - 1] - self.x[0]
    }

    /// Mean spacing `span/(points − 1)` [m].
    pub fn mean_spacing(&self) -> f64 {
        self.span() / (self.x.len() - 1) as f64
    }

    /// The profile resampled at `x0 + i·length/n_samples`, `i = 0..n_samples`, as one period of
    /// length `length` [m] (see the module doc for the seam), and how the ends were joined.
    ///
    /// Errors ([`RoadError::Parse`] naming the last line): `length` or `n_samples` unusable, a
    /// span shorter than one ring spacing, or a ring longer than the span plus two mean
    /// spacings.
    pub fn resample(
        &self,
        length: f64,
        n_samples: usize,
    ) -> Result<(Vec<f64>, JoinReport), RoadError> {
        let last = self.x.len() - 1;
        let err = |message: String| RoadError::Parse {
            path: self.source.clone(),
            line: self.lines[last],
            message,
        };
        if !(length.is_finite() && length > 0.0) || n_samples == 0 {
            return Err(err(format!(
                "cannot resample onto a ring of length {length} m with {n_samples} samples"
            )));
        }
        let (x0, span) = (self.x[0], self.span());
        let spacing = length / n_samples as f64;
        if span < spacing {
            return Err(err(format!(
                "the profile spans {span} m, less than one ring spacing ({spacing} m)"
            )));
        }
        let max_gap = 2.0 * self.mean_spacing();
        let gap = length - span;
        if gap > max_gap {
            return Err(err(format!(
                "the ring ({length} m) is longer than the profile's span {span} m plus two mean spacings ({max_gap} m): nothing to fill it with"
            )));
        }
        let end = x0 + length;
        let points_dropped = self.x.iter().filter(|&&x| x > end).count();
        // value at position x in [x0, x0 + L]: the polyline, continued from the last point to
        // the first point placed at x0 + L
        let mut k = 0;
        let mut value = |x: f64| -> f64 {
            while k < last && self.x[k + 1] <= x {
                k += 1;
            }
            let (xa, ua, xb, ub) = if k == last {
                (self.x[last], self.u[last], end, self.u[0])
            } else {
                (self.x[k], self.u[k], self.x[k + 1], self.u[k + 1])
            };
            if xb > xa {
                ua + (ub - ua) * ((x - xa) / (xb - xa))
            } else {
                ua
            }
        };
        let samples: Vec<f64> = (0..n_samples)
            .map(|i| value(x0 + i as f64 * spacing))
            .collect();
        let u_end = if gap > 0.0 {
            self.u[last]
        } else {
            // the interpolated value at x0 + L (the walk above ended at or before it)
            value(end)
        };
        let jump = u_end - self.u[0];
        let mean = samples.iter().sum::<f64>() / n_samples as f64;
        let variance = samples.iter().map(|u| (u - mean).powi(2)).sum::<f64>() / n_samples as f64;
        Ok((
            samples,
            JoinReport {
                ring_length: length,
                span,
                points_dropped,
                gap: gap.max(0.0),
                jump,
                seam_variance: jump * jump / 12.0,
                variance,
            },
        ))
    }
}

impl Ring {
    /// The ring of `ring_wavelengths` base wavelengths λ = `wavelength` [m],
    /// `samples_per_wavelength` samples each, filled from a measured profile as one period of
    /// the ring (see [`crate::import`]), and how its ends were joined.
    ///
    /// Errors: as [`MeasuredProfile::resample`] and [`Ring::from_samples`].
    pub fn from_measured(
        profile: &MeasuredProfile,
        wavelength: f64,
        ring_wavelengths: usize,
        samples_per_wavelength: usize,
    ) -> Result<(Ring, JoinReport), RoadError> {
        let n = ring_wavelengths * samples_per_wavelength;
        let (samples, report) = profile.resample(wavelength * ring_wavelengths as f64, n)?;
        Ok((
            Ring::from_samples(wavelength, ring_wavelengths, samples)?,
            report,
        ))
    }
}
