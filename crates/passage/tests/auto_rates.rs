//! How `solver.passage = "auto"` decides, and the rate at which a transient passage approaches
//! the periodic lap, checked against what is derived independently: an overdamped linear car's
//! slowest eigenvalue gives its lap iteration's contraction `q = e^{λ₁ T}` and so the laps its
//! periodic search needs (`ln(tol / r) / ln q`); the transient passages' own residuals predict
//! the rate at which their loads approach the periodic ones, on nonlinear cars too (a bilinear
//! damper glued to the road, and a car that flies).

use washboard_integrator::{Method, Options};
use washboard_passage::{
    DriverChoice, Lap, LoadWindow, Passage, PassageConfig, PassageKind, PassageMode, PassageWork,
    ResidualTrend, Vehicle, classify_residuals,
};
use washboard_road::PeriodicCubicSpline;
use washboard_vehicle::hybrid::SteadySettings;
use washboard_vehicle::{ContactLaw, QuarterCar, Suspension};

const WAVELENGTH: f64 = std::f64::consts::TAU;

fn config(speed: f64, contact: ContactLaw, gravity: f64, tol: f64) -> PassageConfig {
    PassageConfig {
        speed,
        spacing: WAVELENGTH / 64.0,
        samples: 4 * 64,
        window: LoadWindow::Cell,
        gravity,
        contact,
        options: Options::default()
            .with_method(Method::Dop853)
            .with_tolerances(1e-12, 1e-14),
        steady: SteadySettings {
            tol,
            max_periods: 500,
            give_up_early: false,
        },
    }
}

/// Two harmonics of amplitude `amplitude` [m] (the base and its second).
fn road(c: &PassageConfig, amplitude: f64) -> PeriodicCubicSpline {
    let k = std::f64::consts::TAU / WAVELENGTH;
    let u: Vec<f64> = (0..c.samples)
        .map(|i| {
            let x = i as f64 * c.spacing;
            amplitude * ((k * x).cos() + 0.2 * (2.0 * k * x + 0.3).sin())
        })
        .collect();
    PeriodicCubicSpline::new(&u, c.spacing).unwrap()
}

fn car(stiffness: f64, damping: f64, bilinear: f64) -> QuarterCar {
    QuarterCar {
        mass: 1.0,
        suspension: Suspension {
            bilinear,
            ..Suspension::linear(stiffness, damping)
        },
    }
}

/// `λ₁ = (−d + √(d² − 4mc))/(2m)`, the slowest eigenvalue of an overdamped `m ÿ = −c y − d ẏ`.
fn slowest_eigenvalue(car: &QuarterCar) -> f64 {
    let (m, c, d) = (car.mass, car.suspension.stiffness, car.suspension.damping);
    assert!(d * d > 4.0 * m * c, "overdamped");
    (-d + (d * d - 4.0 * m * c).sqrt()) / (2.0 * m)
}

/// The laps `after N laps` of a "no periodic state" message.
fn laps_of(message: &str) -> usize {
    let tail = message.split("after ").nth(1).expect(message);
    tail.split(' ').next().unwrap().parse().expect(message)
}

/// The number that follows `label` in `message`.
fn number_after(message: &str, label: &str) -> f64 {
    let tail = message.split(label).nth(1).expect(message);
    let end = tail
        .find(|c: char| !(c.is_ascii_digit() || "+-.e".contains(c)))
        .unwrap_or(tail.len());
    tail[..end].parse().expect(message)
}

fn auto_lap(passage: &Passage, ring: &PeriodicCubicSpline) -> (Lap, PassageKind, Option<String>) {
    let mut lap = Lap::empty();
    let mode = PassageMode::Auto { approach_laps: 2 };
    let outcome = passage
        .lap_into(mode, ring, None, &mut PassageWork::new(), &mut lap)
        .unwrap();
    (lap, outcome.kind, outcome.warning())
}

/// The general path iterates laps without Newton, so its residual falls by the lap map's
/// contraction `q = e^{λ₁ T}`. With c = 0.01 N/m and d = 3 N s/m, λ₁ = −3.34e-3 1/s and at
/// T = 2.39 s q = 0.9920: from the first residuals (~1e-1) the tolerance 1e-12 needs about
/// ln(1e-11)/ln q ≈ 3 200 laps, far more than the 500 allowed. Under `auto` the search ends
/// within its first windows of 8 residuals (the first laps mix in the fast mode; the fit then
/// reads q to its standard error, and predicts more laps than are left), and the transient
/// passage is recorded; under `periodic` it drives all 500 laps. A stiffer car (c = 1 N/m: q = 0.40,
/// ~30 laps) converges under `auto` as under `periodic`, past the 8th lap, bit for bit.
#[test]
fn auto_gives_up_a_search_that_cannot_reach_the_tolerance_within_its_laps() {
    let c = config(10.5, ContactLaw::Bilateral, 9.81, 1e-12);
    let ring = road(&c, 0.1);
    let slow = car(0.01, 3.0, 0.0);
    let q = (slowest_eigenvalue(&slow) * c.period()).exp();
    assert!((q - 0.992).abs() < 1e-3, "{q}");
    let passage = Passage::new(&Vehicle::QuarterCar(slow), c, DriverChoice::General).unwrap();
    let (lap, kind, warning) = auto_lap(&passage, &ring);
    assert_eq!(kind, PassageKind::Transient);
    assert_eq!(lap, passage.transient_lap(&ring, 2).unwrap());
    let warning = warning.unwrap();
    let laps = laps_of(&warning);
    assert!((8..=16).contains(&laps), "{warning}");
    // the fitted rate is the contraction, within 3 standard errors of its logarithm
    let ln_q = number_after(&warning, "ln q = ");
    let sigma = number_after(&warning, "± ");
    assert!((ln_q - q.ln()).abs() <= 3.0 * sigma, "q = {q}: {warning}");
    assert!(
        number_after(&warning, "about ") > (500 - laps) as f64,
        "{warning}"
    );
    let periodic = passage.steady_lap(&ring, None).unwrap_err().to_string();
    assert_eq!(laps_of(&periodic), 500, "{periodic}");

    let stiff = car(1.0, 3.0, 0.0);
    let q = (slowest_eigenvalue(&stiff) * c.period()).exp();
    let passage = Passage::new(&Vehicle::QuarterCar(stiff), c, DriverChoice::General).unwrap();
    let (lap, kind, warning) = auto_lap(&passage, &ring);
    assert_eq!((kind, warning), (PassageKind::Periodic, None));
    let periodic = passage.steady_lap(&ring, None).unwrap();
    assert_eq!(lap, periodic);
    // ~ln(1e-12 / 1e-1) / ln q laps: well past the first verdict at lap 8
    let expected = (1e-11f64).ln() / q.ln();
    assert!(
        lap.stats.laps > 8 && (lap.stats.laps as f64 - expected).abs() < 0.25 * expected,
        "{} laps, expected about {expected:.0}",
        lap.stats.laps
    );
}

/// The fitted rate per lap `(q, σ of ln q)` of a falling sequence.
fn rate(values: &[f64]) -> (f64, f64) {
    match classify_residuals(values, 1e-300) {
        ResidualTrend::Falling {
            rate,
            log_rate_error,
            ..
        } => (rate, log_rate_error),
        other => panic!("{other:?} for {values:?}"),
    }
}

/// The largest load difference [N] between two laps.
fn off(a: &Lap, b: &Lap) -> f64 {
    a.loads
        .iter()
        .zip(&b.loads)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Where a periodic lap exists and attracts, the transient passage after n approach laps starts
/// its recorded lap `P^n(z_entry)`, off the periodic state by about `q^n` (q the lap map's
/// contraction at its fixed point); its loads are off by the same factor and its own residual
/// `|P^{n+1} − P^n|` shrinks by it too. So the rate fitted to the transient passages' residuals
/// over n = 2..9 predicts the rate at which their loads approach the periodic lap's — checked
/// here where no closed form gives q: fig7's bilinear damper (ζ = 0.5) glued to the road, and
/// the same car unilateral under low gravity, where it flies on every lap.
#[test]
fn transient_passages_approach_the_periodic_lap_at_the_rate_their_residuals_predict() {
    let bilinear = car(1.0, 0.2, 0.5);
    for (what, contact, gravity, speed, amplitude) in [
        ("glued", ContactLaw::Bilateral, 9.81, 3.0, 0.5),
        ("flying", ContactLaw::Unilateral, 0.05, 3.0, 0.3),
    ] {
        let c = config(speed, contact, gravity, 1e-12);
        let ring = road(&c, amplitude);
        let passage = Passage::new(&Vehicle::QuarterCar(bilinear), c, DriverChoice::Auto).unwrap();
        let periodic = passage.steady_lap(&ring, None).unwrap();
        let laps: Vec<Lap> = (2..=9)
            .map(|n| passage.transient_lap(&ring, n).unwrap())
            .collect();
        if contact == ContactLaw::Unilateral {
            assert!(periodic.contact[0].flights > 0, "{what}: flies");
            assert!(laps.iter().all(|l| l.contact[0].flights > 0), "{what}");
        }
        let residuals: Vec<f64> = laps.iter().map(|l| l.stats.residual).collect();
        let errors: Vec<f64> = laps.iter().map(|l| off(l, &periodic)).collect();
        let (q_r, s_r) = rate(&residuals);
        let (q_e, s_e) = rate(&errors);
        assert!(q_r < 0.9, "{what}: contracts, q = {q_r}");
        let gap = (q_e.ln() - q_r.ln()).abs();
        assert!(
            gap <= 3.0 * (s_r + s_e) + 0.02 * q_r.ln().abs(),
            "{what}: loads approach at {q_e} (± {s_e:.1e} in ln), residuals predict {q_r} (± {s_r:.1e}); {residuals:?} {errors:?}"
        );
    }
}
