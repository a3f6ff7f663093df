//! The rigid-wheel envelope: what a disc of radius R rolling over the sampled ring follows.
//!
//! **Envelope.** A rigid wheel of radius `R` [m] centred above `x_i` rests on the highest point
//! of the road under its rim; its centre height minus `R` is
//!
//! `y_c(x_i) = max_{|s| ≤ R} [u(x_i + s) − R + √(R² − s²)]` [m],
//!
//! so a flat road gives `y_c = u`. **Grid choice:** `s` runs over the sample grid, `s = jΔx`
//! with `|j| ≤ J = ⌊R/Δx⌋`, and `u(x_i + jΔx) = u_{i+j mod n}` are the samples themselves (no
//! interpolation, no refinement). Where the true contact point `s*` lies between samples, the
//! grid maximum underestimates the continuous one by at most `max_{|s−s*| ≤ Δx/2} ½|f''| (Δx/2)²`,
//! with `f(s) = u(x_i + s) + √(R² − s²)`, i.e. `O(Δx²)`; where the contact is a sample (a
//! crest, a flat road, a trough the disc fits into) the grid value is exact.
//!
//! The sag `R − √(R² − s²)` is computed as `s²/(R + √(R² − s²))`, free of cancellation.
//!
//! **Contact.** The maximiser `i + j*` (mod n) is the contact sample; among exact ties the
//! smallest `j` (the rearmost point, x increasing in the driving direction) wins. A wheel
//! bridging a trough touches two nearly symmetric points; which one is reported is then decided
//! by round-off.
//!
//! **Cost.** `O(n (2J + 1))` per envelope. The window must not wrap onto itself: `2J + 1 ≤ n`
//! (a wheel shorter than the ring), which also bounds the cost by `n²`.
//!
//! **Loads.** [`deposit_at_contact`] moves a load computed per wheel position (`x_i`) to the
//! sample the wheel touches (`contact[i]`), summing loads that land on the same sample: every
//! position's load goes to exactly one sample, so the total is conserved (exactly for loads whose
//! partial sums are representable, otherwise to the rounding of the additions).

use crate::RoadError;

/// A rigid wheel of radius R [m] on a ring of `n` samples at spacing Δx [m], with its sag table.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidWheel {
    radius: f64,
    spacing: f64,
    n_samples: usize,
    /// `R − √(R² − (jΔx)²)` [m] for `j = −J..=J` (index `j + J`).
    sag: Vec<f64>,
}

/// The envelope of a ring: per wheel position `x_i`, the wheel's lowest point and its contact.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WheelEnvelope {
    /// `y_c(x_i)` [m]: the wheel-centre height above `x_i` minus R (equal to `u_i` on a flat
    /// road).
    pub elevation: Vec<f64>,
    /// The sample index the wheel touches when centred above `x_i`.
    pub contact: Vec<usize>,
}

impl RigidWheel {
    /// A wheel of radius `radius` R [m] on a ring of `n_samples` samples at `spacing` Δx [m].
    ///
    /// Errors: `n_samples == 0`; a spacing or radius that is not positive and finite; a radius
    /// whose window `2⌊R/Δx⌋ + 1` exceeds `n_samples` (the wheel longer than the ring).
    pub fn new(n_samples: usize, spacing: f64, radius: f64) -> Result<Self, RoadError> {
        if n_samples == 0 {
            return Err(RoadError::TooFewSamples {
                what: "rigid wheel envelope",
                min: 1,
                got: 0,
            });
        }
        for (name, value) in [("spacing", spacing), ("radius", radius)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(RoadError::InvalidParameter {
                    name,
                    value,
                    reason: "must be positive and finite",
                });
            }
        }
        // finite and positive: both were checked above (an overflow to +∞ fails the test below)
        let ratio = radius / spacing;
        if 2.0 * ratio.floor() + 1.0 > n_samples as f64 {
            return Err(RoadError::InvalidParameter {
                name: "radius",
                value: radius,
                reason: "must satisfy 2*floor(radius/spacing) + 1 <= n_samples (the wheel must be shorter than the ring)",
            });
        }
        let mut half_width = ratio.floor() as usize;
        // the rounding of R/Δx could put the last offset just beyond the rim
        while half_width > 0 && half_width as f64 * spacing > radius {
            half_width -= 1;
        }
        let sag = (0..=2 * half_width)
            .map(|m| sag(m.abs_diff(half_width) as f64 * spacing, radius))
            .collect();
        Ok(Self {
            radius,
            spacing,
            n_samples,
            sag,
        })
    }

    /// Radius R [m].
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Sample spacing Δx [m].
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// Number of samples n of the ring.
    pub fn n_samples(&self) -> usize {
        self.n_samples
    }

    /// The half-width J = ⌊R/Δx⌋ of the window, in samples.
    pub fn half_width(&self) -> usize {
        self.sag.len() / 2
    }

    /// The envelope of `samples` (road elevations [m], one per ring sample).
    ///
    /// Errors: as [`Self::envelope_into`].
    pub fn envelope(&self, samples: &[f64]) -> Result<WheelEnvelope, RoadError> {
        let mut out = WheelEnvelope::default();
        self.envelope_into(samples, &mut out)?;
        Ok(out)
    }

    /// The envelope of `samples` written into `out` (its vectors resized to n; no allocation
    /// once they have that capacity).
    ///
    /// Errors: `samples.len() != n`, or a non-finite sample.
    pub fn envelope_into(&self, samples: &[f64], out: &mut WheelEnvelope) -> Result<(), RoadError> {
        let n = self.n_samples;
        if samples.len() != n {
            return Err(RoadError::LengthMismatch {
                what: "wheel envelope samples vs ring",
                expected: n,
                got: samples.len(),
            });
        }
        if let Some((index, &value)) = samples.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(RoadError::NonFinite {
                what: "sample",
                index,
                value,
            });
        }
        out.elevation.resize(n, 0.0);
        out.contact.resize(n, 0);
        let half = self.half_width();
        for i in 0..n {
            let (y, c) = if i >= half && i + half < n {
                let (y, m) = window_max(&samples[i - half..=i + half], &self.sag);
                (y, i - half + m)
            } else {
                self.lowest_point_wrapped(samples, i)
            };
            out.elevation[i] = y;
            out.contact[i] = c;
        }
        Ok(())
    }

    /// The contact point's offset from its contact sample [m], per wheel position: the vertex
    /// of the parabola through `f_m = u_{i+m} − sag_m` at the grid maximiser `m*` and its two
    /// neighbours, `δ_i = Δx (f_{m*+1} − f_{m*−1}) / (2 (2 f_{m*} − f_{m*+1} − f_{m*−1}))`, within
    /// `±Δx/2` (0 at the window's edge `|m*| = J` or a flat top). The contact point is
    /// `x_{contact[i]} + δ_i`.
    ///
    /// **Small amplitude** (the linear theory): about a road whose slopes stay below
    /// `Δx/(2R)`, `m* = 0` and `δ_i = R_Δ (u_{i+1} − u_{i−1})/(2Δx)` to first order, with
    /// `R_Δ = Δx²/(2 sag_1)` ([`Self::effective_radius`]; `→ R` as Δx/R → 0): the disc touches
    /// where the road's slope is its own, `s* ≈ R u'`.
    ///
    /// Errors: as [`Self::envelope_into`], and an envelope of another length.
    pub fn contact_offsets_into(
        &self,
        samples: &[f64],
        envelope: &WheelEnvelope,
        out: &mut Vec<f64>,
    ) -> Result<(), RoadError> {
        let n = self.n_samples;
        if samples.len() != n || envelope.contact.len() != n {
            return Err(RoadError::LengthMismatch {
                what: "contact offsets: samples or envelope vs ring",
                expected: n,
                got: samples.len().min(envelope.contact.len()),
            });
        }
        let half = self.half_width() as isize;
        let wrap = |k: isize| k.rem_euclid(n as isize) as usize;
        out.clear();
        for (i, &c) in envelope.contact.iter().enumerate() {
            // the signed offset m* of the contact sample from position i, in −J..=J
            let mut m = c as isize - i as isize;
            if m > half {
                m -= n as isize;
            } else if m < -half {
                m += n as isize;
            }
            if m.abs() >= half {
                out.push(0.0);
                continue;
            }
            let f = |k: isize| samples[wrap(i as isize + k)] - self.sag[(k + half) as usize];
            let (left, top, right) = (f(m - 1), f(m), f(m + 1));
            let curvature = 2.0 * top - left - right;
            let delta = if curvature > 0.0 {
                (self.spacing * (right - left) / (2.0 * curvature))
                    .clamp(-0.5 * self.spacing, 0.5 * self.spacing)
            } else {
                0.0
            };
            out.push(delta);
        }
        Ok(())
    }

    /// `R_Δ = Δx²/(2 sag_1)` [m], `sag_1 = R − √(R² − Δx²)`: the radius the parabolic contact
    /// offset of [`Self::contact_offsets_into`] acts with at small amplitude (R to
    /// `O((Δx/R)²)`); R itself when the window holds only the contact sample (J = 0).
    pub fn effective_radius(&self) -> f64 {
        let half = self.half_width();
        if half == 0 {
            return self.radius;
        }
        self.spacing * self.spacing / (2.0 * self.sag[half + 1])
    }

    /// `(y_c(x_i), contact)` for a window that crosses the ring's seam (`i < J` or
    /// `i + J ≥ n`); the same order and tie rule as [`window_max`].
    fn lowest_point_wrapped(&self, samples: &[f64], i: usize) -> (f64, usize) {
        let n = self.n_samples;
        // i + n − J ≥ 0 and < 2n since 2J + 1 ≤ n
        let mut index = (i + n - self.half_width()) % n;
        let (mut best, mut at) = (f64::NEG_INFINITY, index);
        for &sag in &self.sag {
            let value = samples[index] - sag;
            if value > best {
                best = value;
                at = index;
            }
            index += 1;
            if index == n {
                index = 0;
            }
        }
        (best, at)
    }
}

/// `max_m (window_m − sag_m)` and its first maximiser `m`: offsets in increasing order, a
/// strictly larger value replaces (ties: the smallest offset).
#[inline]
fn window_max(window: &[f64], sag: &[f64]) -> (f64, usize) {
    let (mut best, mut at) = (f64::NEG_INFINITY, 0);
    for (m, (&u, &c)) in window.iter().zip(sag).enumerate() {
        let value = u - c;
        if value > best {
            best = value;
            at = m;
        }
    }
    (best, at)
}

/// `R − √(R² − s²)` [m] for `|s| ≤ R`, as `s²/(R + √(R² − s²))` (no cancellation).
fn sag(s: f64, radius: f64) -> f64 {
    let root = (radius * radius - s * s).max(0.0).sqrt();
    s * s / (radius + root)
}

/// Loads indexed by wheel position → loads indexed by road sample: `out` is zeroed, then
/// `out[contact[i]] += loads[i]` for every position `i` (`loads` [N], any sign convention; it
/// is kept). The total is conserved: each load lands on exactly one sample.
///
/// Errors: `loads` and `contact` of different lengths, an `out` of another length, a contact
/// index outside `0..out.len()`, or a non-finite load. On error `out` is unchanged.
pub fn deposit_at_contact(
    contact: &[usize],
    loads: &[f64],
    out: &mut [f64],
) -> Result<(), RoadError> {
    for (what, got) in [
        ("contact loads vs contacts", loads.len()),
        ("deposited loads vs contacts", out.len()),
    ] {
        if got != contact.len() {
            return Err(RoadError::LengthMismatch {
                what,
                expected: contact.len(),
                got,
            });
        }
    }
    if let Some((position, &index)) = contact.iter().enumerate().find(|(_, c)| **c >= out.len()) {
        return Err(RoadError::IndexOutOfRange {
            what: "contact sample",
            position,
            index,
            len: out.len(),
        });
    }
    if let Some((index, &value)) = loads.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(RoadError::NonFinite {
            what: "load",
            index,
            value,
        });
    }
    out.fill(0.0);
    for (&c, &load) in contact.iter().zip(loads) {
        out[c] += load;
    }
    Ok(())
}
