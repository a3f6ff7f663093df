//! Placing contour labels so that none overlaps another: each candidate position is tried in
//! order of preference and kept only when its text box, padded by [`PAD`], misses every box
//! placed before it (and every obstacle) and lies inside the plot area.
//!
//! Boxes are in pixels. A label's width is estimated from its length in characters with the
//! widest digit advance of the plots' font (DejaVu Sans: 1303/2048 em = 0.636 em), so the
//! estimate bounds the rendered width of number-like labels from above.

/// Gap kept around each label [px].
pub const PAD: f64 = 2.0;

/// Upper bound of one character's advance in DejaVu Sans for digits, `.`, `-`, `=` and Latin
/// capitals used in labels [em].
pub const CHAR_EM: f64 = 0.64;

/// An axis-aligned box in pixels: `x0 < x1`, `y0 < y1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabelBox {
    /// Left edge.
    pub x0: f64,
    /// Top edge.
    pub y0: f64,
    /// Right edge.
    pub x1: f64,
    /// Bottom edge.
    pub y1: f64,
}

impl LabelBox {
    /// The box of `text` in a `size` px font centred on `(cx, cy)`.
    pub fn centred(cx: f64, cy: f64, text: &str, size: f64) -> Self {
        let w = CHAR_EM * size * text.chars().count() as f64;
        let h = 1.2 * size;
        Self {
            x0: cx - 0.5 * w,
            y0: cy - 0.5 * h,
            x1: cx + 0.5 * w,
            y1: cy + 0.5 * h,
        }
    }

    /// The box grown by `d` on every side.
    pub fn grown(&self, d: f64) -> Self {
        Self {
            x0: self.x0 - d,
            y0: self.y0 - d,
            x1: self.x1 + d,
            y1: self.y1 + d,
        }
    }

    /// Whether the two boxes share interior points.
    pub fn overlaps(&self, o: &Self) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }

    /// Whether `self` lies inside `area`.
    pub fn inside(&self, area: &Self) -> bool {
        self.x0 >= area.x0 && self.x1 <= area.x1 && self.y0 >= area.y0 && self.y1 <= area.y1
    }

    /// Centre.
    pub fn centre(&self) -> (f64, f64) {
        (0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))
    }
}

/// One label wanted: its text and its candidate centres in order of preference [px].
#[derive(Debug, Clone)]
pub struct Wanted {
    /// Text.
    pub text: String,
    /// Candidate centres, best first.
    pub candidates: Vec<(f64, f64)>,
    /// Labels to place from these candidates at most.
    pub count: usize,
    /// Least distance between two labels of this entry [px].
    pub spacing: f64,
}

/// Places the labels greedily, entry by entry: returns `(entry index, box)` for every label put
/// down. No two returned boxes overlap (even grown by [`PAD`]), none overlaps an obstacle, all
/// lie inside `area`.
pub fn place(
    wanted: &[Wanted],
    size: f64,
    area: LabelBox,
    obstacles: &[LabelBox],
) -> Vec<(usize, LabelBox)> {
    let mut placed: Vec<(usize, LabelBox)> = Vec::new();
    for (n, w) in wanted.iter().enumerate() {
        let mut mine = 0;
        for &(cx, cy) in &w.candidates {
            if mine == w.count {
                break;
            }
            let b = LabelBox::centred(cx, cy, &w.text, size);
            let padded = b.grown(PAD);
            let free = padded.inside(&area)
                && !obstacles.iter().any(|o| padded.overlaps(o))
                && !placed.iter().any(|(_, p)| padded.overlaps(&p.grown(PAD)));
            let far = placed.iter().filter(|(k, _)| *k == n).all(|(_, p)| {
                let (px, py) = p.centre();
                (px - cx).hypot(py - cy) >= w.spacing
            });
            if free && far {
                placed.push((n, b));
                mine += 1;
            }
        }
    }
    placed
}

/// Candidate indices into a list of `len` items, ordered by closeness of `i/len` to the nearest
/// of `targets` (fractions in [0, 1]); ties keep the lower index.
pub fn preference_order(len: usize, targets: &[f64]) -> Vec<usize> {
    let score = |i: usize| {
        let f = (i as f64 + 0.5) / len as f64;
        targets
            .iter()
            .map(|t| (f - t).abs())
            .fold(f64::INFINITY, f64::min)
    };
    let mut idx: Vec<usize> = (0..len).collect();
    idx.sort_by(|&a, &b| score(a).total_cmp(&score(b)).then(a.cmp(&b)));
    idx
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Many labels crowding the same spot: the placed ones never overlap, stay inside, keep
    /// their spacing, and the first is where it was wanted.
    #[test]
    fn crowded_labels_never_overlap() {
        let area = LabelBox {
            x0: 0.0,
            y0: 0.0,
            x1: 300.0,
            y1: 200.0,
        };
        let obstacle = LabelBox {
            x0: 140.0,
            y0: 90.0,
            x1: 160.0,
            y1: 110.0,
        };
        let wanted: Vec<Wanted> = (0..20)
            .map(|n| Wanted {
                text: format!("{}", 1.0 + 0.05 * n as f64),
                candidates: (0..60)
                    .map(|k| (150.0 + 3.0 * k as f64 - 90.0, 100.0 + (k % 7) as f64 * 4.0))
                    .collect(),
                count: 2,
                spacing: 30.0,
            })
            .collect();
        let placed = place(&wanted, 12.0, area, &[obstacle]);
        assert!(placed.len() > 3, "something must fit: {}", placed.len());
        for (i, (n, a)) in placed.iter().enumerate() {
            assert!(a.grown(PAD).inside(&area));
            assert!(!a.grown(PAD).overlaps(&obstacle));
            for (m, b) in &placed[i + 1..] {
                assert!(!a.overlaps(b), "{a:?} and {b:?} overlap");
                if n == m {
                    let (ax, ay) = a.centre();
                    let (bx, by) = b.centre();
                    assert!((ax - bx).hypot(ay - by) >= 30.0);
                }
            }
        }
        let ((cx, cy), (wx, wy)) = (placed[0].1.centre(), wanted[0].candidates[0]);
        assert!((cx - wx).abs() < 1e-9 && (cy - wy).abs() < 1e-9);
    }

    #[test]
    fn preference_starts_at_the_targets() {
        // (i + 0.5)/10 is nearest 1/3 at i = 3 and nearest 2/3 at i = 6.
        let order = preference_order(10, &[1.0 / 3.0, 2.0 / 3.0]);
        let mut first = [order[0], order[1]];
        first.sort_unstable();
        assert_eq!(first, [3, 6]);
        assert_eq!(order.len(), 10);
    }
}
