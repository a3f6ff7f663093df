//! 2×2 matrix helpers, the closed-form exponential of the slip modes, the Hermite minimum.

pub(super) type Mat2 = [[f64; 2]; 2];

#[inline(always)]
pub(super) fn mat_vec(a: &Mat2, v: [f64; 2]) -> [f64; 2] {
    [
        a[0][0] * v[0] + a[0][1] * v[1],
        a[1][0] * v[0] + a[1][1] * v[1],
    ]
}

#[inline(always)]
pub(super) fn mat_mul(a: &Mat2, b: &Mat2) -> Mat2 {
    [
        [
            a[0][0] * b[0][0] + a[0][1] * b[1][0],
            a[0][0] * b[0][1] + a[0][1] * b[1][1],
        ],
        [
            a[1][0] * b[0][0] + a[1][1] * b[1][0],
            a[1][0] * b[0][1] + a[1][1] * b[1][1],
        ],
    ]
}

pub(super) const IDENTITY: Mat2 = [[1.0, 0.0], [0.0, 1.0]];

/// `e^{Aτ}` for `A = [[0, 1], [−b, −a]]` (the homogeneous flow of `ξ'' + a ξ' + b ξ = 0`).
pub(super) fn transition(a: f64, b: f64, tau: f64) -> Mat2 {
    let alpha = 0.5 * a;
    let d2 = alpha * alpha - b;
    let z = d2 * tau * tau;
    let (ec, es) = if z.abs() <= 1.0 {
        // Power series of cosh(√z) and sinh(√z)/√z: entire in z, no cancellation for |z| ≤ 1;
        // the k-th terms are z^k/(2k)! and z^k/(2k+1)!, below 1e-18 by k = 10.
        let (mut c, mut s) = (1.0, 1.0);
        let (mut tc, mut ts) = (1.0, 1.0);
        for k in 1..=12 {
            let k2 = 2.0 * k as f64;
            tc *= z / ((k2 - 1.0) * k2);
            ts *= z / (k2 * (k2 + 1.0));
            c += tc;
            s += ts;
            if tc.abs() < 1e-18 {
                break;
            }
        }
        let decay = (-alpha * tau).exp();
        (decay * c, decay * tau * s)
    } else if d2 > 0.0 {
        let dl = d2.sqrt();
        let e1 = ((dl - alpha) * tau).exp();
        let e2 = ((-dl - alpha) * tau).exp();
        (0.5 * (e1 + e2), 0.5 * (e1 - e2) / dl)
    } else {
        let om = (-d2).sqrt();
        let (sn, cs) = (om * tau).sin_cos();
        let decay = (-alpha * tau).exp();
        (decay * cs, decay * sn / om)
    };
    [[ec + alpha * es, es], [-b * es, ec - alpha * es]]
}

/// Minimum over `(0, dt)` of the cubic Hermite interpolant of F with end values `fa`, `fb` and
/// rates `fda < 0 < fdb`.
pub(super) fn hermite_min(fa: f64, fda: f64, fb: f64, fdb: f64, dt: f64) -> f64 {
    // p(θ) = fa + A θ + B θ² + C θ³ on θ ∈ [0, 1].
    let a = dt * fda;
    let c = dt * fdb + a - 2.0 * (fb - fa);
    let b = fb - fa - a - c;
    // p'(θ) = a + 2bθ + 3cθ²: a < 0 < p'(1), so exactly one root in (0, 1).
    let disc = (b * b - 3.0 * a * c).max(0.0);
    let q = -(b + b.signum() * disc.sqrt());
    let mut theta = f64::NAN;
    for r in [
        if c != 0.0 { q / (3.0 * c) } else { f64::NAN },
        if q != 0.0 { a / q } else { f64::NAN },
    ] {
        if (0.0..=1.0).contains(&r) {
            theta = r;
        }
    }
    if !theta.is_finite() {
        theta = if b != 0.0 {
            (-a / (2.0 * b)).clamp(0.0, 1.0)
        } else {
            0.0
        };
    }
    fa + theta * (a + theta * (b + theta * c))
}

/// The transition matrices `e^{A_k τ}` of both slip modes at the probes' offsets `τ` into their
/// half steps, made on first use and kept by the offset's bits (an open-addressing table of
/// fixed size: no allocation). Beyond [`ProbeHints::MAX`] offsets the others get none (their
/// probes compute their own, the same values).
pub(super) struct ProbeHints {
    keys: [u64; ProbeHints::SLOTS],
    mats: [[Mat2; 2]; ProbeHints::SLOTS],
    used: usize,
}

impl ProbeHints {
    const SLOTS: usize = 128;
    /// The most offsets kept (three quarters of the slots: short probe chains).
    pub(super) const MAX: usize = 96;
    /// No offset's bits (a NaN pattern; the offsets are finite).
    const EMPTY: u64 = u64::MAX;

    pub(super) fn new() -> Self {
        Self {
            keys: [Self::EMPTY; Self::SLOTS],
            mats: [[IDENTITY; 2]; Self::SLOTS],
            used: 0,
        }
    }

    /// The matrices at offset `tau`, made by `make(k)` for slip mode `k` on first use; `None`
    /// once the table is full and `tau` is not in it.
    #[inline]
    pub(super) fn get(&mut self, tau: f64, make: impl Fn(usize) -> Mat2) -> Option<&[Mat2; 2]> {
        let bits = tau.to_bits();
        // Fibonacci hashing of the bits (the offsets differ in their low bits too).
        let mut i = (bits.wrapping_mul(0x9E37_79B9_7F4A_7C15) >> 57) as usize;
        loop {
            if self.keys[i] == bits {
                return Some(&self.mats[i]);
            }
            if self.keys[i] == Self::EMPTY {
                if self.used == Self::MAX {
                    return None;
                }
                self.keys[i] = bits;
                self.mats[i] = [make(0), make(1)];
                self.used += 1;
                return Some(&self.mats[i]);
            }
            i = (i + 1) % Self::SLOTS;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn probe_hints_keep_each_offset_once_up_to_their_capacity() {
        let made = std::cell::Cell::new(0usize);
        let made = &made;
        let make = |tau: f64| {
            move |k: usize| {
                made.set(made.get() + 1);
                [[tau, k as f64], [0.0, 1.0]]
            }
        };
        let mut hints = ProbeHints::new();
        // Offsets that differ in their last bits only, as a window's offsets do.
        let taus: Vec<f64> = (0..200u64)
            .map(|i| f64::from_bits(0.01_f64.to_bits() + i))
            .collect();
        for round in 0..2 {
            for (i, &tau) in taus.iter().enumerate() {
                let got = hints.get(tau, make(tau)).copied();
                if i < ProbeHints::MAX {
                    let m = got.unwrap();
                    assert_eq!(m[0][0][0].to_bits(), tau.to_bits(), "round {round}, {i}");
                    assert_eq!(m[1][0][1], 1.0);
                } else {
                    assert!(got.is_none(), "round {round}, {i}");
                }
            }
        }
        // Two modes for each kept offset, made once.
        assert_eq!(made.get(), 2 * ProbeHints::MAX);
    }
}
