//! Propagation over one half knot interval with its events: slip reversals, stick entries and
//! exits located on the closed form, the Zeno guard, the force statistics' accumulators.

use super::linalg::{Mat2, hermite_min, mat_mul, mat_vec, transition};
use super::{
    Acc, ExactError, ExactQuarterCar, HalfRoad, M, MAX_EVENTS_PER_HALF_STEP, Rel, SlipMode,
};
use crate::newton::safeguarded_newton;

impl ExactQuarterCar {
    /// Propagates `rel` over `[0, tau_end]` of one half step in the sub-intervals of
    /// [`Self::subintervals`] (`hint`: `e^{A_k tau_end}` of both slip modes, used when there is
    /// one sub-interval), and returns the number of mode switches on the way.
    #[inline]
    pub(super) fn advance_half<const JAC: bool, const FORCE: bool>(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        tau_end: f64,
        acc: &mut Acc,
        hint: Option<&[Mat2; 2]>,
    ) -> Result<usize, ExactError> {
        if self.sub == 1 {
            return self.advance::<JAC, FORCE>(rel, hr, 0.0, tau_end, acc, hint);
        }
        let mut events = 0;
        for j in 0..self.sub {
            let a = j as f64 * self.sub_len;
            if a >= tau_end {
                break;
            }
            let whole = j + 1 < self.sub && (j + 1) as f64 * self.sub_len <= tau_end;
            let (b, sub_hint) = if whole {
                ((j + 1) as f64 * self.sub_len, Some(&self.phi_sub))
            } else if j + 1 == self.sub && tau_end == self.half {
                (self.half, None)
            } else {
                (tau_end.min((j + 1) as f64 * self.sub_len), None)
            };
            events += self.advance::<JAC, FORCE>(rel, hr, a, b, acc, sub_hint)?;
        }
        Ok(events)
    }

    /// One slip sub-step of mode `md` from `rel` at `tau` to `tau_b` by `phi = e^{A (tau_b − tau)}`
    /// (closed form, see the module docs): the particular solution `e₀ + e₁τ`, the homogeneous
    /// part `ξ` at both ends and the end state.
    #[inline(always)]
    pub(super) fn slip_step(
        &self,
        md: &SlipMode,
        rel: &Rel,
        hr: &HalfRoad,
        tau: f64,
        tau_b: f64,
        phi: &Mat2,
    ) -> SlipStep {
        let (e0, e1) = self.particular(md, hr);
        Self::slip_step_with(e0, e1, rel, tau, tau_b, phi)
    }

    /// The particular solution `x_p = e₀ + e₁τ` of slip mode `md` on the half step `hr`:
    /// `(e₀ [m], e₁ [m/s])`, exact since the forcing `−ü − sR/m` is linear in τ.
    #[inline(always)]
    pub(super) fn particular(&self, md: &SlipMode, hr: &HalfRoad) -> (f64, f64) {
        let e1 = -6.0 * hr.p3 * self.inv_b;
        let e0 = (-2.0 * hr.p2 - md.friction_accel - md.a * e1) * self.inv_b;
        (e0, e1)
    }

    /// [`Self::slip_step`] with the particular solution's `e₀`, `e₁` given (as it computes
    /// them, e.g. from a [`super::road_table::RoadTable`]).
    #[inline(always)]
    pub(super) fn slip_step_with(
        e0: f64,
        e1: f64,
        rel: &Rel,
        tau: f64,
        tau_b: f64,
        phi: &Mat2,
    ) -> SlipStep {
        let xi = [rel.x - e0 - e1 * tau, rel.w - e1];
        let xi1 = mat_vec(phi, xi);
        SlipStep {
            e0,
            e1,
            xi,
            xi1,
            x1: xi1[0] + e0 + e1 * tau_b,
            w1: xi1[1] + e1,
            tau_b,
        }
    }

    /// The event screen of a slip sub-step started at relative velocity `w_start`, on a half
    /// step whose road starts at `u̇ = ud0` [m/s]: the rounding bound of `w` and the rates `s·ẇ`
    /// at both ends (an interior minimum of `s·w` lies between a negative and a positive one).
    #[inline(always)]
    fn slip_screen(&self, md: &SlipMode, st: &SlipStep, ud0: f64, w_start: f64) -> (f64, f64, f64) {
        let s = md.sign;
        let noise = 1e-13 * (st.xi1[1].abs() + st.e1.abs() + ud0.abs() + w_start.abs());
        let gda = s * (-self.b * st.xi[0] - md.a * st.xi[1]);
        let gdb = s * (-self.b * st.xi1[0] - md.a * st.xi1[1]);
        (noise, gda, gdb)
    }

    /// Ends a slip sub-step of mode `k` and length `dt` (to `st.tau_b`) without a switch: the
    /// end state, with `FORCE` the counters and (where kept) the force integrals, the road's
    /// `ü` at `τ` given by `uddot_at` (called only then), with `JAC` the transition `phi` and
    /// the rounding bound.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn finish_slip<const JAC: bool, const FORCE: bool>(
        &self,
        k: usize,
        rel: &mut Rel,
        st: &SlipStep,
        dt: f64,
        phi: &Mat2,
        uddot_at: impl FnOnce(f64) -> f64,
        acc: &mut Acc,
    ) {
        let tau_b = st.tau_b;
        rel.x = st.x1;
        rel.w = st.w1;
        if FORCE {
            if self.force_statistics {
                let (fb, fdb) = self.slip_force(k, st.x1, st.w1, uddot_at(tau_b));
                self.accumulate(acc, dt, fb, fdb);
            } else {
                // (all `accumulate` does without the statistics)
                acc.stats.substeps += 1;
            }
        }
        if JAC {
            acc.jac = mat_mul(phi, &acc.jac);
            Self::round_off(acc, st.xi1, st.e0, st.e1, tau_b);
        }
    }

    /// The common half step in one piece: slip over the whole half step (`sub = 1`) with no
    /// event on the way, from the road's terms `pre` of the half step (`[e₁, e₀ of slip mode
    /// 0, e₀ of slip mode 1, u̇ at its start]`, see [`super::road_table::KnotTerms`];
    /// `half_road`: the half step's road, made only for the force statistics). Returns false,
    /// leaving `rel` and `acc` untouched, where [`Self::advance`] would take any other branch
    /// (stick, a sign change of `w` at either end, or an interior extremum of `s·w` that needs
    /// its search); otherwise it does exactly what `advance` does on its switch-free branch (the
    /// same arithmetic in the same order, so the same bits) without its loop and event
    /// bookkeeping.
    #[inline(always)]
    pub(super) fn clean_slip_pre<const JAC: bool, const FORCE: bool>(
        &self,
        rel: &mut Rel,
        pre: &[f64; 4],
        half_road: impl FnOnce() -> HalfRoad,
        acc: &mut Acc,
    ) -> bool {
        let M::Slip(k) = rel.mode else {
            return false;
        };
        if self.sub != 1 {
            return false;
        }
        let md = &self.slip[k];
        let [e1, e0_pos, e0_neg, ud0] = *pre;
        let e0 = if k == 0 { e0_pos } else { e0_neg };
        let st = Self::slip_step_with(e0, e1, rel, 0.0, self.half, &md.phi);
        if !self.smooth {
            let (noise, gda, gdb) = self.slip_screen(md, &st, ud0, rel.w);
            let s = md.sign;
            if s * rel.w < -noise || s * st.w1 < -noise || (gda < 0.0 && gdb > 0.0) {
                return false;
            }
        }
        let uddot_at = |t: f64| {
            let hr = half_road();
            2.0 * hr.p2 + 6.0 * hr.p3 * t
        };
        self.finish_slip::<JAC, FORCE>(k, rel, &st, self.half, &md.phi, uddot_at, acc);
        true
    }

    /// Propagates `rel` over `[tau_a, tau_b]` of one half step, handling events, and returns
    /// the number of mode switches.
    /// `JAC`: accumulate the Jacobian in `acc`; `FORCE`: the force statistics and counters.
    #[inline]
    pub(super) fn advance<const JAC: bool, const FORCE: bool>(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        tau_a: f64,
        tau_b: f64,
        acc: &mut Acc,
        hint: Option<&[Mat2; 2]>,
    ) -> Result<usize, ExactError> {
        let h = self.half;
        let mut tau = tau_a;
        let mut events = 0usize;
        let mut from_zero = false;
        loop {
            if tau >= tau_b {
                return Ok(events);
            }
            match rel.mode {
                M::Slip(k) => {
                    let md = &self.slip[k];
                    let dt = tau_b - tau;
                    let full = tau == 0.0 && tau_b == h;
                    // `hint`: e^{A_k (tau_b − tau_a)} of both slip modes, precomputed by the caller.
                    let phi = match (full, hint) {
                        (true, _) => md.phi,
                        (false, Some(h)) if tau == tau_a => h[k],
                        _ => transition(md.a, self.b, dt),
                    };
                    let st = self.slip_step(md, rel, hr, tau, tau_b, &phi);
                    let SlipStep { e0, e1, xi, w1, .. } = st;
                    if !self.smooth {
                        let s = md.sign;
                        let (noise, gda, gdb) = self.slip_screen(md, &st, hr.ud0, rel.w);
                        let ga = s * rel.w;
                        if ga < -noise && !from_zero {
                            // w has the other sign already (a knot of a non-C¹ road): the
                            // other slip mode holds from here.
                            self.enter_mode::<FORCE>(
                                rel,
                                M::Slip(1 - k),
                                &mut events,
                                hr,
                                tau,
                                acc,
                            )?;
                            from_zero = true;
                            continue;
                        }
                        let gb = s * w1;
                        let mut bracket = None;
                        if gb < -noise {
                            bracket = Some(tau_b);
                        } else if gda < 0.0 && gdb > 0.0 {
                            // Interior minimum of s·w: locate it on the closed form.
                            // (−s·ẇ goes from + to −, the sign convention of `root_slip`.)
                            let tm = self.root_slip(md, xi, tau, tau_b, hr, |p: [f64; 2]| {
                                let wd = -self.b * p[0] - md.a * p[1];
                                let wdd = -self.b * p[1] - md.a * wd;
                                (-s * wd, -s * wdd)
                            });
                            let pm = mat_vec(&transition(md.a, self.b, tm - tau), xi);
                            if s * (pm[1] + e1) < -noise {
                                bracket = Some(tm);
                            }
                        }
                        if let Some(hi) = bracket {
                            let tr = self.root_slip(md, xi, tau, hi, hr, |p: [f64; 2]| {
                                let wd = -self.b * p[0] - md.a * p[1];
                                (s * (p[1] + e1), s * wd)
                            });
                            let pr = mat_vec(&transition(md.a, self.b, tr - tau), xi);
                            let xr = pr[0] + e0 + e1 * tr;
                            let wr = pr[1] + e1;
                            let dt_r = tr - tau;
                            rel.x = xr;
                            rel.w = wr;
                            if FORCE {
                                let uddot = 2.0 * hr.p2 + 6.0 * hr.p3 * tr;
                                let (fb, fdb) = self.slip_force(k, xr, wr, uddot);
                                self.accumulate(acc, dt_r, fb, fdb);
                            }
                            if JAC {
                                acc.jac = mat_mul(&transition(md.a, self.b, dt_r), &acc.jac);
                                Self::round_off(acc, pr, e0, e1, tr);
                            }
                            tau = tr;
                            events += 1;
                            self.check_zeno(events, hr, tau)?;
                            self.switch_at_zero_crossing::<JAC, FORCE>(rel, hr, tau, acc, k);
                            from_zero = true;
                            continue;
                        }
                    }
                    let uddot_at = |t: f64| 2.0 * hr.p2 + 6.0 * hr.p3 * t;
                    self.finish_slip::<JAC, FORCE>(k, rel, &st, dt, &phi, uddot_at, acc);
                    return Ok(events);
                }
                M::Stick => {
                    let f0 = -2.0 * self.mass * hr.p2 - self.stiffness * rel.x;
                    let f1 = -6.0 * self.mass * hr.p3;
                    let fa = f0 + f1 * tau;
                    let r = self.friction;
                    if fa.abs() > r {
                        // The friction cannot hold (a jump of ü at a knot of a non-C² road).
                        self.enter_mode::<FORCE>(
                            rel,
                            if fa > 0.0 { M::Slip(0) } else { M::Slip(1) },
                            &mut events,
                            hr,
                            tau,
                            acc,
                        )?;
                        from_zero = true;
                        continue;
                    }
                    let te = if f1 > 0.0 {
                        tau + (r - fa) / f1
                    } else if f1 < 0.0 {
                        tau + (-r - fa) / f1
                    } else {
                        f64::INFINITY
                    };
                    let end = te.min(tau_b);
                    rel.w = 0.0;
                    if FORCE {
                        let (fb, fdb) = (-self.mass * (2.0 * hr.p2 + 6.0 * hr.p3 * end), f1);
                        self.accumulate(acc, end - tau, fb, fdb);
                    }
                    tau = end;
                    if te < tau_b {
                        self.enter_mode::<FORCE>(
                            rel,
                            if f1 > 0.0 { M::Slip(0) } else { M::Slip(1) },
                            &mut events,
                            hr,
                            tau,
                            acc,
                        )?;
                        from_zero = true;
                        continue;
                    }
                    return Ok(events);
                }
            }
        }
    }

    /// A mode switch at `tau` without a jump of the state: counts the event (Zeno guard), sets
    /// the new mode and, with `FORCE`, records the force's jump in the statistics.
    #[inline(always)]
    pub(super) fn enter_mode<const FORCE: bool>(
        &self,
        rel: &mut Rel,
        mode: M,
        events: &mut usize,
        hr: &HalfRoad,
        tau: f64,
        acc: &mut Acc,
    ) -> Result<(), ExactError> {
        *events += 1;
        self.check_zeno(*events, hr, tau)?;
        rel.mode = mode;
        if FORCE {
            acc.stats.events += 1;
            let (f, fd) = self.force(rel, hr.p2, hr.p3, tau);
            self.jump(acc, f, fd);
        }
        Ok(())
    }

    #[inline(always)]
    pub(super) fn check_zeno(
        &self,
        events: usize,
        hr: &HalfRoad,
        tau: f64,
    ) -> Result<(), ExactError> {
        if events > MAX_EVENTS_PER_HALF_STEP {
            return Err(ExactError::Zeno {
                x: hr.x0 + self.speed * tau,
                time: hr.t0 + tau,
                events,
            });
        }
        Ok(())
    }

    /// At a zero of w in slip mode `k`: the model picks stick or the slip direction; updates
    /// counters, the force accumulators and the Jacobian (saltation).
    #[inline(never)]
    pub(super) fn switch_at_zero_crossing<const JAC: bool, const FORCE: bool>(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        tau: f64,
        acc: &mut Acc,
        k: usize,
    ) {
        let uddot = 2.0 * hr.p2 + 6.0 * hr.p3 * tau;
        let f = self.stick_force_needed(rel.x, uddot);
        let new = if f.abs() <= self.friction {
            M::Stick
        } else if f > 0.0 {
            M::Slip(0)
        } else {
            M::Slip(1)
        };
        if FORCE {
            acc.stats.events += 1;
            if new == M::Stick {
                acc.stats.sticks += 1;
            }
        }
        if JAC {
            let (f_old, _) = self.slip_force(k, rel.x, rel.w, uddot);
            match new {
                M::Stick => {
                    acc.jac[1] = [0.0, 0.0];
                }
                M::Slip(j) => {
                    let (f_new, _) = self.slip_force(j, rel.x, rel.w, uddot);
                    let wd_old = -f_old / self.mass - uddot;
                    let wd_new = -f_new / self.mass - uddot;
                    if wd_old != 0.0 && wd_new.is_finite() {
                        let ratio = wd_new / wd_old;
                        acc.jac[1][0] *= ratio;
                        acc.jac[1][1] *= ratio;
                    }
                }
            }
        }
        rel.mode = new;
        if new == M::Stick {
            rel.w = 0.0;
        }
        if FORCE {
            let (fnew, fdnew) = self.force(rel, hr.p2, hr.p3, tau);
            self.jump(acc, fnew, fdnew);
        }
    }

    /// Adds the rounding bound of one slip sub-step ending at `tau` to the lap's noise sums:
    /// `x = ξ₀ + e₀ + e₁τ` and `w = ξ₁ + e₁` are sums of terms that can be far larger than
    /// their result (on a road rough at the sample scale `|e₁| = 6|p₃| m/c` reaches 1e4 while
    /// `w` is 0.1), so each carries about `ε` × the sum of the moduli of its terms; the bounds
    /// of successive sub-steps add like a random walk (root-sum-square).
    #[inline(always)]
    pub(super) fn round_off(acc: &mut Acc, xi: [f64; 2], e0: f64, e1: f64, tau: f64) {
        let ex = f64::EPSILON * (xi[0].abs() + e0.abs() + (e1 * tau).abs());
        let ew = f64::EPSILON * (xi[1].abs() + e1.abs());
        acc.noise_x2 += ex * ex;
        acc.noise_w2 += ew * ew;
    }

    /// Accumulates ∫F² dt over a sub-step of length `dt` ending with force `fb`, rate `fdb`
    /// (the start values are in `acc`), and the minimum.
    #[inline(always)]
    pub(super) fn accumulate(&self, acc: &mut Acc, dt: f64, fb: f64, fdb: f64) {
        acc.stats.substeps += 1;
        if !self.force_statistics {
            return;
        }
        let (fa, fda) = (acc.f, acc.fd);
        acc.f2 += 0.5 * dt * (fa * fa + fb * fb) + dt * dt * (1.0 / 6.0) * (fa * fda - fb * fdb);
        acc.fmin = acc.fmin.min(fb);
        if fda < 0.0 && fdb > 0.0 {
            acc.fmin = acc.fmin.min(hermite_min(fa, fda, fb, fdb, dt));
        }
        acc.f = fb;
        acc.fd = fdb;
    }

    /// The force jumps at an event (one-sided values after it).
    #[inline(always)]
    pub(super) fn jump(&self, acc: &mut Acc, f: f64, fd: f64) {
        if !self.force_statistics {
            return;
        }
        acc.f = f;
        acc.fd = fd;
        acc.fmin = acc.fmin.min(f);
    }

    /// Root in `(lo, hi]` of `g(τ)` given by `eval(ξ(τ)) = (g, g')` with `ξ(τ) = e^{A(τ−lo)} ξ_lo`,
    /// where `g(lo) ≥ 0` is taken as positive and `g(hi) < 0`: safeguarded Newton with bisection.
    pub(super) fn root_slip<G: Fn([f64; 2]) -> (f64, f64)>(
        &self,
        md: &SlipMode,
        xi_lo: [f64; 2],
        lo0: f64,
        hi0: f64,
        hr: &HalfRoad,
        eval: G,
    ) -> f64 {
        let tol = 1e-13 * (hr.t0 + self.half);
        safeguarded_newton(lo0, hi0, tol, |t| {
            eval(mat_vec(&transition(md.a, self.b, t - lo0), xi_lo))
        })
    }
}

/// One slip sub-step in closed form ([`ExactQuarterCar::slip_step`]).
#[derive(Debug, Clone, Copy)]
pub(super) struct SlipStep {
    /// The particular solution `x_p = e₀ + e₁τ` [m, m/s].
    pub(super) e0: f64,
    pub(super) e1: f64,
    /// `ξ = (x − x_p, w − ẋ_p)` at the start and at the end.
    pub(super) xi: [f64; 2],
    pub(super) xi1: [f64; 2],
    /// The end state `(x, w)` and the end time τ_b [s] into the half step.
    pub(super) x1: f64,
    pub(super) w1: f64,
    pub(super) tau_b: f64,
}
