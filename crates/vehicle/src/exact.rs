//! Exact per-knot-interval propagation of the quarter car over a periodic cubic-spline road (the fast path).
