//! The vehicles as piecewise-smooth systems for the general event-aware integrator.
