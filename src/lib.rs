//! # washboard
//!
//! Scenario types, studies, outputs and plots on top of the washboard crates.
