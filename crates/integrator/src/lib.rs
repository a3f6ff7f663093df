//! # washboard-integrator
//!
//! Event-aware integration of piecewise-smooth ODEs. Knows nothing of vehicles.
