//! # washboard-spectrum
//!
//! FFT analysis of sampled periodic profiles and forces.
