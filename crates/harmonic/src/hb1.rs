//! First-order harmonic balance of the nonsmooth quarter car (paper §3), in closed form.
