//! Contour lines of a node-centred grid (marching squares) and "nice" contour levels.
//!
//! Values `values[iy·nx + ix]` belong to the nodes `(x[ix], y[iy])`; contours are found on the
//! cells between four nodes, with linear interpolation along the cell edges; the two saddle
//! cases are resolved by the cell's mean.
//!
//! ## References
//! - W. E. Lorensen, H. E. Cline, "Marching cubes", SIGGRAPH 1987 (the 2-D case: marching squares).

/// A contour segment: two points in data coordinates.
pub type Segment = ((f64, f64), (f64, f64));

/// Marching squares: the segments of the `level` contour of `values` (row-major, one row per
/// `y`) on the node grid `x` × `y`. Cells with a NaN corner are skipped.
pub fn contour_segments(x: &[f64], y: &[f64], values: &[f64], level: f64) -> Vec<Segment> {
    let nx = x.len();
    let mut out = Vec::new();
    if nx < 2 || y.len() < 2 || values.len() != nx * y.len() {
        return out;
    }
    let at = |ix: usize, iy: usize| values[iy * nx + ix];
    // Point where the level crosses the edge between (xa, ya, va) and (xb, yb, vb).
    let cross = |a: (f64, f64, f64), b: (f64, f64, f64)| {
        let t = (level - a.2) / (b.2 - a.2);
        (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1))
    };
    for iy in 0..y.len() - 1 {
        for ix in 0..nx - 1 {
            // Corners counter-clockwise from bottom-left.
            let c = [
                (x[ix], y[iy], at(ix, iy)),
                (x[ix + 1], y[iy], at(ix + 1, iy)),
                (x[ix + 1], y[iy + 1], at(ix + 1, iy + 1)),
                (x[ix], y[iy + 1], at(ix, iy + 1)),
            ];
            if c.iter().any(|p| p.2.is_nan()) {
                continue;
            }
            let above: [bool; 4] = [
                c[0].2 > level,
                c[1].2 > level,
                c[2].2 > level,
                c[3].2 > level,
            ];
            // Edge e joins corner e and e+1 (bottom, right, top, left).
            let crossing: Vec<usize> = (0..4).filter(|&e| above[e] != above[(e + 1) % 4]).collect();
            let point = |e: usize| cross(c[e], c[(e + 1) % 4]);
            match crossing.len() {
                2 => out.push((point(crossing[0]), point(crossing[1]))),
                4 => {
                    // Saddle: the centre's mean decides which corners connect.
                    let centre = 0.25 * (c[0].2 + c[1].2 + c[2].2 + c[3].2);
                    if (centre > level) == above[0] {
                        out.push((point(0), point(1)));
                        out.push((point(2), point(3)));
                    } else {
                        out.push((point(3), point(0)));
                        out.push((point(1), point(2)));
                    }
                }
                _ => {}
            }
        }
    }
    out
}

/// About `target` "nice" levels (steps 1, 2, 2.5 or 5 × 10ᵏ) strictly inside `(lo, hi)`.
pub fn nice_levels(lo: f64, hi: f64, target: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite() && hi > lo) || target == 0 {
        return Vec::new();
    }
    let raw = (hi - lo) / target as f64;
    let e = raw.log10().floor() as i32;
    // level i = i·m·10^e, formed as (i·m)/10^(−e) for e < 0 so that 1.2 is 12/10 (the
    // correctly rounded decimal) rather than 6 × 0.2.
    let scale = 10f64.powi(e.abs());
    let to_value = |n: f64| if e < 0 { n / scale } else { n * scale };
    let m = [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .find(|m| to_value(*m) >= raw)
        .unwrap_or(10.0);
    let step = to_value(m);
    let first = (lo / step).floor() as i64 + 1;
    (first..)
        .map(|i| to_value(i as f64 * m))
        .take_while(|v| *v < hi)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A plane `v = x` has its level-0.5 contour on the vertical line x = 0.5 (exact under linear
    /// interpolation, so 1e-12 allows round-off only).
    #[test]
    fn plane_contour_is_straight() {
        let x = [0.0, 0.25, 0.5, 0.75, 1.0];
        let y = [0.0, 0.5, 1.0];
        let values: Vec<f64> = y.iter().flat_map(|_| x.iter().copied()).collect();
        let segs = contour_segments(&x, &y, &values, 0.4);
        assert_eq!(segs.len(), 2);
        for ((ax, _), (bx, _)) in segs {
            assert!((ax - 0.4).abs() < 1e-12 && (bx - 0.4).abs() < 1e-12);
        }
    }

    #[test]
    fn nice_levels_inside_range() {
        assert_eq!(nice_levels(1.0, 2.0, 5), vec![1.2, 1.4, 1.6, 1.8]);
        assert!(nice_levels(1.0, 1.0, 5).is_empty());
    }
}
