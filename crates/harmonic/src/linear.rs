//! Linear frequency response of the half car and quarter car; one-passage amplification V and phase shift Δε.
