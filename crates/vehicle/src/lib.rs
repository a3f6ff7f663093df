//! # washboard-vehicle
//!
//! Vehicle models driving over a [`washboard_road::RoadProfile`]: the quarter car of the paper's §3
//! and the pitch-plane half car of its §2, with the suspension element law
//!
//! `F = c·(y − u) + c₃·(y − u)³ + d·(w + ζ|w|) + R·sgn(w)`,  `w = ẏ − u̇`,
//!
//! `F` [N] positive in tension (the paper's `n = x + βx' + ζβ|x'| + r·sgn(x')`). The road is
//! loaded by `N = F`: where the wheel presses harder (`F < 0`) a deformation law `Δu = p·N` with
//! `p > 0` lowers the road. Quarter car: `m ÿ = −F`. Half car: heave `z`, pitch `θ`, suspension
//! points `y_f = z + s_f θ` (front wheel at `X + s_f`) and `y_r = z − s_r θ` (rear at `X − s_r`),
//! `X = v t`; `m z̈ = −F_f − F_r`, `J θ̈ = −s_f F_f + s_r F_r`.
//!
//! Displacements are measured from static equilibrium (gravity only enters the static load).

mod error;
mod lap_iteration;
mod mode;
mod newton;
mod params;

pub use error::VehicleError;
pub use mode::ContactMode;
pub use params::{
    Axle, ContactLaw, HalfCar, QuarterCar, Suspension, Tyre, Wheel, WheeledHalfCar,
    WheeledQuarterCar,
};
pub mod exact;
pub mod exact2;
pub mod hybrid;
pub mod residual_trend;
pub mod steady;
