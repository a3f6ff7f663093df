//! One lap under unilateral contact: reconciling the start with the road, the knot-by-knot
//! drive in pieces, the probes, the cell-mean loads and the lap map's Jacobian.

use super::super::lap::cell_means_in_place;
use super::super::linalg::{IDENTITY, ProbeHints};
use super::super::probes::Probe;
use super::super::road_table::RoadTable;
use super::super::{ExactError, ExactQuarterCar, HalfRoad, M, RoadView, State};
use super::segment::{Acc, Phase, Rel, phase_mode};
use super::{ExactFlightQuarterCar, FlightLap, FlightProbe, FlightState};

impl ExactFlightQuarterCar {
    /// Reconciles a start state with the road at knot 0 (as the general path's
    /// `settle_contact`): a flight whose end at free length is in the road with the element
    /// pressing lands; a contact state is reconciled as on the glued exact path, and flies
    /// where its contact force is negative.
    fn reconcile(&self, road: RoadView<'_>, start: FlightState) -> Result<Rel, ExactError> {
        let c0 = road.coefficients()[0];
        let v = self.car.speed;
        let uddot = 2.0 * v * v * c0[2];
        if start.flight {
            if !(start.y.is_finite() && start.ydot.is_finite()) {
                return Err(ExactError::InvalidState {
                    y: start.y,
                    ydot: start.ydot,
                });
            }
            let (x, w) = (start.y - c0[0], start.ydot - v * c0[1]);
            let f = self.car.car_force_glued(x, w);
            if self.x_free - x > 0.0 && self.static_load - f > 0.0 {
                let phase = self.ground_phase(x, w, uddot);
                return Ok(Rel {
                    x,
                    w: if phase == Phase::Stick { 0.0 } else { w },
                    phase,
                    mode: phase_mode(phase, start.mode),
                    armed: true,
                });
            }
            return Ok(Rel {
                x,
                w,
                phase: Phase::Flight,
                mode: start.mode,
                armed: true,
            });
        }
        let glued = self.car.reconcile(
            road,
            State {
                y: start.y,
                ydot: start.ydot,
                mode: start.mode,
            },
        )?;
        let (phase, force) = match glued.mode {
            M::Slip(k) => (
                Phase::Slip(k),
                self.car.slip_force(k, glued.x, glued.w, uddot).0,
            ),
            M::Stick => (Phase::Stick, -self.car.mass * uddot),
        };
        let mode = glued.mode.public();
        Ok(Rel {
            x: glued.x,
            w: glued.w,
            phase: if self.static_load - force < 0.0 {
                Phase::Flight
            } else {
                phase
            },
            mode,
            armed: true,
        })
    }

    /// Drives one lap from `start` (at knot 0, t = 0) and returns its cell loads, events, end
    /// state and Jacobian, with the motion at the wheel positions `positions` [m] (any order,
    /// wrapped onto the ring).
    ///
    /// Errors: a road of another spacing ([`ExactError::SpacingMismatch`]), a start that is
    /// not finite, a position that is not finite, more than
    /// [`super::super::MAX_EVENTS_PER_HALF_STEP`] switches in a half knot interval.
    pub fn drive_lap(
        &self,
        road: RoadView<'_>,
        start: FlightState,
        positions: &[f64],
    ) -> Result<FlightLap, ExactError> {
        self.car.check_spacing(road)?;
        let probes = self.car.probes(road, positions)?;
        let mut table = RoadTable::default();
        table.fill(&self.car, road);
        let mut lap = FlightLap::blank();
        self.drive_into((road, &table), start, &probes, &mut lap)?;
        Ok(lap)
    }

    /// [`Self::drive_lap`] into `lap`, reusing its storage (no allocation once it has held N
    /// loads and as many probes), with the probes made by [`ExactQuarterCar::probes`] (one per
    /// position; `lap.probes` in their indices' order) and the road's terms `table`
    /// ([`RoadTable::fill`] of `road` for this car), on a road of this car's spacing.
    pub(super) fn drive_into(
        &self,
        (road, table): (RoadView<'_>, &RoadTable),
        start: FlightState,
        probes: &[Probe],
        lap: &mut FlightLap,
    ) -> Result<(), ExactError> {
        let car = &self.car;
        let coeffs = road.coefficients();
        let n = coeffs.len();
        debug_assert_eq!(table.knots.len(), n);
        let v = car.speed;
        let (dx, h) = (car.spacing, car.half);
        let mut rel = self.reconcile(road, start)?;
        let c0 = coeffs[0];
        let start_state = FlightState {
            y: rel.x + c0[0],
            ydot: rel.w + v * c0[1],
            mode: rel.mode,
            flight: rel.phase == Phase::Flight,
        };
        let mut acc = Acc::starting(if rel.phase == Phase::Stick {
            [[1.0, 0.0], [0.0, 0.0]]
        } else {
            IDENTITY
        });
        acc.contact = std::mem::take(&mut lap.contact_events);
        acc.contact.clear();
        // ẏ at the midpoints (the loads in place at the end) and the probes' motion
        let mids = &mut lap.loads;
        mids.clear();
        mids.resize(n, 0.0);
        let trace = &mut lap.probes;
        trace.clear();
        trace.resize(probes.len(), FlightProbe::BLANK);
        let (mut max_v, mut max_x) = (0.0_f64, 0.0_f64);
        let mut next_probe = 0usize;
        for (i, (c, terms)) in coeffs.iter().zip(&table.knots).enumerate() {
            if i > 0 {
                rel.x += terms.carry_x;
                if rel.phase != Phase::Stick {
                    rel.w += terms.carry_w;
                }
            }
            for half in 0..2 {
                let s0 = 0.5 * dx * half as f64;
                let hs = 2 * i + half;
                let hr = car.half_road(c, s0, hs as f64 * h, i as f64 * dx + s0);
                if next_probe < probes.len() && probes[next_probe].0 == hs {
                    let here = probes[next_probe..]
                        .iter()
                        .take_while(|p| p.0 == hs)
                        .count();
                    let probed = &probes[next_probe..next_probe + here];
                    let mut r = rel;
                    self.half_step_probed(&mut r, (c, s0, &hr), &mut acc, probed, trace)?;
                    rel = r;
                    next_probe += here;
                } else {
                    self.half_step(&mut rel, &hr, &mut acc)?;
                }
                if half == 0 {
                    mids[i] = terms.ud_mid + rel.w;
                    max_v = max_v.max(mids[i].abs());
                    max_x = max_x.max(rel.x.abs());
                }
            }
        }
        let (u_end, ud_end) = table.end;
        let end_state = FlightState {
            y: u_end + rel.x,
            ydot: ud_end + rel.w,
            mode: rel.mode,
            flight: rel.phase == Phase::Flight,
        };
        let cell_time = dx / v;
        cell_means_in_place(mids, -car.mass / cell_time);
        let scale_y = max_x + table.scale_u;
        lap.start_state = start_state;
        lap.end_state = end_state;
        lap.contact_events = acc.contact;
        lap.events = acc.events;
        lap.substeps = acc.substeps;
        lap.duration = n as f64 * cell_time;
        lap.jacobian = acc.jac;
        lap.scale_y = scale_y;
        lap.scale_ydot = max_v;
        lap.round_off_floor = ExactQuarterCar::relative(acc.noise_x2.sqrt(), scale_y)
            .max(ExactQuarterCar::relative(acc.noise_w2.sqrt(), max_v));
        Ok(())
    }

    /// One half step `hr` without probes: its pieces in turn. The common half step, one clean
    /// piece, is screened and propagated inline; any other is driven on a copy of the state,
    /// so that the lap's state is never borrowed by a call that is not inlined and stays in
    /// registers (the same bits either way).
    #[inline(always)]
    fn half_step(&self, rel: &mut Rel, hr: &HalfRoad, acc: &mut Acc) -> Result<(), ExactError> {
        if self.pieces == 1 && self.clean_piece(rel, hr, (0.0, self.car.half), acc) {
            acc.substeps += 1;
            return Ok(());
        }
        let mut events_in_half = 0usize;
        let mut t = 0.0;
        let mut r = *rel;
        for piece in 1..=self.pieces {
            let tb = self.piece_end(piece);
            self.advance_piece(&mut r, hr, t, tb, acc, &mut events_in_half)?;
            t = tb;
        }
        *rel = r;
        Ok(())
    }

    /// The end [s] of piece `piece` (1-based) of a half step: the half step's end for the last.
    #[inline(always)]
    fn piece_end(&self, piece: usize) -> f64 {
        if piece == self.pieces {
            self.car.half
        } else {
            piece as f64 * self.piece_len
        }
    }

    /// One half step `hr` (starting `s0` [m] into the knot interval of coefficients `c`) with
    /// the probes `probed` on it (sorted by time), their motion written to `trace`: each
    /// probe from the start of the piece it lies in ([`Self::probe`]).
    fn half_step_probed(
        &self,
        rel: &mut Rel,
        (c, s0, hr): (&[f64; 4], f64, &HalfRoad),
        acc: &mut Acc,
        probed: &[Probe],
        trace: &mut [FlightProbe],
    ) -> Result<(), ExactError> {
        let v = self.car.speed;
        let mut events_in_half = 0usize;
        let mut t = 0.0;
        let mut next = 0usize;
        for piece in 1..=self.pieces {
            let tb = self.piece_end(piece);
            let (piece_start, events_before) = (*rel, (acc.events, events_in_half));
            self.advance_piece(rel, hr, t, tb, acc, &mut events_in_half)?;
            // The probes inside this piece, from its start: in closed form where the piece
            // had no event, else the piece driven again up to the probe.
            let clean = acc.events == events_before.0;
            while next < probed.len() && probed[next].1 <= tb {
                let (_, tau, k) = probed[next];
                let from = PieceStart {
                    rel: piece_start,
                    t,
                    events_in_half: events_before.1,
                };
                let at = self.probe(&from, hr, tau, clean, &mut acc.transitions)?;
                let sl = s0 + v * tau;
                let u = c[0] + sl * (c[1] + sl * (c[2] + sl * c[3]));
                let ud = v * (c[1] + sl * (2.0 * c[2] + 3.0 * c[3] * sl));
                trace[k] = FlightProbe {
                    t: hr.t0 + tau,
                    y: u + at.x,
                    ydot: ud + at.w,
                    flight: at.phase == Phase::Flight,
                };
                next += 1;
            }
            t = tb;
        }
        Ok(())
    }
}

/// Where a piece of a half step started: the state, the time into the half step [s] and the
/// switches counted in the half step before it (for the Zeno guard of a drive again).
struct PieceStart {
    rel: Rel,
    t: f64,
    events_in_half: usize,
}

impl ExactFlightQuarterCar {
    /// The motion at `tau` [s] into the half step `hr`, inside the piece that started at
    /// `from`: where the piece had no event (`clean`) the closed form of its start's phase
    /// (`transitions`: the slip modes' matrices by offset, as the pieces use them), else the
    /// piece driven again from its start up to `tau` (with scratch accumulators: the lap's
    /// Jacobian, events and counters are the piece's own).
    #[inline(always)]
    fn probe(
        &self,
        from: &PieceStart,
        hr: &HalfRoad,
        tau: f64,
        clean: bool,
        transitions: &mut ProbeHints,
    ) -> Result<Rel, ExactError> {
        let start = from.rel;
        if tau <= from.t {
            return Ok(start);
        }
        if clean {
            let [x, w, ..] = match start.phase {
                Phase::Slip(k) => self.slip_closed_form(k, &start, hr, (from.t, tau), transitions),
                Phase::Stick => [start.x, 0.0, 0.0, 0.0],
                Phase::Flight => self.flight_at(hr, (start.x, start.w), from.t, tau),
            };
            return Ok(Rel { x, w, ..start });
        }
        self.probe_driven(from, hr, tau)
    }

    /// [`Self::probe`] in a piece with an event: the piece driven again from its start up to
    /// `tau` [s].
    #[inline(never)]
    fn probe_driven(&self, from: &PieceStart, hr: &HalfRoad, tau: f64) -> Result<Rel, ExactError> {
        let mut rel = from.rel;
        let mut scratch = Acc::starting(IDENTITY);
        let mut events_in_half = from.events_in_half;
        self.advance_piece(&mut rel, hr, from.t, tau, &mut scratch, &mut events_in_half)?;
        Ok(rel)
    }
}

impl ExactQuarterCar {
    /// The force [N] the element carries glued at `(x, w)`: the slip law of `sgn(w)`, spring
    /// and damper only at `w = 0` (as [`crate::Suspension::slip_force`]).
    pub(super) fn car_force_glued(&self, x: f64, w: f64) -> f64 {
        if w > 0.0 {
            self.slip_force(0, x, w, 0.0).0
        } else if w < 0.0 {
            self.slip_force(1, x, w, 0.0).0
        } else {
            self.stiffness * x
        }
    }
}
