//! Unit tests of the heat map (label placement, cells, legends).

use super::*;

fn grid(n: usize) -> Vec<f64> {
    (0..n).map(|i| i as f64 / (n - 1) as f64).collect()
}

/// A field with many closely spaced contours (a steep ramp plus ripples): every label put
/// down is inside the plot, and no two label boxes overlap, checked pairwise.
#[test]
fn contour_labels_never_overlap() {
    let (x, y) = (grid(60), grid(50));
    let values: Vec<f64> = y
        .iter()
        .flat_map(|&yv| x.iter().map(move |&xv| 3.0 * xv + 0.3 * (12.0 * yv).sin()))
        .collect();
    let levels = nice_levels(0.0, 3.0, 40);
    let masked: Vec<bool> = values.iter().map(|v| *v > 2.8).collect();
    let r = render(&HeatMap {
        x: &x,
        y: &y,
        values: &values,
        contour_values: &values,
        levels: &levels,
        label_every: 1,
        label_prefix: "V = ",
        x_label: "x",
        y_label: "y",
        title: "t",
        scale: Scale::Continuous {
            label: "v",
            palette: Palette::Sequential,
        },
        masks: &[Mask {
            label: "masked",
            color: RGBColor(100, 100, 100),
            cells: &masked,
        }],
        nan_label: "nan",
        marker: Some((0.5, 0.5, "mark")),
    })
    .unwrap();
    let boxes: Vec<LabelBox> = r.contour_labels.iter().map(|(_, b)| *b).collect();
    assert!(boxes.len() > 5, "labels placed: {}", boxes.len());
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            assert!(!a.overlaps(b), "{a:?} overlaps {b:?}");
        }
    }
    let masked_n = masked.iter().filter(|m| **m).count();
    assert_eq!(r.mask_legend, vec![("masked".to_string(), masked_n)]);
    assert!(r.svg.contains(&format!("masked ({masked_n})")));
}

/// Every colour that is not a value has a legend entry: NaN cells outside the masks get
/// the `nan_label` entry, and a class map lists only the classes present.
#[test]
fn unexplained_cells_get_the_nan_entry() {
    let (x, y) = (grid(4), grid(3));
    let mut values = vec![1.0; 12];
    values[5] = f64::NAN;
    values[6] = -1.0;
    let classes = [
        Class {
            value: 1.0,
            label: "up",
            color: RGBColor(200, 0, 0),
        },
        Class {
            value: -1.0,
            label: "down",
            color: RGBColor(0, 0, 200),
        },
        Class {
            value: 0.0,
            label: "flat",
            color: WHITE,
        },
    ];
    let r = render(&HeatMap {
        x: &x,
        y: &y,
        values: &values,
        contour_values: &values,
        levels: &[],
        label_every: 0,
        label_prefix: "",
        x_label: "x",
        y_label: "y",
        title: "t",
        scale: Scale::Classes(&classes),
        masks: &[],
        nan_label: "resonance",
        marker: None,
    })
    .unwrap();
    assert_eq!(r.mask_legend, vec![("resonance".to_string(), 1)]);
    // plotters writes each text on a line of its own.
    assert!(r.svg.contains("\nup\n") && r.svg.contains("\ndown\n"));
    assert!(!r.svg.contains("\nflat\n"));
    assert!(r.svg.contains("\n10 points\n") && r.svg.contains("\n1 point\n"));
}
