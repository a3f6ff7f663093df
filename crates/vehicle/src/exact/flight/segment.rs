//! One piece of a half knot interval under unilateral contact: the closed forms of slip, stick
//! and flight, their switching functions, the events and the Jacobian's transitions and
//! saltations.

use super::super::linalg::{Mat2, ProbeHints, mat_mul, mat_vec, transition};
use super::super::{ExactError, HalfRoad, MAX_EVENTS_PER_HALF_STEP, Mode};
use super::roots::{Jet, first_falling, sign_changes};
use super::{ContactEvent, ContactEventKind, ExactFlightQuarterCar};

/// The phase of the car: the suspension slipping (index 0: `w > 0`, 1: `w < 0`), sticking, or
/// the road end in flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Phase {
    Slip(usize),
    Stick,
    Flight,
}

/// The relative state within a lap: `x = y − u` [m], `w = ẏ − u̇` [m/s], the phase, the
/// suspension's mode for the record, and whether a flight has gone below its landing surface
/// yet (`armed`; false right after a lift-off, where `N_g` starts at zero).
#[derive(Debug, Clone, Copy)]
pub(super) struct Rel {
    pub x: f64,
    pub w: f64,
    pub phase: Phase,
    pub mode: Mode,
    pub armed: bool,
}

/// What a piece reports to the lap: the Jacobian so far, contact events, switch counts.
pub(super) struct Acc {
    pub jac: Mat2,
    pub events: usize,
    pub substeps: usize,
    pub contact: Vec<ContactEvent>,
    pub noise_x2: f64,
    pub noise_w2: f64,
    /// The slip modes' transition matrices over the segment lengths met so far (the same few
    /// lengths recur at every knot: to a probe, from a probe to the half step's end, the whole
    /// half step), each made once per lap by the same function (the same bits).
    pub transitions: ProbeHints,
}

impl Acc {
    /// The accumulators at a lap's (or a probe's) start: the Jacobian `jac` so far, no events,
    /// no pieces, no contact events, no rounding noise, no transition matrices made yet.
    pub(super) fn starting(jac: Mat2) -> Self {
        Acc {
            jac,
            events: 0,
            substeps: 0,
            contact: Vec::new(),
            noise_x2: 0.0,
            noise_w2: 0.0,
            transitions: ProbeHints::new(),
        }
    }
}

/// The first event of a smooth segment.
#[derive(Debug, Clone, Copy)]
enum Event {
    /// `w` reached zero slipping.
    WZero,
    /// The stick releases in the direction of the needed friction.
    Release,
    /// `N` fell through zero.
    LiftOff,
    /// The landing surface, and which function met it: `x_free − x` (`true`) or `N_g`.
    Landing(bool),
}

impl ExactFlightQuarterCar {
    /// The slip mode's particular solution `(e₀, e₁)` on the half step `hr`.
    #[inline(always)]
    pub(super) fn particular(&self, k: usize, hr: &HalfRoad) -> (f64, f64) {
        self.car.particular(&self.car.slip[k], hr)
    }

    /// `transition(a_k, b, tau)` of slip mode `k`, from `cache` where it holds `tau` (or can
    /// take it), else made directly: the same bits either way.
    #[inline]
    pub(super) fn transition_over(&self, k: usize, tau: f64, cache: &mut ProbeHints) -> Mat2 {
        let (slip, b) = (&self.car.slip, self.car.b);
        match cache.get(tau, |j| transition(slip[j].a, b, tau)) {
            Some(both) => both[k],
            None => transition(slip[k].a, b, tau),
        }
    }

    /// `(x, w, ẇ, ẅ)` at `t` slipping in mode `k` on the half step `hr` from `start` at `t0`
    /// (`(t0, t)`), the transition over `t − t0` from `cache` ([`Self::transition_over`]).
    pub(super) fn slip_closed_form(
        &self,
        k: usize,
        start: &Rel,
        hr: &HalfRoad,
        (t0, t): (f64, f64),
        cache: &mut ProbeHints,
    ) -> [f64; 4] {
        let (e0, e1) = self.particular(k, hr);
        let xi = [start.x - e0 - e1 * t0, start.w - e1];
        let phi = self.transition_over(k, t - t0, cache);
        self.slip_from(k, &phi, xi, (e0, e1), t)
    }

    /// `(x, w, ẇ, ẅ)` at `t` slipping in mode `k` from `ξ` at `t0`.
    fn slip_at(&self, k: usize, xi: [f64; 2], e: (f64, f64), t0: f64, t: f64) -> [f64; 4] {
        let c = &self.car;
        self.slip_from(k, &transition(c.slip[k].a, c.b, t - t0), xi, e, t)
    }

    /// [`Self::slip_at`] at `t` from the transition matrix `phi` over `t − t0`.
    pub(super) fn slip_from(
        &self,
        k: usize,
        phi: &Mat2,
        xi: [f64; 2],
        (e0, e1): (f64, f64),
        t: f64,
    ) -> [f64; 4] {
        self.slip_of(k, mat_vec(phi, xi), (e0, e1), t)
    }

    /// [`Self::slip_at`] at the segment's start, where `e^{A·0}` is the identity: `ξ` itself
    /// (the same bits as through the identity matrix, but for the sign of a zero).
    pub(super) fn slip_at_start(&self, k: usize, xi: [f64; 2], e: (f64, f64), t: f64) -> [f64; 4] {
        self.slip_of(k, xi, e, t)
    }

    /// `(x, w, ẇ, ẅ)` at `t` in slip mode `k` from the homogeneous part `p = ξ(t)` and the
    /// particular solution `(e₀, e₁)`.
    #[inline(always)]
    fn slip_of(&self, k: usize, p: [f64; 2], (e0, e1): (f64, f64), t: f64) -> [f64; 4] {
        let c = &self.car;
        let a = c.slip[k].a;
        let wd = -c.b * p[0] - a * p[1];
        [p[0] + e0 + e1 * t, p[1] + e1, wd, -c.b * p[1] - a * wd]
    }

    /// `(x, w, ẇ, ẅ)` at `t` in flight from `(x, w)` at `t0`.
    pub(super) fn flight_at(
        &self,
        hr: &HalfRoad,
        (x0, w0): (f64, f64),
        t0: f64,
        t: f64,
    ) -> [f64; 4] {
        let q2 = 0.5 * self.gravity + hr.p2 + 3.0 * hr.p3 * t0;
        let s = t - t0;
        [
            x0 + s * (w0 - s * (q2 + s * hr.p3)),
            w0 - s * (2.0 * q2 + 3.0 * hr.p3 * s),
            -2.0 * q2 - 6.0 * hr.p3 * s,
            -6.0 * hr.p3,
        ]
    }

    /// [`Self::flight_at`] at the segment's start `t0` itself: `(x, w)` and the accelerations
    /// there (the same bits, but for the sign of a zero, without the terms in `t − t0 = 0`).
    #[inline(always)]
    pub(super) fn flight_start(&self, hr: &HalfRoad, (x0, w0): (f64, f64), t0: f64) -> [f64; 4] {
        let q2 = 0.5 * self.gravity + hr.p2 + 3.0 * hr.p3 * t0;
        [x0, w0, -2.0 * q2, -6.0 * hr.p3]
    }

    /// The jet of `N = S − F` of slip mode `k` (or of the glued law at sign `σ` in flight, with
    /// friction `σR`), from `(x, w, ẇ, ẅ)`.
    pub(super) fn normal_jet(&self, damping: f64, friction: f64, s: [f64; 4]) -> Jet {
        let c = self.car.stiffness;
        [
            self.static_load - (c * s[0] + damping * s[1] + friction),
            -c * s[1] - damping * s[2],
            -c * s[2] - damping * s[3],
        ]
    }

    /// The mode a landing (or a slip with `w = 0`) takes at `(x, w)` with road acceleration
    /// `ü`: the sign of `w`, or at `w = 0` stick where the friction holds, else the direction
    /// of the needed friction.
    pub(super) fn ground_phase(&self, x: f64, w: f64, uddot: f64) -> Phase {
        if w > 0.0 {
            return Phase::Slip(0);
        }
        if w < 0.0 {
            return Phase::Slip(1);
        }
        let f = self.car.stick_force_needed(x, uddot);
        if self.car.friction > 0.0 && f.abs() <= self.car.friction {
            Phase::Stick
        } else if f >= 0.0 {
            Phase::Slip(0)
        } else {
            Phase::Slip(1)
        }
    }

    /// Propagates `rel` over `[ta, tb]` of the half step `hr` with every event on the way:
    /// the common piece without an event in closed form ([`Self::clean_piece`]), the others
    /// searched ([`Self::search_piece`]).
    #[inline(always)]
    pub(super) fn advance_piece(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        ta: f64,
        tb: f64,
        acc: &mut Acc,
        events_in_half: &mut usize,
    ) -> Result<(), ExactError> {
        if ta < tb && self.clean_piece(rel, hr, (ta, tb), acc) {
            acc.substeps += 1;
            return Ok(());
        }
        self.search_piece(rel, hr, ta, tb, acc, events_in_half)
    }

    /// [`Self::advance_piece`] by the event searches of each phase's segment, in turn to `tb`
    /// (`fresh` within: the segment starts at the instant of an event, so roots within the time
    /// tolerance after it are the event's own, not new ones).
    #[inline(never)]
    fn search_piece(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        ta: f64,
        tb: f64,
        acc: &mut Acc,
        events_in_half: &mut usize,
    ) -> Result<(), ExactError> {
        let tol = 1e-13 * (hr.t0 + self.car.half);
        let mut t = ta;
        let mut fresh = false;
        while t < tb {
            acc.substeps += 1;
            let (te, event) = match rel.phase {
                Phase::Slip(k) => self.slip_segment(rel, k, hr, t, tb, fresh, tol, acc),
                Phase::Stick => self.stick_segment(rel, hr, t, tb, fresh),
                Phase::Flight => self.flight_segment(rel, hr, t, tb, fresh, tol, acc),
            };
            t = te;
            let Some(event) = event else {
                return Ok(());
            };
            *events_in_half += 1;
            acc.events += 1;
            if *events_in_half > MAX_EVENTS_PER_HALF_STEP {
                return Err(ExactError::Zeno {
                    x: hr.x0 + self.car.speed * t,
                    time: hr.t0 + t,
                    events: *events_in_half,
                });
            }
            self.apply(rel, event, hr, t, acc);
            fresh = true;
        }
        Ok(())
    }

    /// Slipping in mode `k` from `t` to the first event or `tb`; moves `rel` and the Jacobian
    /// there and returns the time and the event.
    #[allow(clippy::too_many_arguments)]
    fn slip_segment(
        &self,
        rel: &mut Rel,
        k: usize,
        hr: &HalfRoad,
        t: f64,
        tb: f64,
        fresh: bool,
        tol: f64,
        acc: &mut Acc,
    ) -> (f64, Option<Event>) {
        let md = self.car.slip[k];
        let (e0, e1) = self.particular(k, hr);
        let xi = [rel.x - e0 - e1 * t, rel.w - e1];
        // The root searches evaluate the closed form at the segment's ends again and again:
        // both are computed once (the same values: the closed form is a pure function).
        let phi_tb = self.transition_over(k, tb - t, &mut acc.transitions);
        let (at_t, at_tb) = (
            self.slip_at_start(k, xi, (e0, e1), t),
            self.slip_from(k, &phi_tb, xi, (e0, e1), tb),
        );
        let at = |tau: f64| {
            if tau == t {
                at_t
            } else if tau == tb {
                at_tb
            } else {
                self.slip_at(k, xi, (e0, e1), t, tau)
            }
        };
        let skip = if fresh { t + tol } else { t };
        let normal = |tau: f64| self.normal_jet(md.damping, md.friction, at(tau));
        let mut first: Option<(f64, Event)> = None;
        if !fresh && normal(t)[0] < 0.0 {
            first = Some((t, Event::LiftOff));
        } else if let Some(r) = first_falling(normal, (t, tb), 2, tol, skip) {
            first = Some((r, Event::LiftOff));
        }
        if !self.car.smooth {
            let s = md.sign;
            let sw = |tau: f64| {
                let st = at(tau);
                [s * st[1], s * st[2], s * st[3]]
            };
            let w_event = if !fresh && s * rel.w < 0.0 {
                Some(t)
            } else {
                first_falling(sw, (t, first.map_or(tb, |f| f.0)), 1, tol, skip)
            };
            if let Some(r) = w_event.filter(|r| first.is_none_or(|f| *r < f.0)) {
                first = Some((r, Event::WZero));
            }
        }
        let end = first.map_or(tb, |f| f.0);
        let phi = if end == tb {
            phi_tb
        } else {
            transition(md.a, self.car.b, end - t)
        };
        Self::finish_slip(rel, acc, &phi, at(end), (e0, e1), end);
        (end, first.map(|f| f.1))
    }

    /// Ends a slip segment at `end` [s] with the state `st` there (`(x, w, …)`, particular
    /// solution `e`) reached by the transition `phi`: moves `rel`, the Jacobian and the
    /// rounding bound (as the glued path's, see [`super::super::ExactQuarterCar::round_off`]).
    pub(super) fn finish_slip(
        rel: &mut Rel,
        acc: &mut Acc,
        phi: &Mat2,
        st: [f64; 4],
        (e0, e1): (f64, f64),
        end: f64,
    ) {
        rel.x = st[0];
        rel.w = st[1];
        acc.jac = mat_mul(phi, &acc.jac);
        let p = [st[0] - e0 - e1 * end, st[1] - e1];
        let eps = f64::EPSILON;
        acc.noise_x2 += (eps * (p[0].abs() + e0.abs() + (e1 * end).abs())).powi(2);
        acc.noise_w2 += (eps * (p[1].abs() + e1.abs())).powi(2);
    }

    /// Sticking from `t` to the release, the lift-off or `tb` (both closed form: the needed
    /// friction and `N = S + m ü` are linear in time).
    fn stick_segment(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        t: f64,
        tb: f64,
        fresh: bool,
    ) -> (f64, Option<Event>) {
        let c = &self.car;
        let m = c.mass;
        let uddot = |tau: f64| 2.0 * hr.p2 + 6.0 * hr.p3 * tau;
        let fa = c.stick_force_needed(rel.x, uddot(t));
        let f1 = -6.0 * m * hr.p3;
        let na = self.static_load + m * uddot(t);
        rel.w = 0.0;
        if !fresh && na < 0.0 {
            return (t, Some(Event::LiftOff));
        }
        if fa.abs() > c.friction {
            return (t, Some(Event::Release));
        }
        let release = if f1 > 0.0 {
            t + (c.friction - fa) / f1
        } else if f1 < 0.0 {
            t + (-c.friction - fa) / f1
        } else {
            f64::INFINITY
        };
        let lift = if -f1 < 0.0 && na >= 0.0 {
            t + na / f1
        } else {
            f64::INFINITY
        };
        if lift <= release && lift < tb && lift > t {
            (lift, Some(Event::LiftOff))
        } else if release < tb {
            (release.max(t), Some(Event::Release))
        } else {
            (tb, None)
        }
    }

    /// In flight from `t` to the landing or `tb`.
    #[allow(clippy::too_many_arguments)]
    fn flight_segment(
        &self,
        rel: &mut Rel,
        hr: &HalfRoad,
        t: f64,
        tb: f64,
        fresh: bool,
        tol: f64,
        acc: &mut Acc,
    ) -> (f64, Option<Event>) {
        let start = (rel.x, rel.w);
        let at = |tau: f64| self.flight_at(hr, start, t, tau);
        let skip = if fresh { t + tol } else { t };
        // Pieces of constant sgn(w), split at the roots of the quadratic w (N_g jumps there).
        let mut cuts = [t, tb, tb, tb];
        let mut n = 2;
        if !self.car.smooth {
            let w_roots = sign_changes(
                |tau| {
                    let s = at(tau);
                    [s[1], s[2], s[3]]
                },
                t,
                tb,
                1,
                tol,
            );
            for &(r, _) in w_roots.as_slice() {
                if r > skip && r < tb && n < cuts.len() {
                    cuts[n - 1] = r;
                    cuts[n] = tb;
                    n += 1;
                }
            }
        }
        let mut landing = None;
        'pieces: for i in 0..n - 1 {
            let (p, q) = (cuts[i], cuts[i + 1]);
            let (damping, friction) = self.glued_law(at(0.5 * (p + q))[1]);
            let delta = |tau: f64| self.landing_gap(at(tau));
            let normal = |tau: f64| self.normal_jet(damping, friction, at(tau));
            // Breakpoints: the piece's ends and the roots of both functions, tagged by which
            // function crossed there (true: x_free − x).
            let mut points = [(p, false); 18];
            let mut m = 1;
            for (roots, tag) in [
                (sign_changes(delta, p, q, 2, tol), true),
                (sign_changes(normal, p, q, 2, tol), false),
            ] {
                for &(r, _) in roots.as_slice() {
                    if r > skip && r < q && m < points.len() - 1 {
                        points[m] = (r, tag);
                        m += 1;
                    }
                }
            }
            points[1..m].sort_by(|a, b| a.0.total_cmp(&b.0));
            points[m] = (q, false);
            for j in 0..m {
                let (l, tag) = points[j];
                let r = points[j + 1].0;
                if r <= l {
                    continue;
                }
                let mid = 0.5 * (l + r);
                let above = delta(mid)[0] >= 0.0 && normal(mid)[0] >= 0.0;
                if !above {
                    rel.armed = true;
                } else if rel.armed || (j == 0 && i == 0) {
                    landing = Some((
                        l,
                        tag || (j == 0
                            && delta(l)[0].abs() <= normal(l)[0].abs() / self.car.stiffness),
                    ));
                    break 'pieces;
                }
            }
        }
        let end = landing.map_or(tb, |l| l.0);
        self.finish_flight(rel, acc, hr, (start, t), (at(end), end));
        (end, landing.map(|l| Event::Landing(l.1)))
    }

    /// Ends a flight segment started at `(x, w)` at `t` on the half step `hr`, at `end` [s]
    /// with the state `st` there: moves `rel`, the Jacobian (the flight flow) and the
    /// rounding bound.
    pub(super) fn finish_flight(
        &self,
        rel: &mut Rel,
        acc: &mut Acc,
        hr: &HalfRoad,
        (start, t): ((f64, f64), f64),
        (st, end): ([f64; 4], f64),
    ) {
        let s = end - t;
        rel.x = st[0];
        rel.w = st[1];
        acc.jac = mat_mul(&[[1.0, s], [0.0, 1.0]], &acc.jac);
        let eps = f64::EPSILON;
        let q2 = 0.5 * self.gravity + hr.p2 + 3.0 * hr.p3 * t;
        acc.noise_x2 += (eps
            * (start.0.abs()
                + (start.1 * s).abs()
                + (q2 * s * s).abs()
                + (hr.p3 * s * s * s).abs()))
        .powi(2);
        acc.noise_w2 += (eps * (start.1.abs() + (q2 * s).abs() + (hr.p3 * s * s).abs())).powi(2);
    }

    /// The state change and the Jacobian's saltation at an event at `t`.
    fn apply(&self, rel: &mut Rel, event: Event, hr: &HalfRoad, t: f64, acc: &mut Acc) {
        let c = &self.car;
        let uddot = 2.0 * hr.p2 + 6.0 * hr.p3 * t;
        match event {
            Event::LiftOff => {
                rel.mode = phase_mode(rel.phase, rel.mode);
                rel.phase = Phase::Flight;
                rel.armed = false;
                acc.contact.push(ContactEvent {
                    t: hr.t0 + t,
                    kind: ContactEventKind::LiftOff,
                });
            }
            Event::Release => {
                let f = c.stick_force_needed(rel.x, uddot);
                rel.phase = Phase::Slip(if f > 0.0 { 0 } else { 1 });
                rel.w = 0.0;
            }
            Event::WZero => {
                let Phase::Slip(k) = rel.phase else { return };
                rel.w = 0.0;
                let f = c.stick_force_needed(rel.x, uddot);
                let new = if c.friction > 0.0 && f.abs() <= c.friction {
                    Phase::Stick
                } else if c.friction > 0.0 {
                    Phase::Slip(if f > 0.0 { 0 } else { 1 })
                } else {
                    Phase::Slip(1 - k)
                };
                let (f_old, _) = c.slip_force(k, rel.x, 0.0, uddot);
                let wd_old = -f_old / c.mass - uddot;
                match new {
                    Phase::Slip(j) => {
                        let (f_new, _) = c.slip_force(j, rel.x, 0.0, uddot);
                        let wd_new = -f_new / c.mass - uddot;
                        if wd_old != 0.0 && wd_new.is_finite() {
                            let ratio = wd_new / wd_old;
                            acc.jac[1][0] *= ratio;
                            acc.jac[1][1] *= ratio;
                        }
                    }
                    _ => acc.jac[1] = [0.0, 0.0],
                }
                rel.phase = new;
                rel.mode = phase_mode(new, rel.mode);
            }
            Event::Landing(on_free_length) => {
                let new = self.ground_phase(rel.x, rel.w, uddot);
                let wd_flight = -self.gravity - uddot;
                match new {
                    Phase::Stick => {
                        rel.w = 0.0;
                        acc.jac[1] = [0.0, 0.0];
                    }
                    Phase::Slip(k) => {
                        let (f_new, _) = c.slip_force(k, rel.x, rel.w, uddot);
                        let n_glued = self.static_load - f_new;
                        if on_free_length && rel.w != 0.0 {
                            // S = I + (f⁺ − f⁻) ∇hᵀ / (∇h · f⁻), h = x_free − x.
                            let jump = n_glued / c.mass;
                            let row0 = acc.jac[0];
                            acc.jac[1][0] += jump / rel.w * row0[0];
                            acc.jac[1][1] += jump / rel.w * row0[1];
                        } else if !on_free_length && n_glued > 0.0 && wd_flight != 0.0 {
                            // Landing at a jump of N_g (w = 0 with friction): h = w.
                            let wd_new = -f_new / c.mass - uddot;
                            if rel.w.abs() <= 1e-9 * (wd_flight.abs() * self.car.half) {
                                let ratio = wd_new / wd_flight;
                                acc.jac[1][0] *= ratio;
                                acc.jac[1][1] *= ratio;
                            }
                        }
                    }
                    Phase::Flight => {}
                }
                rel.phase = new;
                rel.mode = phase_mode(new, rel.mode);
                acc.contact.push(ContactEvent {
                    t: hr.t0 + t,
                    kind: ContactEventKind::Landing,
                });
            }
        }
    }
}

/// The public mode of a ground phase (`record` kept in flight).
pub(super) fn phase_mode(phase: Phase, record: Mode) -> Mode {
    match phase {
        Phase::Slip(0) => Mode::SlipPositive,
        Phase::Slip(_) => Mode::SlipNegative,
        Phase::Stick => Mode::Stick,
        Phase::Flight => record,
    }
}
