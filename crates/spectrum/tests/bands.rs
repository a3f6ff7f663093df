//! Band PSDs against profiles built from known spectra (Parseval, band means, band geometry).

use std::f64::consts::TAU;
use washboard_spectrum::{BandAnalyser, BandWidth, SpectrumError};

const N: usize = 4096;
const DX: f64 = 0.05; // L = 204.8 m, Nyquist 10 cycles/m
const L: f64 = N as f64 * DX;

/// `Σ A_m cos(2π m x/L + φ_m)` at the ring samples, summed directly (no FFT).
fn profile(modes: &[(usize, f64, f64)]) -> Vec<f64> {
    (0..N)
        .map(|i| {
            let x = i as f64 * DX;
            modes
                .iter()
                .map(|&(m, a, ph)| a * (TAU * m as f64 * x / L + ph).cos())
                .sum()
        })
        .collect()
}

/// A power-law spectrum `G(n) = g0 (n/0.1)^-2` [m³] on every bin below Nyquist, with
/// deterministic phases (golden-ratio sequence), as (bin, amplitude, phase).
fn power_law_modes(g0: f64) -> Vec<(usize, f64, f64)> {
    (1..N / 2)
        .map(|m| {
            let n = m as f64 / L;
            let g = g0 * (n / 0.1).powi(-2);
            let amplitude = (2.0 * g / L).sqrt(); // mean square A²/2 = G Δn
            let phase = TAU * (m as f64 * 0.618_033_988_749_895).fract();
            (m, amplitude, phase)
        })
        .collect()
}

#[test]
fn band_powers_add_up_to_the_variance() {
    // Parseval: the bins partition the spectrum, the bands partition the bins
    let modes = power_law_modes(256e-6);
    let u = profile(&modes);
    let exact_variance: f64 = modes.iter().map(|&(_, a, _)| a * a / 2.0).sum();
    for width in [BandWidth::Octave, BandWidth::ThirdOctave] {
        let mut bands = BandAnalyser::new(N, DX, width).unwrap();
        let result = bands.analyse(&u).unwrap();
        let sum: f64 = result.bands.iter().map(|b| b.power).sum();
        // the direct cosine sums carry ~1e-16·N round-off per sample: 1e-12 relative is ample
        assert!(
            (sum - exact_variance).abs() <= 1e-12 * exact_variance,
            "{width:?}: {sum} vs {exact_variance}"
        );
        assert!((result.variance - exact_variance).abs() <= 1e-12 * exact_variance);
        assert_eq!(
            result.bands.iter().map(|b| b.bins).sum::<usize>(),
            N / 2,
            "every bin in exactly one band"
        );
    }
}

#[test]
fn band_psd_is_the_mean_of_the_known_spectrum_over_the_band() {
    let g0 = 64e-6;
    let modes = power_law_modes(g0);
    let u = profile(&modes);
    let mut bands = BandAnalyser::new(N, DX, BandWidth::ThirdOctave).unwrap();
    let result = bands.analyse(&u).unwrap().clone();
    let mut checked = 0;
    for band in &result.bands {
        // the target, independently: G(n_m) for the bins with lower <= n_m < upper (the Nyquist
        // bin carries nothing here)
        let in_band: Vec<f64> = (1..=N / 2)
            .map(|m| m as f64 / L)
            .filter(|&n| n >= band.lower && n < band.upper)
            .map(|n| {
                if n * L >= (N / 2) as f64 {
                    0.0
                } else {
                    g0 * (n / 0.1).powi(-2)
                }
            })
            .collect();
        assert_eq!(in_band.len(), band.bins, "band at {}", band.centre);
        match band.psd {
            None => assert_eq!(band.bins, 0),
            Some(psd) => {
                let target = in_band.iter().sum::<f64>() / in_band.len() as f64;
                // round-off of the direct sums relative to the band's own (small) power
                assert!(
                    (psd - target).abs() <= 1e-9 * target,
                    "band {}: {psd} vs {target}",
                    band.centre
                );
                checked += 1;
            }
        }
    }
    assert!(
        checked >= 20,
        "third-octave bands 0.005..10 cycles/m: {checked}"
    );
}

#[test]
fn band_geometry_follows_base_two_fractional_octaves() {
    let octave = BandAnalyser::new(N, DX, BandWidth::Octave).unwrap();
    let mut octave = octave;
    let u = profile(&[(1, 1.0, 0.0)]);
    let bands = octave.analyse(&u).unwrap().bands.clone();
    let one = bands
        .iter()
        .find(|b| (b.centre - 1.0).abs() < 1e-12)
        .expect("a band centred on 1 cycle/m");
    assert!((one.lower - 0.5f64.sqrt()).abs() < 1e-15 && (one.upper - 2f64.sqrt()).abs() < 1e-15);
    for pair in bands.windows(2) {
        assert!((pair[1].centre / pair[0].centre - 2.0).abs() < 1e-14);
        assert!((pair[1].lower - pair[0].upper).abs() <= 1e-15 * pair[0].upper);
    }
    let mut third = BandAnalyser::new(N, DX, BandWidth::ThirdOctave).unwrap();
    let bands = third.analyse(&u).unwrap().bands.clone();
    for pair in bands.windows(2) {
        assert!((pair[1].centre / pair[0].centre - 2f64.powf(1.0 / 3.0)).abs() < 1e-14);
    }
    // the first band holds bin 1 (n = 1/L), the last the Nyquist bin (n = 1/(2Δx))
    let (first, last) = (bands[0], bands[bands.len() - 1]);
    assert!(first.lower <= 1.0 / L && 1.0 / L < first.upper);
    assert!(last.lower <= 0.5 / DX && 0.5 / DX < last.upper);
}

#[test]
fn dominant_wavelength_is_the_strongest_mode() {
    // a 2.56 m corrugation (bin 80) on a weaker power-law background
    let mut modes = power_law_modes(1e-6);
    modes.push((80, 0.01, 0.3));
    let u = profile(&modes);
    let mut bands = BandAnalyser::new(N, DX, BandWidth::Octave).unwrap();
    let result = bands.analyse(&u).unwrap();
    assert_eq!(result.dominant_wavelength, L / 80.0);
    assert_eq!(result.dominant_frequency, 80.0 / L);
    // its power is that of the two cosines in bin 80 added: (A² + a² + 2Aa cos(φ − φ_b))/2
    let (a, phi) = (modes[79].1, modes[79].2);
    assert_eq!(modes[79].0, 80);
    let power = (0.01f64.powi(2) + a * a + 2.0 * 0.01 * a * (0.3 - phi).cos()) / 2.0;
    assert!((result.dominant_power - power).abs() <= 1e-10 * power);
}

#[test]
fn nyquist_bin_is_one_sided() {
    // cos(π x/Δx) = (−1)^i at the samples: variance A², all of it in the Nyquist bin
    let a = 0.003;
    let u: Vec<f64> = (0..N).map(|i| if i % 2 == 0 { a } else { -a }).collect();
    let mut bands = BandAnalyser::new(N, DX, BandWidth::Octave).unwrap();
    let result = bands.analyse(&u).unwrap();
    assert!((result.variance - a * a).abs() <= 1e-15);
    assert_eq!(result.dominant_wavelength, 2.0 * DX);
    let psd = bands.bin_psd()[N / 2];
    assert!((psd - a * a * L).abs() <= 1e-12 * a * a * L);
}

#[test]
fn bad_input_is_an_error() {
    assert!(matches!(
        BandAnalyser::new(N, -1.0, BandWidth::Octave),
        Err(SpectrumError::InvalidSpacing { .. })
    ));
    let mut bands = BandAnalyser::new(N, DX, BandWidth::Octave).unwrap();
    assert!(matches!(
        bands.analyse(&[0.0; 10]),
        Err(SpectrumError::LengthMismatch { .. })
    ));
    let mut u = vec![0.0; N];
    u[7] = f64::NAN;
    assert!(matches!(
        bands.analyse(&u),
        Err(SpectrumError::NonFinite { index: 7, .. })
    ));
}

#[test]
fn the_dominant_wavelength_is_the_ring_length_over_the_bin_as_a_user_computes_it() {
    // L = 3.6 m in 48 samples: N·(L/N) = 3.5999999999999996 m, so a wavelength derived from the
    // spacing prints as float noise; from the length it is L/m exactly (L/1 = 3.6).
    let (n, length) = (48, 3.6);
    assert_ne!(
        n as f64 * (length / n as f64),
        length,
        "the case must show the noise"
    );
    let mut bands = BandAnalyser::with_length(n, length, BandWidth::ThirdOctave).unwrap();
    for m in 1..n / 2 {
        let u: Vec<f64> = (0..n)
            .map(|i| (TAU * (m * i) as f64 / n as f64).cos())
            .collect();
        let got = bands.analyse(&u).unwrap().dominant_wavelength;
        assert_eq!(got, length / m as f64, "bin {m}");
    }
}

#[test]
fn on_a_ring_of_whole_base_wavelengths_the_base_mode_reads_the_base_wavelength() {
    // 12 periods of 0.8 m in 576 samples: L = 0.8·12 = 9.600000000000001 m, and L/12 would be
    // 0.8000000000000002; the mode of the base is 0.8 m, its second harmonic 0.4 m.
    let (n, wavelength, periods) = (576, 0.8, 12);
    assert_ne!(
        wavelength * periods as f64 / periods as f64,
        wavelength,
        "the case shows the noise"
    );
    let mut bands =
        BandAnalyser::with_ring(n, wavelength, periods, BandWidth::ThirdOctave).unwrap();
    for (m, expected) in [(12, 0.8), (24, 0.4), (6, 1.6)] {
        let u: Vec<f64> = (0..n)
            .map(|i| (TAU * (m * i) as f64 / n as f64).cos())
            .collect();
        assert_eq!(
            bands.analyse(&u).unwrap().dominant_wavelength,
            expected,
            "mode {m}"
        );
    }
}

#[test]
fn bands_from_an_analysers_coefficients_are_the_bands_of_the_samples_bit_for_bit() {
    // The documented contract of `analyse_coefficients`: the coefficients an `Analyser` read
    // (`analyse_keeping`) give the same band analysis as the samples themselves, and the
    // harmonics `analyse_keeping` writes are those of `analyse_into`.
    use washboard_spectrum::{Analyser, Analysis};
    let samples = profile(&power_law_modes(256e-6));
    let mut bands = BandAnalyser::with_ring(N, L / 8.0, 8, BandWidth::ThirdOctave).unwrap();
    let direct = bands.analyse(&samples).unwrap().clone();
    let mut analyser = Analyser::new(N, 8).unwrap();
    let blank = || Analysis {
        mean: 0.0,
        harmonics: Vec::new(),
        variance: 0.0,
        untracked_variance: 0.0,
        untracked_fraction: 0.0,
    };
    let (mut kept, mut plain) = (blank(), blank());
    let c = analyser
        .analyse_keeping(&samples, 10, &mut kept)
        .unwrap()
        .to_vec();
    assert_eq!(c.as_slice(), analyser.coefficients(&samples).unwrap());
    analyser.analyse_into(&samples, 10, &mut plain).unwrap();
    assert_eq!(kept, plain);
    let via = bands.analyse_coefficients(&c).unwrap();
    assert_eq!(*via, direct);
    // (bit for bit: `==` on f64 would also accept −0 for +0)
    for (a, b) in via.bands.iter().zip(&direct.bands) {
        assert_eq!(a.power.to_bits(), b.power.to_bits());
    }
    assert!(matches!(
        bands.analyse_coefficients(&c[1..]),
        Err(SpectrumError::LengthMismatch { .. })
    ));
}
