//! The probes of a lap: the wheel positions at which the motion is recorded, as
//! `(half step, time into it [s], index)` sorted along the lap, and their cache in a
//! workspace (the glued and the flight steady laps of a campaign ask for the same ones every
//! vehicle).

use super::{ExactError, ExactQuarterCar, RoadView};

/// One probe: the half step it lies on, the time into that half step [s] and the index of its
/// position in the caller's list.
pub(super) type Probe = (usize, f64, usize);

/// The probes of the last positions asked for, with the sort's buffers (all reused).
#[derive(Debug, Clone, Default)]
pub(super) struct ProbeCache {
    probes: Vec<Probe>,
    unsorted: Vec<Probe>,
    bucket_start: Vec<usize>,
    bucket_next: Vec<usize>,
    /// What `probes` were made from: the positions, the road's N and Δx and the car's Δx and
    /// v, bit for bit (`None` until made, and after an error), so that the same probes are not
    /// made again.
    made_from: Option<(Vec<f64>, [u64; 4])>,
}

impl ProbeCache {
    /// The probes of `positions` [m] on `road` for `car`, made again only where the positions,
    /// the road's N and Δx or the car's Δx and v changed (the same probes bit for bit either
    /// way). Errors: a position that is not finite.
    pub(super) fn probes(
        &mut self,
        car: &ExactQuarterCar,
        road: RoadView<'_>,
        positions: &[f64],
    ) -> Result<&[Probe], ExactError> {
        let key = [
            road.len() as u64,
            road.spacing().to_bits(),
            car.spacing.to_bits(),
            car.speed.to_bits(),
        ];
        let same = |(p, k): &(Vec<f64>, [u64; 4])| {
            *k == key
                && p.len() == positions.len()
                && p.iter()
                    .zip(positions)
                    .all(|(a, b)| a.to_bits() == b.to_bits())
        };
        if !self.made_from.as_ref().is_some_and(same) {
            let mut made = self.made_from.take().unwrap_or_default();
            self.make(car, road, positions)?;
            made.0.clear();
            made.0.extend_from_slice(positions);
            made.1 = key;
            self.made_from = Some(made);
        }
        Ok(&self.probes)
    }

    /// The probes of `positions` on `road` for `car` into `self.probes`: each position wrapped
    /// onto the ring and sorted by (half step, time), stably.
    fn make(
        &mut self,
        car: &ExactQuarterCar,
        road: RoadView<'_>,
        positions: &[f64],
    ) -> Result<(), ExactError> {
        let length = road.ring_length();
        let steps = 2 * road.len();
        let unsorted = &mut self.unsorted;
        unsorted.clear();
        for (k, &x) in positions.iter().enumerate() {
            let (hs, tau) = locate(x, (length, steps), (car.spacing, car.speed, car.half))?;
            unsorted.push((hs, tau, k));
        }
        // Stable sort by (half step, time): a counting sort on the half step, then a stable
        // sort of each half step's few probes by time (the same order as one comparison sort).
        let (start, next) = (&mut self.bucket_start, &mut self.bucket_next);
        start.clear();
        start.resize(steps + 1, 0);
        for p in unsorted.iter() {
            start[p.0 + 1] += 1;
        }
        for j in 0..steps {
            start[j + 1] += start[j];
        }
        next.clear();
        next.extend_from_slice(start);
        let probes = &mut self.probes;
        probes.clear();
        probes.extend_from_slice(unsorted);
        for &p in unsorted.iter() {
            probes[next[p.0]] = p;
            next[p.0] += 1;
        }
        for j in 0..steps {
            let bucket = &mut probes[start[j]..start[j + 1]];
            if bucket.len() > 1 {
                // (Stable and in place for the few probes of a half step: no allocation.)
                insertion_sort_by_time(bucket);
            }
        }
        Ok(())
    }
}

impl ExactQuarterCar {
    /// The probes of `positions` [m] (see [`ProbeCache::probes`]), made afresh.
    pub(super) fn probes(
        &self,
        road: RoadView<'_>,
        positions: &[f64],
    ) -> Result<Vec<Probe>, ExactError> {
        let mut cache = ProbeCache::default();
        cache.make(self, road, positions)?;
        Ok(cache.probes)
    }
}

/// The half step and the time into it [s] at which a wheel at `x` [m] is, on a ring of
/// `length` [m] and `steps` half steps, with knots `spacing` [m] apart driven at `speed` [m/s]
/// (half steps of `half` [s]): `x` wrapped onto the ring. Errors: `x` not finite.
pub(crate) fn locate(
    x: f64,
    (length, steps): (f64, usize),
    (spacing, speed, half): (f64, f64, f64),
) -> Result<(usize, f64), ExactError> {
    if !x.is_finite() {
        return Err(ExactError::InvalidParameter {
            name: "trace position",
            value: x,
            requirement: "finite",
        });
    }
    let xw = washboard_road::wrap_onto_ring(x, length);
    // `xw ≥ 0`, so the truncating cast is the floor (and saturates, as `floor` would).
    let hs = ((xw / (0.5 * spacing)) as usize).min(steps - 1);
    let tau = ((xw - hs as f64 * 0.5 * spacing) / speed).clamp(0.0, half);
    Ok((hs, tau))
}

/// Stable sort by time (`.1`, total order) of a short list, in place: the same order as
/// `sort_by(|p, q| p.1.total_cmp(&q.1))`, which may allocate.
fn insertion_sort_by_time(list: &mut [Probe]) {
    for i in 1..list.len() {
        let mut j = i;
        while j > 0 && list[j - 1].1.total_cmp(&list[j].1).is_gt() {
            list.swap(j - 1, j);
            j -= 1;
        }
    }
}
