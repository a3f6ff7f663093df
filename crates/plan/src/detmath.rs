//! `ln` and `exp` from basic IEEE-754 operations only (+, −, ×, ÷, rounding), so that a log-scale
//! sweep axis has the same bits — and so the same case ids — on every machine. The platform's
//! `f64::ln`/`exp` call the C library, whose last bit differs between systems.
//!
//! Accuracy: a few ulps (tested against `f64::ln`/`exp` to 4·10⁻¹⁶ and 10⁻¹⁵ relative), which is all a
//! sweep axis needs; determinism is the point.

/// ln 2 split into a high part with 21 trailing zero bits (so `k · LN2_HI` is exact for
/// |k| < 2²⁰) and the remainder: fdlibm's ln2_hi = 6.93147180369123816490e-01 and ln2_lo =
/// 1.90821492927058770002e-10, given by their bits.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// 2^k for −1022 ≤ k ≤ 1023, built from its bits.
fn pow2(k: i64) -> f64 {
    debug_assert!((-1022..=1023).contains(&k));
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// Natural logarithm of `x`. Assumes `x` > 0 and finite (the callers check the bounds); returns
/// NaN otherwise.
pub fn ln(x: f64) -> f64 {
    if x.is_nan() || x <= 0.0 || x.is_infinite() {
        return f64::NAN;
    }
    // x = m · 2^e with m in [1, 2); subnormals are scaled up first.
    let (mut x, mut e) = (x, 0i64);
    if x < f64::MIN_POSITIVE {
        x *= pow2(54);
        e -= 54;
    }
    let bits = x.to_bits();
    e += ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & ((1u64 << 52) - 1)) | (1023u64 << 52));
    // Centre m on 1: m in [√½, √2).
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    // ln m = 2 atanh(s), s = (m − 1)/(m + 1), |s| ≤ 0.1716: the odd series converges by s² ≤
    // 0.0295 per term, 12 terms reach 10⁻¹⁹ of the leading one.
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut series = 0.0;
    for k in (0..12).rev() {
        series = series * s2 + 1.0 / (2 * k + 1) as f64;
    }
    let ln_m = 2.0 * s * series;
    let ef = e as f64;
    ef * LN2_HI + (ln_m + ef * LN2_LO)
}

/// e^x. Overflows to infinity above ~709.78 and underflows to 0 below ~−745.
pub fn exp(x: f64) -> f64 {
    if x.is_nan() {
        return x;
    }
    if x > 709.782_712_893_384 {
        return f64::INFINITY;
    }
    if x < -745.133_219_101_941_1 {
        return 0.0;
    }
    // x = k ln 2 + r, |r| ≤ ln2/2; e^r by its Taylor series (0.347^20/20! < 10⁻²⁷).
    let k = (x / std::f64::consts::LN_2).round();
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let mut p = 1.0;
    for n in (1..=20).rev() {
        p = 1.0 + p * r / n as f64;
    }
    let k = k as i64;
    // 2^k in two factors so that subnormal results and k = 1024 stay representable.
    let k1 = k / 2;
    p * pow2(k1) * pow2(k - k1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_split_of_ln2_adds_up() {
        assert_eq!(LN2_HI + LN2_LO, std::f64::consts::LN_2);
        assert_eq!(LN2_HI.to_bits() & ((1 << 21) - 1), 0, "trailing zero bits");
    }

    #[test]
    fn agrees_with_the_platform_to_a_few_ulps() {
        // ln: 4e-16 absolute near 1 and relative elsewhere (two ulps); exp: 1e-15 relative
        // (4.5 ulps: the series and the 2^k scaling each round a few times).
        let mut x = 1e-300;
        while x < 1e300 {
            let (ours, platform) = (ln(x), x.ln());
            assert!(
                (ours - platform).abs() <= 4e-16 * platform.abs().max(1.0),
                "ln({x}) = {ours} vs {platform}"
            );
            x *= 1.37;
        }
        let mut x = -700.0;
        while x < 700.0 {
            let (ours, platform) = (exp(x), x.exp());
            assert!(
                ((ours - platform) / platform).abs() <= 1e-15,
                "exp({x}) = {ours} vs {platform}"
            );
            x += 0.731;
        }
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(ln(1.0), 0.0);
        assert!(ln(0.0).is_nan() && ln(-1.0).is_nan());
        assert!((ln(5e-324) - 5e-324f64.ln()).abs() < 1e-12);
    }
}
