//! # washboard-harmonic
//!
//! Analytic predictions: the linear frequency response of the half car and quarter car (V, Δε),
//! the first-order harmonic balance of the paper's §3, and a multi-harmonic balance (AFT).

mod error;
pub mod hb1;
mod hb1_cubic;
pub mod linear;
pub mod linear_wheeled;
pub mod mhb;

pub use error::HarmonicError;
pub use hb1::{Hb1Solution, QuarterCarGroups, solve_hb1};
pub use linear::{CascadeTables, linear_cascade};
pub use mhb::{
    CascadeConfig, CascadeResult, FrictionModel, HbOrder, MhbConfig, MhbSolution, MhbSolver,
    NewtonStats, predict_cascade,
};
