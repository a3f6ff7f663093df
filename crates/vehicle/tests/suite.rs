//! Every integration test of this crate in one binary (one link instead of one per file).
//! Each file below is a module of its own; the root's `tests/suite.rs` checks that none is left
//! out (`autotests = false`).

mod cell_means;
mod exact2_reference;
mod exact2_wheeled;
mod exact_errors;
mod exact_flight;
mod exact_friction;
mod exact_linear;
mod exact_low_speed;
mod exact_stick_band;
mod exact_workspace;
mod hybrid_flight;
mod hybrid_half_car_stick;
mod hybrid_steady;
mod hybrid_stiff;
mod hybrid_symmetric_half_car;
mod steady_round_off;
