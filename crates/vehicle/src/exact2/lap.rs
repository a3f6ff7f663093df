//! One lap: reconciling the start state with the road, the knot-by-knot drive with the cell
//! loads from momentum, the probes, the contact statistics and the lap map's Jacobian.

use super::build::{StepMats, shift};
use super::search::GCache;
use super::step::{Acc, Run};
use super::{
    ExactError, ExactWheeledQuarterCar, Mode, RoadView, Susp, WheeledLap, WheeledState,
    WheeledTracePoint,
};
use crate::ContactMode;
use nalgebra::Vector4;

/// A probe: (half step, time into it, index into the trace).
pub(crate) type Probe = (usize, f64, usize);

impl ExactWheeledQuarterCar {
    /// Reconciles a start state with the road at knot 0: the contact state from `δ` and `N`
    /// (a flight continues unless the tyre is compressed and pushes; contact continues unless
    /// `N < 0`), a stick state projected onto `w = 0` (momentum kept) and released where the
    /// friction cannot hold it, a slip mode following the sign of `w`.
    pub(crate) fn reconcile(
        &self,
        road: RoadView<'_>,
        start: &WheeledState,
    ) -> Result<Run, ExactError> {
        let z = Vector4::from(start.vector());
        if !z.iter().all(|v| v.is_finite()) {
            return Err(ExactError::InvalidState {
                y: start.ys,
                ydot: start.vs,
            });
        }
        let c0 = road.coefficients()[0];
        let v = self.speed;
        let (u, ud) = (c0[0], v * c0[1]);
        let q = self.ct * u + self.dt * ud;
        let delta = self.static_load / self.ct - (z[2] - u);
        let normal = self.static_load - (self.ct * z[2] + self.dt * z[3] - q);
        let flight = self.unilateral
            && if start.flight {
                !(delta > 0.0 && normal > 0.0)
            } else {
                normal < 0.0
            };
        let mut run = Run {
            z,
            mode: Mode {
                susp: Susp::Stick,
                flight,
            },
            cache: GCache::default(),
        };
        let w = z[1] - z[3];
        let decide = |run: &mut Run| {
            let f = self.holding_force(&run.z, q, flight);
            if f.abs() <= self.friction {
                let vm = (self.ms * run.z[1] + self.mu * run.z[3]) / (self.ms + self.mu);
                run.z[1] = vm;
                run.z[3] = vm;
                Susp::Stick
            } else if f > 0.0 {
                Susp::Slip(0)
            } else {
                Susp::Slip(1)
            }
        };
        run.mode.susp = match start.mode {
            ContactMode::Stick if !self.smooth => decide(&mut run),
            _ if w > 0.0 => Susp::Slip(0),
            _ if w < 0.0 => Susp::Slip(1),
            _ if !self.smooth => decide(&mut run),
            ContactMode::SlipPositive => Susp::Slip(0),
            _ => Susp::Slip(1),
        };
        if self.smooth && run.mode.susp == Susp::Stick {
            run.mode.susp = Susp::Slip(0);
        }
        Ok(run)
    }

    fn public(run: &Run) -> WheeledState {
        WheeledState {
            ys: run.z[0],
            vs: run.z[1],
            yu: run.z[2],
            vu: run.z[3],
            mode: run.mode.susp.public(),
            flight: run.mode.flight,
        }
    }

    /// Drives one lap from `start` (at knot 0, t = 0) and returns the cell loads, the end
    /// state, the counters, contact statistics, event log and the lap map's Jacobian.
    pub fn drive_lap(
        &self,
        road: RoadView<'_>,
        start: WheeledState,
    ) -> Result<WheeledLap, ExactError> {
        self.drive::<true>(road, start, &mut [], &[])
    }

    /// Drives one lap, writing the motion at each probe (sorted along the lap) to
    /// `trace[index]`. Without `FULL` (a lap of the steady iteration that is not returned) the
    /// loads, counters and events are left empty; the end state, Jacobian and scales are the
    /// same.
    pub(crate) fn drive<const FULL: bool>(
        &self,
        road: RoadView<'_>,
        start: WheeledState,
        trace: &mut [WheeledTracePoint],
        probes: &[Probe],
    ) -> Result<WheeledLap, ExactError> {
        if ((road.spacing() - self.spacing) / self.spacing).abs() > 1e-12 {
            return Err(ExactError::SpacingMismatch {
                expected: self.spacing,
                road: road.spacing(),
            });
        }
        let coeffs = road.coefficients();
        let n = coeffs.len();
        let v = self.speed;
        let (v2, v3) = (v * v, v * v * v);
        let dx = self.spacing;
        let h = self.half;
        let lsub = self.sub_len;
        let mut run = self.reconcile(road, &start)?;
        let start_state = Self::public(&run);
        let started_in_flight = run.mode.flight;
        let mut acc = Acc::new();
        if run.mode.susp == Susp::Stick {
            // A sticking start is projected onto w = 0 (momentum kept): the lap map's Jacobian
            // starts with that projection.
            acc.jac = self.stick_projection();
        }
        let mut mids = if FULL { vec![0.0; n] } else { Vec::new() };
        let (mut max_y, mut max_v, mut max_u) = (0.0_f64, 0.0_f64, 0.0_f64);
        // Step matrices of the six modes at each probe offset into its piece (a window of fixed
        // length on a uniform grid has few offsets).
        let mut hints: Vec<(f64, Vec<StepMats>)> = Vec::new();
        let mut probe_idx = 0usize;
        for (i, c) in coeffs.iter().enumerate() {
            max_u = max_u.max(c[0].abs());
            for half in 0..2 {
                let s0 = 0.5 * dx * half as f64;
                // u on the half step as a cubic in time τ
                let p = [
                    c[0] + s0 * (c[1] + s0 * (c[2] + s0 * c[3])),
                    v * (c[1] + s0 * (2.0 * c[2] + 3.0 * s0 * c[3])),
                    v2 * (c[2] + 3.0 * c[3] * s0),
                    v3 * c[3],
                ];
                let hs = 2 * i + half;
                let t_half = (2 * i + half) as f64 * h;
                let x_half = i as f64 * dx + s0;
                for j in 0..self.sub {
                    let a = j as f64 * lsub;
                    let u = if j == 0 { p } else { shift(&p, a) };
                    let pr = self.piece_road(u, t_half + a, x_half + v * a);
                    while probe_idx < probes.len() && probes[probe_idx].0 == hs {
                        let (_, tau, k) = probes[probe_idx];
                        let jj = ((tau / lsub) as usize).min(self.sub - 1);
                        if jj != j {
                            break;
                        }
                        let off = tau - a;
                        let mut r = run;
                        let mut scratch = Acc::new();
                        if off > 0.0 {
                            if hints.len() < 8 && !hints.iter().any(|(o, _)| *o == off) {
                                let mats = self
                                    .modes
                                    .iter()
                                    .map(|m| StepMats::new(&m.a, &m.d, &m.r, off))
                                    .collect();
                                hints.push((off, mats));
                            }
                            let hint = hints.iter().find(|(o, _)| *o == off).map(|(_, m)| &m[..]);
                            self.advance::<false, false>(&mut r, &pr, off, &mut scratch, hint)?;
                        }
                        trace[k] = WheeledTracePoint {
                            x: pr.x0 + v * off,
                            t: pr.t0 + off,
                            z: [r.z[0], r.z[1], r.z[2], r.z[3]],
                            momentum: self.ms * r.z[1] + self.mu * r.z[3],
                            flight: r.mode.flight,
                        };
                        probe_idx += 1;
                    }
                    self.advance::<true, FULL>(&mut run, &pr, lsub, &mut acc, None)?;
                }
                if half == 0 {
                    let z = &run.z;
                    if FULL {
                        mids[i] = self.ms * z[1] + self.mu * z[3];
                    }
                    max_y = max_y.max(z[0].abs()).max(z[2].abs());
                    max_v = max_v.max(z[1].abs()).max(z[3].abs());
                }
            }
        }
        self.flush(&mut acc);
        let end_state = Self::public(&run);
        let cell_time = dx / v;
        let duration = n as f64 * cell_time;
        let p_start = self.ms * start_state.vs + self.mu * start_state.vu;
        let p_end = self.ms * end_state.vs + self.mu * end_state.vu;
        let force_mean = -(p_end - p_start) / duration;
        if FULL {
            // F̄_i = −(p_{i+½} − p_{i−½}) / (Δx/v), in place (backwards); the cell of sample 0
            // takes the last midpoint as its left boundary (exact for a periodic lap).
            let k = -1.0 / cell_time;
            let last = mids[n - 1];
            for i in (1..n).rev() {
                mids[i] = k * (mids[i] - mids[i - 1]);
            }
            mids[0] = k * (mids[0] - last);
            // A flight through the lap's end: its end piece, joined with the start's piece.
            if let Some(t0) = acc.flight_since {
                let tail = duration - t0;
                acc.flight_time += tail;
                let joined = if started_in_flight {
                    tail + acc.first_landing.unwrap_or(0.0)
                } else {
                    tail
                };
                acc.stats.longest_flight = acc.stats.longest_flight.max(joined);
            } else if run.mode.flight && started_in_flight && acc.first_landing.is_none() {
                acc.flight_time = duration;
                acc.stats.longest_flight = duration;
            } else if let Some(tl) = acc.first_landing {
                acc.stats.longest_flight = acc.stats.longest_flight.max(tl);
            }
            acc.stats.contact_time = (duration - acc.flight_time).max(0.0);
        }
        acc.stats.subintervals = self.sub;
        let jac = acc.jac;
        let scale_y = max_y + max_u;
        Ok(WheeledLap {
            loads: mids,
            start_state,
            end_state,
            stats: acc.stats,
            events: acc.events,
            force_mean,
            duration,
            jacobian: std::array::from_fn(|i| std::array::from_fn(|j| jac[(i, j)])),
            scale_y,
            scale_v: max_v,
            round_off_floor: Self::relative(acc.noise_y2.sqrt(), scale_y)
                .max(Self::relative(acc.noise_v2.sqrt(), max_v)),
        })
    }

    /// `d / s`, with 0/0 = 0 and d/0 = ∞.
    pub(crate) fn relative(d: f64, s: f64) -> f64 {
        if s > 0.0 {
            d / s
        } else if d == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }

    /// The probes of `positions` [m] (wrapped onto the ring), sorted along the lap.
    pub(crate) fn probes(
        &self,
        road: RoadView<'_>,
        positions: &[f64],
    ) -> Result<Vec<Probe>, ExactError> {
        let length = road.ring_length();
        let steps = 2 * road.len();
        let mut probes = Vec::with_capacity(positions.len());
        for (k, &x) in positions.iter().enumerate() {
            let grid = (self.spacing, self.speed, self.half);
            let (hs, tau) = crate::exact::locate_probe(x, (length, steps), grid)?;
            probes.push((hs, tau, k));
        }
        probes.sort_by(|p, q| p.0.cmp(&q.0).then(p.1.total_cmp(&q.1)));
        Ok(probes)
    }

    /// `count` placeholder trace points (each probe overwrites its own).
    pub(crate) fn blank_trace(count: usize) -> Vec<WheeledTracePoint> {
        vec![
            WheeledTracePoint {
                x: 0.0,
                t: 0.0,
                z: [0.0; 4],
                momentum: 0.0,
                flight: false,
            };
            count
        ]
    }
}
