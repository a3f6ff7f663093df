//! One lap: reconciling the start state with the road, the forces, and the knot-by-knot drive
//! with loads, statistics, probes and the lap map's Jacobian.

use super::linalg::{IDENTITY, Mat2, ProbeHints, transition};
use super::road_table::RoadTable;
use super::{
    Acc, ExactError, ExactQuarterCar, HalfRoad, Lap, LapStats, M, Mode, Rel, RoadView, State,
    TracePoint,
};

impl ExactQuarterCar {
    /// The needed friction force in stick at relative displacement x, road acceleration ü.
    #[inline(always)]
    pub(super) fn stick_force_needed(&self, x: f64, uddot: f64) -> f64 {
        -self.mass * uddot - self.stiffness * x
    }

    /// Reconciles a start state with the road at knot 0.
    pub(super) fn reconcile(&self, road: RoadView<'_>, start: State) -> Result<Rel, ExactError> {
        if !(start.y.is_finite() && start.ydot.is_finite()) {
            return Err(ExactError::InvalidState {
                y: start.y,
                ydot: start.ydot,
            });
        }
        let c0 = road.coefficients()[0];
        let v = self.speed;
        let x = start.y - c0[0];
        let w = start.ydot - v * c0[1];
        let mode = match start.mode {
            Mode::Stick => {
                let f = self.stick_force_needed(x, 2.0 * v * v * c0[2]);
                if f.abs() <= self.friction {
                    return Ok(Rel {
                        x,
                        w: 0.0,
                        mode: M::Stick,
                    });
                }
                return Ok(Rel {
                    x,
                    w: 0.0,
                    mode: if f > 0.0 { M::Slip(0) } else { M::Slip(1) },
                });
            }
            Mode::SlipPositive | Mode::SlipNegative if w > 0.0 => M::Slip(0),
            Mode::SlipPositive | Mode::SlipNegative if w < 0.0 => M::Slip(1),
            Mode::SlipPositive => M::Slip(0),
            Mode::SlipNegative => M::Slip(1),
        };
        let mut rel = Rel { x, w, mode };
        if w == 0.0 && !self.smooth {
            // Exactly at w = 0: let the model decide (stick if the friction can hold it).
            let f = self.stick_force_needed(x, 2.0 * v * v * c0[2]);
            rel.mode = if f.abs() <= self.friction {
                M::Stick
            } else if f > 0.0 {
                M::Slip(0)
            } else {
                M::Slip(1)
            };
        }
        Ok(rel)
    }

    /// Force F and its rate Ḟ in slip mode `k` at relative state (x, w), road accel ü.
    #[inline(always)]
    pub(super) fn slip_force(&self, k: usize, x: f64, w: f64, uddot: f64) -> (f64, f64) {
        let md = &self.slip[k];
        let f = self.stiffness * x + md.damping * w + md.friction;
        let wdot = -f * self.inv_mass - uddot;
        (f, self.stiffness * w + md.damping * wdot)
    }

    /// Force and rate at a relative state in any mode.
    #[inline(always)]
    pub(super) fn force(&self, rel: &Rel, p2: f64, p3: f64, tau: f64) -> (f64, f64) {
        let uddot = 2.0 * p2 + 6.0 * p3 * tau;
        match rel.mode {
            M::Slip(k) => self.slip_force(k, rel.x, rel.w, uddot),
            M::Stick => (-self.mass * uddot, -6.0 * self.mass * p3),
        }
    }

    /// The state at `tau` into a half step from `rel` in slip mode `k` without a switch on the
    /// way, given `phi = e^{A_k tau}` and the half step's road terms `pre` (see
    /// [`Self::clean_slip_pre`]): the closed form of [`Self::advance`] (its
    /// [`Self::slip_step`], so the same bits as its switch-free step).
    #[inline(always)]
    fn slip_closed_form(rel: &Rel, k: usize, pre: &[f64; 4], phi: &Mat2, tau: f64) -> Rel {
        let e0 = if k == 0 { pre[1] } else { pre[2] };
        let st = Self::slip_step_with(e0, pre[0], rel, 0.0, tau, phi);
        Rel {
            x: st.x1,
            w: st.w1,
            mode: rel.mode,
        }
    }

    /// Drives one lap from `start`, writing the motion at each probe `(half step, time into it,
    /// index)` (sorted along the lap, see [`Self::probes`]) to `trace[index]`.
    ///
    /// `FULL`: also compute the loads, the force statistics and the counters; without it
    /// (a lap of the steady iteration that is not returned) [`Lap::loads`] is empty, the force
    /// statistics are NaN and the counters zero, while the end state, the Jacobian and the
    /// scales (all the iteration needs) are the same.
    pub(super) fn drive<const FULL: bool>(
        &self,
        road: RoadView<'_>,
        start: State,
        trace: &mut [TracePoint],
        probes: &[(usize, f64, usize)],
    ) -> Result<Lap, ExactError> {
        let mut lap = Lap::blank();
        let mut table = RoadTable::default();
        table.fill(self, road);
        self.drive_into::<FULL, false>((road, &table), start, trace, probes, &mut lap)?;
        Ok(lap)
    }

    /// [`Self::drive`] into `lap`, reusing its loads' storage (no allocation once it holds N);
    /// every field is overwritten (on error `lap` holds no meaningful lap). `ONLY_YDOT`: the
    /// trace points get their `ẏ`, position, time and mode only (`y` and `force` NaN; see
    /// [`Self::probe`]). `table`: the road's terms of `road` for this car
    /// ([`RoadTable::fill`]).
    pub(super) fn drive_into<const FULL: bool, const ONLY_YDOT: bool>(
        &self,
        (road, table): (RoadView<'_>, &RoadTable),
        start: State,
        trace: &mut [TracePoint],
        probes: &[(usize, f64, usize)],
        lap: &mut Lap,
    ) -> Result<(), ExactError> {
        self.check_spacing(road)?;
        debug_assert_eq!(table.knots.len(), road.len());
        let coeffs = road.coefficients();
        let n = coeffs.len();
        let v = self.speed;
        let (v2, v3) = (v * v, v * v * v);
        let dx = self.spacing;
        let h = self.half;
        let mut rel = self.reconcile(road, start)?;
        let c0 = coeffs[0];
        let start_state = State {
            y: rel.x + c0[0],
            ydot: rel.w + v * c0[1],
            mode: rel.mode.public(),
        };
        let (f, fd) = self.force(&rel, v2 * c0[2], v3 * c0[3], 0.0);
        let mut acc = Acc::start(f, fd, f);
        // ẏ at the midpoints (only for the loads of a `FULL` lap) and its maximum modulus.
        let mids = &mut lap.loads;
        mids.clear();
        if FULL {
            mids.resize(n, 0.0);
        }
        let mut scales = Scales {
            u: table.scale_u,
            ..Scales::default()
        };
        let mut probe_idx = 0usize;
        // Probes at the same offset into their half step share one transition matrix per slip
        // mode (a window of fixed length on a uniform grid has a few dozen offsets, bit for
        // bit): each made on first use (in a fixed table: no allocation per lap).
        let mut hints = ProbeHints::new();
        for (i, (c, terms)) in coeffs.iter().zip(&table.knots).enumerate() {
            if i > 0 {
                // Carry the relative state across the knot (exact for a C¹ road; otherwise the
                // absolute state is what is continuous).
                rel.x += terms.carry_x;
                if rel.mode != M::Stick {
                    rel.w += terms.carry_w;
                }
            }
            let t_knot = i as f64 * 2.0 * h;
            let x_knot = i as f64 * dx;
            for half in 0..2 {
                let s0 = 0.5 * dx * half as f64;
                let (t0, x0) = (t_knot + h * half as f64, x_knot + s0);
                let half_road = || self.half_road(c, s0, t0, x0);
                let hs = 2 * i + half;
                let start_rel = rel;
                let pre = &terms.halves[half];
                let events =
                    if self.clean_slip_pre::<true, FULL>(&mut rel, pre, half_road, &mut acc) {
                        0
                    } else {
                        self.advance_half_on_copies::<FULL>(&mut rel, &half_road(), &mut acc)?
                    };
                if probe_idx < probes.len() && probes[probe_idx].0 == hs {
                    // Without a switch on the whole half step (one sub-interval), the motion up to
                    // a probe is the closed form of the start's mode: evaluated directly, without
                    // the probe's own event search. (That search could only disagree where `w`
                    // grazes zero within its rounding noise, whose bound differs between the two
                    // intervals; the closed form follows the half step's own decision there.)
                    let clean = events == 0 && self.sub == 1;
                    while probe_idx < probes.len() && probes[probe_idx].0 == hs {
                        let (_, tau, k) = probes[probe_idx];
                        let hint = hints.get(tau, |k| transition(self.slip[k].a, self.b, tau));
                        let at = ProbeAt {
                            c,
                            s0,
                            tau,
                            pre,
                            origin: (t0, x0),
                        };
                        trace[k] =
                            self.probe::<ONLY_YDOT>(&start_rel, half_road, at, clean, hint)?;
                        probe_idx += 1;
                    }
                }
                if half == 0 {
                    let v_mid = terms.ud_mid + rel.w;
                    if FULL {
                        mids[i] = v_mid;
                    }
                    scales.v_mid = scales.v_mid.max(v_mid.abs());
                    scales.x_mid = scales.x_mid.max(rel.x.abs());
                }
            }
        }
        let (u_end, ud_end) = table.end;
        let end_state = State {
            y: u_end + rel.x,
            ydot: ud_end + rel.w,
            mode: rel.mode.public(),
        };
        let cell_time = dx / v;
        let duration = n as f64 * cell_time;
        if FULL {
            cell_means_in_place(mids, -self.mass / cell_time);
        }
        let (force_mean, force_std, force_min) = if FULL && self.force_statistics {
            let force_mean = -self.mass * (end_state.ydot - start_state.ydot) / duration;
            let var = (acc.f2 / duration - force_mean * force_mean).max(0.0);
            (force_mean, var.sqrt(), acc.fmin)
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        };
        acc.stats.subintervals = self.sub;
        let loads = std::mem::take(&mut lap.loads);
        *lap = Lap {
            loads,
            start_state,
            end_state,
            stats: acc.stats,
            force_mean,
            force_std,
            force_min,
            duration,
            jacobian: acc.jac,
            scale_y: scales.x_mid + scales.u,
            scale_ydot: scales.v_mid,
            round_off_floor: Self::relative(acc.noise_x2.sqrt(), scales.x_mid + scales.u)
                .max(Self::relative(acc.noise_w2.sqrt(), scales.v_mid)),
        };
        Ok(())
    }

    /// [`Self::advance_half`] over a whole half step with the Jacobian, run on copies of
    /// `rel` and `acc` that are written back: the lap's own state and accumulators are then
    /// never borrowed by a call that is not inlined, so they stay in registers on the common
    /// half step (the same values, bit for bit).
    #[inline(always)]
    fn advance_half_on_copies<const FULL: bool>(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        acc: &mut Acc,
    ) -> Result<usize, ExactError> {
        let (mut r, mut a) = (*rel, *acc);
        let events = self.advance_half::<true, FULL>(&mut r, hr, self.half, &mut a, None)?;
        (*rel, *acc) = (r, a);
        Ok(events)
    }

    /// Errors where `road`'s knot spacing is not this propagator's (to 1e-12 relative).
    pub(super) fn check_spacing(&self, road: RoadView<'_>) -> Result<(), ExactError> {
        let rel_tol = 1e-12;
        if ((road.spacing() - self.spacing) / self.spacing).abs() > rel_tol {
            return Err(ExactError::SpacingMismatch {
                expected: self.spacing,
                road: road.spacing(),
            });
        }
        Ok(())
    }

    /// The half step of knot interval `c` (the road's cubic coefficients in the interval's
    /// local coordinate [m]) that starts `s0` [m] into it, at lap time `t0` [s] and position
    /// `x0` [m].
    #[inline(always)]
    pub(super) fn half_road(&self, c: &[f64; 4], s0: f64, t0: f64, x0: f64) -> HalfRoad {
        let v = self.speed;
        let (v2, v3) = (v * v, v * v * v);
        HalfRoad {
            p2: v2 * (c[2] + 3.0 * c[3] * s0),
            p3: v3 * c[3],
            ud0: v * (c[1] + s0 * (2.0 * c[2] + 3.0 * c[3] * s0)),
            t0,
            x0,
        }
    }

    /// The motion at a probe `at` of the half step `hr` started from `start`: the closed form
    /// of the start's mode where the half step has no switch (`clean`, with the transition
    /// matrices `hint` of the probe's offset), else the half step driven again up to the probe.
    /// `ONLY_YDOT`: `y` and `force` are left NaN (not computed; `ẏ`, the position, the time and
    /// the mode are the same bits).
    #[inline(always)]
    fn probe<const ONLY_YDOT: bool>(
        &self,
        start: &Rel,
        half_road: impl Fn() -> HalfRoad,
        at: ProbeAt<'_>,
        clean: bool,
        hint: Option<&[Mat2; 2]>,
    ) -> Result<TracePoint, ExactError> {
        let ProbeAt {
            c,
            s0,
            tau,
            pre,
            origin: (t0, x0),
        } = at;
        let v = self.speed;
        let r = match (clean, start.mode, hint) {
            (true, M::Slip(m), Some(phi)) => Self::slip_closed_form(start, m, pre, &phi[m], tau),
            (true, M::Stick, _) => Rel { w: 0.0, ..*start },
            _ => {
                let hr = &half_road();
                let mut r = *start;
                let (f, fd) = self.force(&r, hr.p2, hr.p3, 0.0);
                let mut scratch = Acc::start(f, fd, 0.0);
                self.advance_half::<false, false>(&mut r, hr, tau, &mut scratch, hint)?;
                r
            }
        };
        let sl = s0 + v * tau;
        let ud = v * (c[1] + sl * (2.0 * c[2] + 3.0 * c[3] * sl));
        let (y, force) = if ONLY_YDOT {
            (f64::NAN, f64::NAN)
        } else {
            let u =
                c[0] + (s0 + v * tau) * (c[1] + (s0 + v * tau) * (c[2] + (s0 + v * tau) * c[3]));
            let hr = half_road();
            (u + r.x, self.force(&r, hr.p2, hr.p3, tau).0)
        };
        Ok(TracePoint {
            x: x0 + v * tau,
            t: t0 + tau,
            y,
            ydot: ud + if r.mode == M::Stick { 0.0 } else { r.w },
            force,
            mode: r.mode.public(),
        })
    }
}

/// Where a probe lies: in knot interval `c` (see [`ExactQuarterCar::half_road`]), its half
/// step starting `s0` [m] into it, `tau` [s] into that half step.
#[derive(Debug, Clone, Copy)]
struct ProbeAt<'c> {
    c: &'c [f64; 4],
    s0: f64,
    tau: f64,
    /// The half step's road terms (see [`ExactQuarterCar::clean_slip_pre`]).
    pre: &'c [f64; 4],
    /// Lap time [s] and position [m] of the half step's start.
    origin: (f64, f64),
}

/// The largest moduli over a lap [m, m/s]: of `x` and of `ẏ` at the cells' midpoints, and of
/// the road's knot heights `u` (the lap's scales).
#[derive(Debug, Clone, Copy, Default)]
struct Scales {
    x_mid: f64,
    v_mid: f64,
    u: f64,
}

impl Acc {
    /// The accumulators at a lap's (or a probe's) start: force `f` [N] and rate `fd` [N/s],
    /// the running minimum `fmin` [N], no counters, the identity Jacobian, no noise.
    #[inline(always)]
    fn start(f: f64, fd: f64, fmin: f64) -> Self {
        Acc {
            stats: LapStats::default(),
            f2: 0.0,
            fmin,
            f,
            fd,
            jac: IDENTITY,
            noise_x2: 0.0,
            noise_w2: 0.0,
        }
    }
}

/// The cells' mean forces [N] in place from `ẏ` at the cells' midpoints `mids` [m/s]:
/// `F̄_i = k (ẏ_{i+½} − ẏ_{i−½})` with `k = −m / (Δx/v)` (backwards, so ẏ_{i−½} is still there);
/// the cell of sample 0 takes the last midpoint as its left boundary.
pub(super) fn cell_means_in_place(mids: &mut [f64], k: f64) {
    let n = mids.len();
    let last = mids[n - 1];
    for i in (1..n).rev() {
        mids[i] = k * (mids[i] - mids[i - 1]);
    }
    mids[0] = k * (mids[0] - last);
}
