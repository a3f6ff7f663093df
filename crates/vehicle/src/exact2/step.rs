//! Propagation over one piece with its events: the exact step, the event search, the mode
//! switches with their saltation matrices, the lazily multiplied Jacobian and the flight
//! bookkeeping.

use super::build::{StepMats, expm_short};
use super::search::{GCache, Local};
use super::{
    Event, EventKind, ExactError, ExactWheeledQuarterCar, Mode, ModeData, PieceRoad, Role, Susp,
    WheeledLapStats,
};
use crate::exact::MAX_EVENTS_PER_HALF_STEP;
use nalgebra::{Matrix4, Vector4};

/// The motion: state and mode.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Run {
    pub(crate) z: Vector4<f64>,
    pub(crate) mode: Mode,
    /// The switching functions at `z` (valid only at a piece boundary reached by a whole piece
    /// in the same mode).
    pub(crate) cache: GCache,
}

/// Accumulators of one lap.
pub(crate) struct Acc {
    pub(crate) stats: WheeledLapStats,
    pub(crate) events: Vec<Event>,
    /// Jacobian so far, without the `pending` whole pieces.
    pub(crate) jac: Matrix4<f64>,
    /// Whole pieces of one mode (index, count) not yet multiplied into `jac`.
    pub(crate) pending: (usize, u32),
    pub(crate) noise_y2: f64,
    pub(crate) noise_v2: f64,
    /// Start of the current flight [s], when it began within the lap.
    pub(crate) flight_since: Option<f64>,
    /// The first landing [s] of a lap that started in flight.
    pub(crate) first_landing: Option<f64>,
    pub(crate) flight_time: f64,
}

impl Acc {
    pub(crate) fn new() -> Self {
        Self {
            stats: WheeledLapStats::default(),
            events: Vec::new(),
            jac: Matrix4::identity(),
            pending: (0, 0),
            noise_y2: 0.0,
            noise_v2: 0.0,
            flight_since: None,
            first_landing: None,
            flight_time: 0.0,
        }
    }
}

impl ExactWheeledQuarterCar {
    /// Multiplies the pending whole pieces into the Jacobian (`e^{AL}` to the count, by
    /// repeated squaring).
    pub(crate) fn flush(&self, acc: &mut Acc) {
        let (mi, mut n) = acc.pending;
        if n == 0 {
            return;
        }
        let mut base = self.modes[mi].e;
        let mut power = Matrix4::<f64>::identity();
        while n > 0 {
            if n & 1 == 1 {
                power *= base;
            }
            n >>= 1;
            if n > 0 {
                base *= base;
            }
        }
        acc.jac = power * acc.jac;
        acc.pending = (mi, 0);
    }

    #[inline(always)]
    fn pend(&self, acc: &mut Acc, mi: usize) {
        if acc.pending.1 > 0 && acc.pending.0 != mi {
            self.flush(acc);
        }
        acc.pending = (mi, acc.pending.1 + 1);
    }

    /// The rounding bound of one piece's step (see [`super::WheeledLap::round_off_floor`]).
    #[inline(always)]
    fn round_off(md: &ModeData, acc: &mut Acc, z: &Vector4<f64>, q: &[f64; 4]) {
        let y = z[0].abs().max(z[2].abs());
        let v = z[1].abs().max(z[3].abs());
        let mut ey = md.e_abs[0] * y + md.e_abs[1] * v + md.t_abs[4][0];
        let mut ev = md.e_abs[2] * y + md.e_abs[3] * v + md.t_abs[4][1];
        for (qj, t) in q.iter().zip(&md.t_abs) {
            ey += qj.abs() * t[0];
            ev += qj.abs() * t[1];
        }
        let (ey, ev) = (f64::EPSILON * ey, f64::EPSILON * ev);
        acc.noise_y2 += ey * ey;
        acc.noise_v2 += ev * ev;
    }

    /// The state after a whole piece of mode `md` from `z`: `e^{AL} z + Σ_j t_j q_j + t_r`.
    #[inline(always)]
    fn whole_step(md: &ModeData, z: &Vector4<f64>, pr: &PieceRoad) -> Vector4<f64> {
        md.e * z
            + md.t[0] * pr.q[0]
            + md.t[1] * pr.q[1]
            + md.t[2] * pr.q[2]
            + md.t[3] * pr.q[3]
            + md.tr
    }

    /// Keeps `w = 0` exactly in stick: both velocities become the momentum's
    /// `(m_s ẏ_s + m_u ẏ_u)/M` (a step's two velocity rows agree to rounding only).
    #[inline(always)]
    fn share_velocity(&self, z: &mut Vector4<f64>) {
        let v = (self.ms * z[1] + self.mu * z[3]) / (self.ms + self.mu);
        z[1] = v;
        z[3] = v;
    }

    /// The needed holding force of the suspension in stick at `z` (road forcing `q`), in the
    /// contact state `flight`: `f = m_s F_t/M − c(y_s − y_u)`, `F_t = S` in flight.
    #[inline]
    pub(crate) fn holding_force(&self, z: &Vector4<f64>, q: f64, flight: bool) -> f64 {
        let ft = if flight {
            self.static_load
        } else {
            self.ct * z[2] + self.dt * z[3] - q
        };
        self.ms * ft / (self.ms + self.mu) - self.c * (z[0] - z[2])
    }

    /// The momentum projection onto `w = 0`: both velocities become `(m_s ẏ_s + m_u ẏ_u)/M`.
    pub(crate) fn stick_projection(&self) -> Matrix4<f64> {
        let (a, b) = (self.ms / (self.ms + self.mu), self.mu / (self.ms + self.mu));
        let mut p = Matrix4::identity();
        for row in [1, 3] {
            p[(row, 1)] = a;
            p[(row, 3)] = b;
        }
        p
    }

    /// The slip mode a holding force `f` beyond the friction drives: `sgn f`.
    #[inline]
    fn slip_of(f: f64) -> Susp {
        if f > 0.0 {
            Susp::Slip(0)
        } else {
            Susp::Slip(1)
        }
    }

    /// Propagates `run` over `[0, s_end]` of one piece, handling events. `JAC`: the Jacobian
    /// and the round-off floor; `FULL`: counters, flight bookkeeping and the event log. `hint`:
    /// the steps over `s_end` of the six modes (probes at a fixed offset).
    pub(crate) fn advance<const JAC: bool, const FULL: bool>(
        &self,
        run: &mut Run,
        pr: &PieceRoad,
        s_end: f64,
        acc: &mut Acc,
        hint: Option<&[StepMats]>,
    ) -> Result<(), ExactError> {
        // The common piece first: a whole piece from a start whose switching functions are
        // known, with nothing for the event search to look into. It is what the loop below does
        // for it (the same step and the same tests on the same numbers, so the same bits),
        // without the loop's event bookkeeping; anything else goes to the loop.
        if run.cache.valid && hint.is_none() && s_end == self.sub_len {
            let mi = run.mode.index();
            let md = &self.modes[mi];
            let zb = Self::whole_step(md, &run.z, pr);
            if self.whole_piece_is_clean(md, &zb, s_end, pr, &mut run.cache) {
                if JAC {
                    self.pend(acc, mi);
                    Self::round_off(md, acc, &run.z, &pr.q);
                }
                if FULL {
                    acc.stats.substeps += 1;
                }
                run.z = zb;
                run.cache.g = run.cache.next;
                if run.mode.susp == Susp::Stick {
                    self.share_velocity(&mut run.z);
                }
                return Ok(());
            }
        }
        let mut s = 0.0;
        let mut events = 0usize;
        let mut skip = 0u8;
        loop {
            if s >= s_end {
                return Ok(());
            }
            let mi = run.mode.index();
            let md = &self.modes[mi];
            let whole = s == 0.0 && s_end == self.sub_len;
            let mut local: Option<Local> = None;
            run.cache.valid &= s == 0.0 && skip == 0;
            let zb = if whole {
                Self::whole_step(md, &run.z, pr)
            } else if let (0.0, Some(h)) = (s, hint) {
                h[mi].apply(&run.z, &pr.q)
            } else {
                let loc = Local::new(md, &run.z, pr, s, self.terms(s_end - s));
                let zb = loc.series.eval(s_end - s);
                local = Some(loc);
                zb
            };
            let found = if md.switches.is_empty() {
                None
            } else {
                self.search(
                    md,
                    &run.z,
                    s,
                    &zb,
                    s_end,
                    pr,
                    skip,
                    &mut local,
                    &mut acc.stats.refined,
                    &mut run.cache,
                )
            };
            let Some(found) = found else {
                if JAC {
                    if whole {
                        self.pend(acc, mi);
                    } else {
                        self.flush(acc);
                        let e = match (s, hint) {
                            (0.0, Some(h)) => h[mi].e,
                            _ => expm_short(&md.a, s_end - s, self.terms(s_end - s)),
                        };
                        acc.jac = e * acc.jac;
                    }
                    Self::round_off(md, acc, &run.z, &pr.q);
                }
                if FULL {
                    acc.stats.substeps += 1;
                }
                run.z = zb;
                run.cache.valid = whole && skip == 0;
                run.cache.g = run.cache.next;
                if run.mode.susp == Susp::Stick {
                    self.share_velocity(&mut run.z);
                }
                return Ok(());
            };
            if found.s > s {
                let loc = local
                    .get_or_insert_with(|| Local::new(md, &run.z, pr, s, self.terms(s_end - s)));
                let zr = loc.series.eval(found.s - s);
                if JAC {
                    self.flush(acc);
                    acc.jac = expm_short(&md.a, found.s - s, self.terms(found.s - s)) * acc.jac;
                    Self::round_off(md, acc, &run.z, &pr.q);
                }
                if FULL {
                    acc.stats.substeps += 1;
                }
                run.z = zr;
                if run.mode.susp == Susp::Stick {
                    self.share_velocity(&mut run.z);
                }
            }
            s = found.s;
            run.cache.valid = false;
            events += 1;
            if events > MAX_EVENTS_PER_HALF_STEP {
                return Err(ExactError::Zeno {
                    x: pr.x0 + self.speed * s,
                    time: pr.t0 + s,
                    events,
                });
            }
            let role = md.switches[found.index].0;
            if role == Role::Landing && !self.landing_complete(md, &run.z, pr, s, found.index) {
                // One landing condition met, another not yet: no event, keep searching the rest.
                skip |= 1 << found.index;
                continue;
            }
            let before = run.mode;
            self.switch::<JAC, FULL>(run, md, found.index, !found.immediate, pr, s, acc);
            // A function found negative at the start whose switch keeps the mode (a rounding
            // sign of w = 0 after a release, say): masked for the rest of the piece.
            skip = if run.mode == before {
                skip | (1 << found.index)
            } else {
                0
            };
        }
    }

    /// True when every landing function of the flight mode `md` other than `index` is
    /// negative (beyond its rounding) at `z`: the tyre is compressed and pushes.
    fn landing_complete(
        &self,
        md: &ModeData,
        z: &Vector4<f64>,
        pr: &PieceRoad,
        s: f64,
        index: usize,
    ) -> bool {
        let (u, ud, q, qd) = Self::road_at(pr, s);
        md.switches.iter().enumerate().all(|(i, (role, sw))| {
            i == index
                || *role != Role::Landing
                || sw.value_rate(z, u, ud, q, qd).0 < -sw.noise(z, u, q)
        })
    }

    /// The mode switch at a zero of switching function `index` of mode `md` at piece time `s`
    /// (`crossing`: a true crossing, with its saltation; otherwise a jump of the road's
    /// derivatives or a start off the mode's region, where the state is continuous and the
    /// Jacobian is carried unchanged).
    #[allow(clippy::too_many_arguments)]
    fn switch<const JAC: bool, const FULL: bool>(
        &self,
        run: &mut Run,
        md: &ModeData,
        index: usize,
        crossing: bool,
        pr: &PieceRoad,
        s: f64,
        acc: &mut Acc,
    ) {
        let (role, sw) = md.switches[index];
        let (u, ud, q, qd) = Self::road_at(pr, s);
        let old = run.mode;
        let t = pr.t0 + s;
        let mut new = old;
        let kind = match role {
            Role::Reversal => {
                let f = self.holding_force(&run.z, q, old.flight);
                if f.abs() <= self.friction {
                    new.susp = Susp::Stick;
                    EventKind::Stick
                } else {
                    new.susp = Self::slip_of(f);
                    EventKind::Slip
                }
            }
            Role::Release => {
                new.susp = Self::slip_of(self.holding_force(&run.z, q, old.flight));
                EventKind::Slip
            }
            Role::LiftOff => {
                new.flight = true;
                EventKind::LiftOff
            }
            Role::Landing => {
                new.flight = false;
                EventKind::Landing
            }
        };
        if JAC {
            self.flush(acc);
            if kind == EventKind::Stick {
                // The momentum projection onto w = 0 (the fields agree there, no saltation term).
                acc.jac = self.stick_projection() * acc.jac;
            } else if crossing {
                let nd = &self.modes[new.index()];
                let f_old = md.a * run.z + md.d * q + md.r;
                let f_new = nd.a * run.z + nd.d * q + nd.r;
                let rate = sw.value_rate(&run.z, u, ud, q, qd).1;
                if rate != 0.0 && rate.is_finite() {
                    acc.jac += (f_new - f_old) * (sw.l.transpose() * acc.jac) / rate;
                }
            }
        }
        if kind == EventKind::Stick {
            self.share_velocity(&mut run.z);
        }
        run.mode = new;
        if FULL {
            acc.stats.events += 1;
            match kind {
                EventKind::Stick => acc.stats.sticks += 1,
                EventKind::LiftOff => {
                    acc.stats.flights += 1;
                    acc.flight_since = Some(t);
                }
                EventKind::Landing => {
                    if let Some(t0) = acc.flight_since.take() {
                        acc.flight_time += t - t0;
                        acc.stats.longest_flight = acc.stats.longest_flight.max(t - t0);
                    } else if acc.first_landing.is_none() {
                        acc.first_landing = Some(t);
                        acc.flight_time += t;
                    }
                }
                EventKind::Slip => {}
            }
            acc.events.push(Event {
                t,
                kind,
                mode: new.susp.public(),
            });
        }
    }
}
