//! Tolerant import of measured profiles: formats, resampling, the seam, and errors by line.

use std::path::Path;
use washboard_road::import::parse_measured;
use washboard_road::{LengthUnit, Ring, RoadError};

/// A measured profile with uneven spacing: x_k = k·h·(1 + 0.3 sin k)-ish, strictly increasing,
/// and a smooth road u(x) [m].
fn uneven_profile(points: usize) -> (Vec<f64>, Vec<f64>) {
    let h = 0.07;
    let mut x = Vec::with_capacity(points);
    let mut acc = 0.0;
    for k in 0..points {
        x.push(acc);
        acc += h * (1.0 + 0.3 * (k as f64).sin());
    }
    let u = x
        .iter()
        .map(|&x| {
            0.004 * (0.9 * x).cos() + 0.0015 * (3.1 * x + 0.4).sin() + 0.0002 * (17.0 * x).cos()
        })
        .collect();
    (x, u)
}

#[test]
fn the_same_road_written_differently_gives_the_same_ring_to_the_precision_written() {
    let (x, u) = uneven_profile(400);
    // reference: metres, every digit, commas, no header
    let exact: String = x
        .iter()
        .zip(&u)
        .map(|(x, u)| format!("{x},{u}\n"))
        .collect();
    // the same road in mm, 6 decimals, a header, semicolons and CRLF line ends
    let mm: String = std::iter::once("distance [mm];elevation [mm]\r\n".to_string())
        .chain(
            x.iter()
                .zip(&u)
                .map(|(x, u)| format!("{:.6};{:.6}\r\n", x * 1e3, u * 1e3)),
        )
        .collect();
    // and in m with tabs and spaces, 6 decimals, a comment
    let blanks: String = std::iter::once("# measured 2026\n".to_string())
        .chain(
            x.iter()
                .zip(&u)
                .map(|(x, u)| format!("  {x:.6}\t {u:.6}\n")),
        )
        .collect();
    let source = Path::new("road.csv");
    let a = parse_measured(&exact, source, LengthUnit::Metre).unwrap();
    let b = parse_measured(&mm, source, LengthUnit::Millimetre).unwrap();
    let c = parse_measured(&blanks, source, LengthUnit::Metre).unwrap();
    let length = 25.0; // shorter than the span (~28 m): truncated
    let n = 1000;
    let (ra, _) = a.resample(length, n).unwrap();
    let (rb, _) = b.resample(length, n).unwrap();
    let (rc, _) = c.resample(length, n).unwrap();
    // Linear interpolation moves by at most ε_u + |slope|·ε_x for data rounded by ε_u in u and
    // ε_x in x (its weights sum to one; a shifted x moves the weight by ε_x/h). Max slope of
    // the road: 0.004·0.9 + 0.0015·3.1 + 0.0002·17 = 0.01165.
    let slope = 0.01165;
    for (r, eps, what) in [
        (&rb, 0.5e-6 * 1e-3, "mm, 6 decimals"),
        (&rc, 0.5e-6, "m, 6 decimals"),
    ] {
        // plus the round-off of the unit conversion (a few ulps of the values)
        let bound = eps + slope * eps + 1e-15;
        let worst = ra
            .iter()
            .zip(r.iter())
            .map(|(p, q)| (p - q).abs())
            .fold(0.0, f64::max);
        assert!(worst <= bound, "{what}: {worst:e} > {bound:e}");
        // and the rounding does show: the comparison is not vacuous
        assert!(worst > 0.0, "{what}");
    }
}

#[test]
fn a_ring_exact_file_is_reproduced_sample_for_sample() {
    // N samples at x_i = iΔx without the repeated end point (the strict reader's format): the
    // ring L = NΔx bridges the last point to the first over one spacing
    let (n, dx) = (64, 0.125);
    let u: Vec<f64> = (0..n).map(|i| (0.3 * i as f64).sin() * 1e-3).collect();
    let text: String = u
        .iter()
        .enumerate()
        .map(|(i, u)| format!("{},{u}\n", i as f64 * dx))
        .collect();
    let profile = parse_measured(&text, Path::new("exact.csv"), LengthUnit::Metre).unwrap();
    let (ring, report) = Ring::from_measured(&profile, n as f64 * dx / 4.0, 4, n / 4).unwrap();
    assert_eq!(ring.samples(), &u[..]);
    assert_eq!(report.points_dropped, 0);
    assert!((report.gap - dx).abs() <= 1e-15);
    assert_eq!(report.jump, u[n - 1] - u[0]);
}

#[test]
fn the_seam_of_a_ramp_is_a_sawtooth_of_its_height() {
    // u = s·x on [0, 40] m, ring L = 30 m (truncated): the ring is one tooth of height J = sL
    let s = 1e-3;
    let text: String = (0..=400)
        .map(|k| {
            let x = k as f64 * 0.1;
            format!("{x} {}\n", s * x)
        })
        .collect();
    let profile = parse_measured(&text, Path::new("ramp.txt"), LengthUnit::Metre).unwrap();
    let (length, n) = (30.0, 300);
    let (samples, report) = profile.resample(length, n).unwrap();
    assert_eq!(report.points_dropped, 400 - 300);
    assert_eq!(report.gap, 0.0);
    let jump = s * length;
    assert!((report.jump - jump).abs() <= 1e-15);
    assert!((report.seam_variance - jump * jump / 12.0).abs() <= 1e-18);
    // the sampled tooth i·J/N, i = 0..N−1, has the variance (J/N)²(N² − 1)/12 → J²/12: all of
    // the ring's variance is the seam's
    let expected = (jump / n as f64).powi(2) * ((n * n - 1) as f64) / 12.0;
    assert!((report.variance - expected).abs() <= 1e-12 * expected);
    assert!((samples[150] - s * 15.0).abs() <= 1e-15);
}

fn parse_error(text: &str) -> (usize, String) {
    match parse_measured(text, Path::new("bad.csv"), LengthUnit::Metre) {
        Err(RoadError::Parse {
            path,
            line,
            message,
        }) => {
            assert_eq!(path, Path::new("bad.csv"));
            (line, message)
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn bad_profiles_are_errors_naming_the_line() {
    let good = "x,u\n0,0\n1,0.1\n2,0.2\n3,0.1\n";
    assert!(parse_measured(good, Path::new("ok.csv"), LengthUnit::Metre).is_ok());
    let (line, msg) = parse_error("x,u\n0,0\n1,NaN\n2,0.2\n3,0.1\n");
    assert_eq!(line, 3);
    assert!(msg.contains("not finite"), "{msg}");
    let (line, msg) = parse_error("0;0\n1;0\n2;inf\n3;0\n");
    assert_eq!(line, 3);
    assert!(msg.contains("not finite"), "{msg}");
    let (line, msg) = parse_error("0,0\n1,0\n\n1,0.2\n3,0.1\n");
    assert_eq!(line, 4, "blank lines count in the numbering");
    assert!(
        msg.contains("must increase") && msg.contains("line 2"),
        "{msg}"
    );
    let (line, msg) = parse_error("x,u\n0,0\n1,0\n2,0\n");
    assert_eq!(line, 4, "too few points: the last line");
    assert!(msg.contains("at least 4"), "{msg}");
    let (line, msg) = parse_error("0,0\n1,0,5\n2,0\n3,0\n");
    assert_eq!(line, 2);
    assert!(msg.contains("2 fields"), "{msg}");
    let (line, msg) = parse_error("0,0\n1,0\nabc,0\n3,0\n");
    assert_eq!(line, 3, "only the first line may be a header");
    assert!(msg.contains("not a number"), "{msg}");
}

#[test]
fn rings_the_profile_cannot_fill_are_errors() {
    // span 3 m, 4 points (mean spacing 1 m)
    let profile = parse_measured(
        "0,0\n1,0.1\n2,0.2\n3,0.1\n",
        Path::new("p.csv"),
        LengthUnit::Metre,
    )
    .unwrap();
    // ring spacing 4 m > span
    let e = profile.resample(8.0, 2).unwrap_err();
    assert!(e.to_string().contains("less than one ring spacing"), "{e}");
    // ring 5.5 m > span + 2 mean spacings
    let e = profile.resample(5.5, 55).unwrap_err();
    assert!(e.to_string().contains("nothing to fill it with"), "{e}");
    assert!(e.to_string().starts_with("p.csv:4:"), "{e}");
    // 5 m is just inside
    assert!(profile.resample(5.0, 50).is_ok());
}

#[test]
fn units_are_m_or_mm() {
    assert_eq!(LengthUnit::from_symbol("m"), Some(LengthUnit::Metre));
    assert_eq!(LengthUnit::from_symbol("mm"), Some(LengthUnit::Millimetre));
    assert_eq!(LengthUnit::from_symbol("cm"), None);
    let p = parse_measured(
        "0 0\n1000 1\n2000 2\n3000 1\n",
        Path::new("mm.txt"),
        LengthUnit::Millimetre,
    )
    .unwrap();
    assert_eq!(p.x, [0.0, 1.0, 2.0, 3.0]);
    assert_eq!(p.u, [0.0, 1e-3, 2e-3, 1e-3]);
}

#[test]
fn the_seam_warning_says_how_much_of_the_road_it_is() {
    let ramp: String = (0..=400)
        .map(|k| format!("{} {}\n", k as f64 * 0.1, 1e-3 * k as f64 * 0.1))
        .collect();
    let profile = parse_measured(&ramp, Path::new("ramp.txt"), LengthUnit::Metre).unwrap();
    let (_, report) = profile.resample(30.0, 300).unwrap();
    let warning = report
        .warning(0.01)
        .expect("all of a ramp's variance is its seam");
    assert!(warning.contains("100.0 %"), "{warning}");
    // a periodic profile written with its end point repeated has no seam
    let periodic: String = (0..=400)
        .map(|k| {
            format!(
                "{} {}\n",
                k as f64 * 0.1,
                1e-3 * (std::f64::consts::TAU * k as f64 / 400.0).sin()
            )
        })
        .collect();
    let profile = parse_measured(&periodic, Path::new("sine.txt"), LengthUnit::Metre).unwrap();
    let (_, report) = profile.resample(40.0, 400).unwrap();
    assert!(
        report.jump.abs() < 1e-15 && report.warning(0.01).is_none(),
        "{report:?}"
    );
}

#[test]
fn picked_columns_read_x_and_u_from_wider_files() {
    use washboard_road::import::{
        Axis, Column, ColumnUnits, Columns, ImportError, parse_measured_columns,
    };
    let text = "x;left;right;note\n0;1;10;a\n1;2;20;b\n2;3;30;c\n3;4;40;d\n";
    let source = Path::new("survey.csv");
    let pick = |x: Column, u: Column| Columns { x, u };
    let both_m = ColumnUnits::default();
    let p = parse_measured_columns(
        text,
        source,
        Some(&pick(Column::Index(0), Column::Name("right".into()))),
        both_m,
    )
    .unwrap();
    assert_eq!(
        (p.x, p.u),
        (vec![0.0, 1.0, 2.0, 3.0], vec![10.0, 20.0, 30.0, 40.0])
    );
    // x from a named column, u in mm: only u is scaled.
    let p = parse_measured_columns(
        text,
        source,
        Some(&pick(Column::Name("left".into()), Column::Index(0))),
        ColumnUnits {
            x: LengthUnit::Metre,
            u: LengthUnit::Millimetre,
        },
    )
    .unwrap();
    assert_eq!(
        (p.x, p.u),
        (vec![1.0, 2.0, 3.0, 4.0], vec![0.0, 1e-3, 2e-3, 3e-3])
    );
    let column_error =
        |columns: Columns| match parse_measured_columns(text, source, Some(&columns), both_m) {
            Err(ImportError::Column(e)) => (e.axis, e.message),
            other => panic!("expected a column error, got {other:?}"),
        };
    let (axis, message) = column_error(pick(Column::Index(0), Column::Name("centre".into())));
    assert_eq!(axis, Axis::U);
    assert_eq!(
        message,
        r#"no column named "centre" (header: x, left, right, note)"#
    );
    let (axis, message) = column_error(pick(Column::Index(4), Column::Index(1)));
    assert_eq!(axis, Axis::X);
    assert!(
        message.starts_with("index 4 out of range: the file has 4 columns"),
        "{message}"
    );
    // A ragged line is an error of that line.
    let ragged = "x,left,right\n0,1,2\n1,2\n2,3,4\n3,4,5\n";
    match parse_measured_columns(ragged, source, Some(&Columns::default()), both_m) {
        Err(ImportError::Road(RoadError::Parse { line, message, .. })) => {
            assert_eq!(line, 3);
            assert!(
                message.contains("expected 3 fields as on line 2"),
                "{message}"
            );
        }
        other => panic!("expected a parse error, got {other:?}"),
    }
}
