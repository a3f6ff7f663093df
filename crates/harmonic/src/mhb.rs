//! Multi-harmonic balance with alternating frequency–time (AFT) and Newton.
