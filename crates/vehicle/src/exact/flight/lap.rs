//! One lap under unilateral contact: reconciling the start with the road, the knot-by-knot
//! drive in pieces, the probes, the cell-mean loads and the lap map's Jacobian.

use super::super::linalg::{IDENTITY, ProbeHints};
use super::super::{ExactError, ExactQuarterCar, HalfRoad, M, RoadView, State};
use super::segment::{Acc, Phase, Rel, phase_mode};
use super::{ContactEvent, ExactFlightQuarterCar, FlightLap, FlightProbe, FlightState};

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
        let probes = self.probes_of(road, positions)?;
        self.drive_probed(road, start, &probes)
    }

    /// The probes `(half step, time into it, index)` of `positions` on `road`, sorted along the
    /// lap, after checking the road's spacing (the first checks of [`Self::drive_lap`]): a
    /// steady search makes them once for all its laps ([`Self::drive_probed`]).
    pub(super) fn probes_of(
        &self,
        road: RoadView<'_>,
        positions: &[f64],
    ) -> Result<Vec<(usize, f64, usize)>, ExactError> {
        let car = &self.car;
        if ((road.spacing() - car.spacing) / car.spacing).abs() > 1e-12 {
            return Err(ExactError::SpacingMismatch {
                expected: car.spacing,
                road: road.spacing(),
            });
        }
        car.probes(road, positions)
    }

    /// [`Self::drive_lap`] with its probes made by [`Self::probes_of`] (one per position).
    pub(super) fn drive_probed(
        &self,
        road: RoadView<'_>,
        start: FlightState,
        probes: &[(usize, f64, usize)],
    ) -> Result<FlightLap, ExactError> {
        let car = &self.car;
        let coeffs = road.coefficients();
        let n = coeffs.len();
        let v = car.speed;
        let (v2, v3) = (v * v, v * v * v);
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
        let mut mids = vec![0.0; n];
        let mut trace = vec![
            FlightProbe {
                t: 0.0,
                y: 0.0,
                ydot: 0.0,
                flight: false,
            };
            probes.len()
        ];
        let (mut max_v, mut max_x, mut max_u) = (0.0_f64, 0.0_f64, 0.0_f64);
        let (mut u_end, mut ud_end) = (c0[0], v * c0[1]);
        let mut next_probe = 0usize;
        for (i, c) in coeffs.iter().enumerate() {
            if i > 0 {
                rel.x += u_end - c[0];
                if rel.phase != Phase::Stick {
                    rel.w += ud_end - v * c[1];
                }
            }
            max_u = max_u.max(c[0].abs());
            for half in 0..2 {
                let s0 = 0.5 * dx * half as f64;
                let hr = HalfRoad {
                    p2: v2 * (c[2] + 3.0 * c[3] * s0),
                    p3: v3 * c[3],
                    ud0: v * (c[1] + s0 * (2.0 * c[2] + 3.0 * c[3] * s0)),
                    t0: (2 * i + half) as f64 * h,
                    x0: i as f64 * dx + s0,
                };
                let hs = 2 * i + half;
                let mut events_in_half = 0usize;
                let mut t = 0.0;
                for piece in 1..=self.pieces {
                    let tb = if piece == self.pieces {
                        h
                    } else {
                        piece as f64 * self.piece_len
                    };
                    let (piece_start, events_before) = (rel, (acc.events, events_in_half));
                    self.advance_piece(&mut rel, &hr, t, tb, &mut acc, &mut events_in_half)?;
                    // The probes inside this piece, from its start: in closed form where the
                    // piece had no event, else the piece driven again up to the probe.
                    let clean = acc.events == events_before.0;
                    while next_probe < probes.len()
                        && probes[next_probe].0 == hs
                        && probes[next_probe].1 <= tb
                    {
                        let (_, tau, k) = probes[next_probe];
                        let from = PieceStart {
                            rel: piece_start,
                            t,
                            events_in_half: events_before.1,
                        };
                        let at = self.probe(&from, &hr, tau, clean, &mut acc.transitions)?;
                        let sl = s0 + v * tau;
                        let u = c[0] + sl * (c[1] + sl * (c[2] + sl * c[3]));
                        let ud = v * (c[1] + sl * (2.0 * c[2] + 3.0 * c[3] * sl));
                        trace[k] = FlightProbe {
                            t: hr.t0 + tau,
                            y: u + at.x,
                            ydot: ud + at.w,
                            flight: at.phase == Phase::Flight,
                        };
                        next_probe += 1;
                    }
                    t = tb;
                }
                if half == 0 {
                    let ud_mid = v * (c[1] + dx * (c[2] + 0.75 * dx * c[3]));
                    mids[i] = ud_mid + rel.w;
                    max_v = max_v.max(mids[i].abs());
                    max_x = max_x.max(rel.x.abs());
                }
            }
            u_end = c[0] + dx * (c[1] + dx * (c[2] + dx * c[3]));
            ud_end = v * (c[1] + dx * (2.0 * c[2] + 3.0 * dx * c[3]));
        }
        let end_state = FlightState {
            y: u_end + rel.x,
            ydot: ud_end + rel.w,
            mode: rel.mode,
            flight: rel.phase == Phase::Flight,
        };
        let cell_time = dx / v;
        let k = -car.mass / cell_time;
        let last = mids[n - 1];
        for i in (1..n).rev() {
            mids[i] = k * (mids[i] - mids[i - 1]);
        }
        mids[0] = k * (mids[0] - last);
        let scale_y = max_x + max_u;
        Ok(FlightLap {
            loads: mids,
            start_state,
            end_state,
            contact_events: acc
                .contact
                .iter()
                .map(|&(t, kind)| ContactEvent { t, kind })
                .collect(),
            events: acc.events,
            substeps: acc.substeps,
            probes: trace,
            duration: n as f64 * cell_time,
            jacobian: acc.jac,
            scale_y,
            scale_ydot: max_v,
            round_off_floor: ExactQuarterCar::relative(acc.noise_x2.sqrt(), scale_y)
                .max(ExactQuarterCar::relative(acc.noise_w2.sqrt(), max_v)),
        })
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
        let mut rel = start;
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
