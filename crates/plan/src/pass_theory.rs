//! The linear theory of one pass, written once: the per-pass change of each ring mode that the
//! short-wave report, the pass-scaling error estimate and the campaign's linear predictions
//! read.
//!
//! Under the linear law a linear vehicle multiplies a road mode of wavenumber k [rad/m] by
//! `g(k) = 1 + z(k)` per passage, with
//!
//! `z(k) = p·G(v, k)·T(k)`,  `T(k) = sinc(k a/2)·sinc(k w/2)`,
//!
//! p [m/N] the law's factor, G the vehicle's passage gain at speed v, and T the two filters a
//! mode passes in one passage: what the wheel sees (the contact patch of length a, the moving
//! average `sinc(k a/2)`; 1 for point contact, whose wheel reads the spline of the samples) and
//! the load window each sample receives the mean force over (the patch, `w = a`; the sample's
//! cell, `w = Δx`, for point contact: see docs/numerics.md, "Road loads: cell means"). With a
//! patch T is `sinc²(k a/2)`; with point contact `sinc(k Δx/2)`, which matters near the Nyquist
//! wavenumber (`2/π` there).
//!
//! **Road laws** ([`crate::road_laws`]). With relaxation (diffusivity D per pass [m²]) and Exner
//! transport (`κ(C_rr − τ)` [m²/N]) the pass maps the mode by
//!
//! `g(k) = e^(−D k²)·(1 + z(k) + z_T(k))`,  `z_T(k) = t(k)·κ(C_rr − τ)·N̂_c/û = −t(k)·κ(C_rr − τ)·G·T`,
//!
//! with `t(k) = −ik` ([`washboard_road::transport_factor`]; 0 at the Nyquist wavenumber): the
//! transport reads the compression-positive load `N_c = Σ S_w − load`, whose mode is minus the
//! dynamic load's, `N̂_c = −G·T·û` (the passage gain's load through the same load window), and
//! the relaxation acts on the road after deposition and transport (the campaign's order). The
//! uniform parts (the static load, the mean) move no mode. **Hardening** linearised around the
//! uniform state (every sample settled by S̄ after m passes) is a uniform factor on p,
//! `p_m = p(1 + S̄_m/s₀)^(−β)`, with `S̄_{m+1} = S̄_m + p_m Σ S_w`: the caller passes p_m. This
//! leaves out the coupling through the settlement's own mode (a road mode perturbs S_i, which
//! perturbs p_i), of relative size `β p Σ S_w/(s₀ + S̄)` per pass — small while a pass settles
//! the road by far less than s₀.
//!
//! A fleet of classes c with shares s_c (each pass one class) multiplies the mode by
//! `Π_c g_c^(n s_c)` over n passes on average: its per-pass growth factor is
//! `exp(Σ_c s_c ln|g_c|)`.
//!
//! **Assumptions** (stated here, checked where they can fail): the linear law (the power law has
//! no per-mode factor; callers refuse it), the vehicle's linear part (bilinear, friction and cubic
//! terms dropped: [`LinearVehicle`]), every class at its reference speed (a speed distribution is
//! represented by its reference speed), and a gain that exists (an undamped resonance returns
//! the harmonic crate's error, named with its class).

use crate::TheoryError;
use num_complex::Complex64;
use washboard_harmonic::linear::LinearVehicle;
use washboard_road::patch::contact_patch_factor;

/// The per-pass transfer `T(k)` [-] of a road mode of wavenumber `k` [rad/m] (see the module
/// docs): `sinc(k a/2)` (the seen road) times `sinc(k w/2)` (the load window), for a contact
/// length `a` [m] and ring spacing `Δx` [m]; `w = a`, or `Δx` for point contact (`a = 0`).
pub fn transfer(wavenumber: f64, contact_length: f64, spacing: f64) -> f64 {
    seen_factor(wavenumber, contact_length) * load_factor(wavenumber, contact_length, spacing)
}

/// What the wheel sees of a mode of wavenumber `k` [rad/m] through a patch of length `a` [m]:
/// `sinc(k a/2)` [-] (1 for point contact).
pub fn seen_factor(wavenumber: f64, contact_length: f64) -> f64 {
    contact_patch_factor(wavenumber, contact_length)
}

/// The load window's factor [-] on a mode of wavenumber `k` [rad/m]: the mean over the patch of
/// length `a` [m], or over the cell `Δx` [m] for point contact, `sinc(k w/2)`.
pub fn load_factor(wavenumber: f64, contact_length: f64, spacing: f64) -> f64 {
    let window = if contact_length > 0.0 {
        contact_length
    } else {
        spacing
    };
    contact_patch_factor(wavenumber, window)
}

/// One vehicle class as the linear theory sees it.
#[derive(Debug, Clone, Copy)]
pub struct TheoryClass<'a> {
    /// The class's name (in error messages; empty for a single vehicle).
    pub name: &'a str,
    /// Its share of the passes [-] (1 for a single vehicle; the shares sum to 1).
    pub share: f64,
    /// Its linear part.
    pub linear: &'a LinearVehicle,
    /// Its (reference) speed [m/s].
    pub speed: f64,
    /// Its contact length a [m] (0: point contact).
    pub contact_length: f64,
    /// Its transport's `κ(C_rr − τ)` [m²/N] per pass (0: none; τ may be the class's own).
    pub transport: f64,
    /// Its rigid wheel's shifted deposit `E = p·ΣS·R_Δ` [m²] per pass (0: the patch, or the
    /// dynamic load; see [`PassTheory::envelope_change`]).
    pub envelope: f64,
}

/// The linear theory of one pass of a fleet over a ring of spacing Δx (see the module docs).
#[derive(Debug, Clone)]
pub struct PassTheory<'a> {
    /// The classes (one for a single vehicle).
    pub classes: Vec<TheoryClass<'a>>,
    /// The law's factor p [m/N] per pass.
    pub p: f64,
    /// The ring's sample spacing Δx [m].
    pub spacing: f64,
    /// The relaxation's diffusivity per pass D [m²] (0: none).
    pub diffusivity: f64,
}

/// The largest of a per-mode quantity over the ring's resolved wavenumbers (bins 1..=N/2) and
/// its value at the base wavenumber.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeMax {
    /// The largest value.
    pub max: f64,
    /// Its FFT bin (1..=N/2).
    pub bin: usize,
    /// Its wavenumber [rad/m].
    pub wavenumber: f64,
    /// True when it lies at the Nyquist bin N/2.
    pub at_nyquist: bool,
    /// The value at the base wavenumber.
    pub base: f64,
}

impl<'a> PassTheory<'a> {
    /// The theory of one vehicle (`linear` at `speed` [m/s] with contact length `a` [m]) under
    /// the factor `p` [m/N] on a ring of spacing `Δx` [m], without road laws.
    pub fn single(
        linear: &'a LinearVehicle,
        speed: f64,
        contact_length: f64,
        p: f64,
        spacing: f64,
    ) -> Self {
        Self {
            classes: vec![TheoryClass {
                name: "",
                share: 1.0,
                linear,
                speed,
                contact_length,
                transport: 0.0,
                envelope: 0.0,
            }],
            p,
            spacing,
            diffusivity: 0.0,
        }
    }

    /// The theory with the road laws `laws` of one pass: their relaxation, and their transport
    /// for every class (hardening enters through p, see the module docs). A fleet whose
    /// classes carry their own transport takes [`PassTheory::with_diffusivity`] instead.
    pub fn with_laws(mut self, laws: &crate::road_laws::RoadLaws) -> Self {
        let transport = laws.transport.map_or(0.0, |t| t.flux_per_load());
        for c in &mut self.classes {
            c.transport = transport;
        }
        self.with_diffusivity(laws.diffusivity)
    }

    /// The theory with the relaxation's diffusivity per pass D [m²].
    pub fn with_diffusivity(self, diffusivity: f64) -> Self {
        Self {
            diffusivity,
            ..self
        }
    }

    /// The theory with the rigid wheel's shifted deposit `E` [m²] per pass for every class.
    pub fn with_envelope(mut self, envelope: f64) -> Self {
        for c in &mut self.classes {
            c.envelope = envelope;
        }
        self
    }

    /// `z_c(k) + z_T,c(k)` [-] of class `class` at wavenumber `k` [rad/m]: the mode's change
    /// by the vertical law (`z = p·G_c(v_c, k)·T_c(k)`) and by the transport, before the
    /// relaxation (module docs).
    ///
    /// # Errors
    /// A gain that does not exist (undamped resonance), naming the class.
    pub fn change(&self, class: usize, wavenumber: f64) -> Result<Complex64, TheoryError> {
        let c = &self.classes[class];
        self.change_at(class, c.speed, wavenumber)
    }

    /// [`PassTheory::change`] of class `class` at speed `speed` [m/s] (a drawn speed) and
    /// wavenumber `k` [rad/m].
    ///
    /// # Errors
    /// As [`PassTheory::change`].
    pub fn change_at(
        &self,
        class: usize,
        speed: f64,
        wavenumber: f64,
    ) -> Result<Complex64, TheoryError> {
        let c = &self.classes[class];
        let gain = c
            .linear
            .passage_gain(speed, wavenumber)
            .map_err(|e| TheoryError::Gain(e).in_class(c.name))?;
        let seen = seen_factor(wavenumber, c.contact_length);
        let window = load_factor(wavenumber, c.contact_length, self.spacing);
        // (p·f)·l: for a patch (f = l) the rounding of the earlier p·f² exactly.
        let vertical = gain * (self.p * seen * window) + self.envelope_change(class, wavenumber);
        if c.transport == 0.0 {
            return Ok(vertical);
        }
        // The transport reads N_c = Σ S_w − load (compression positive): N̂_c = −G·T·û.
        let load = gain * (seen * window);
        let moved = washboard_road::transport_factor(wavenumber, self.spacing) * c.transport;
        Ok(vertical - moved * load)
    }

    /// Class `class`'s rigid-wheel shifted deposit on a mode of wavenumber `k` [rad/m]: the static load
    /// ΣS lands at the contact point `x + δ`, `δ = R_Δ (u_{i+1} − u_{i−1})/(2Δx)` about a flat
    /// road (the disc touches where the road's slope is its own), which to first order is the
    /// point deposit plus the flux `q = −p ΣS δ` (a shifted delta's Taylor term), whose
    /// increment `Δu = −∂q/∂x` is taken spectrally like the transport's: per mode
    /// `t(k)·(−E)·i sin(kΔx)/Δx = −E k sin(kΔx)/Δx` with `E = p ΣS R_Δ` — a diffusion of
    /// E per pass for `kΔx ≪ 1`. 0 without a rigid wheel.
    pub fn envelope_change(&self, class: usize, wavenumber: f64) -> Complex64 {
        let envelope = self.classes[class].envelope;
        if envelope == 0.0 {
            return Complex64::new(0.0, 0.0);
        }
        let slope = Complex64::new(0.0, (wavenumber * self.spacing).sin() / self.spacing);
        washboard_road::transport_factor(wavenumber, self.spacing) * (-envelope) * slope
    }

    /// The complex per-pass factor `g_c(k) = e^(−D k²)(1 + z_c(k) + z_T,c(k))` [-] of class
    /// `class` at speed `speed` [m/s] and wavenumber `k` [rad/m].
    ///
    /// # Errors
    /// As [`PassTheory::change`].
    pub fn factor_at(
        &self,
        class: usize,
        speed: f64,
        wavenumber: f64,
    ) -> Result<Complex64, TheoryError> {
        let change = Complex64::new(1.0, 0.0) + self.change_at(class, speed, wavenumber)?;
        if self.diffusivity == 0.0 {
            return Ok(change);
        }
        Ok(change * washboard_road::relaxation_factor(wavenumber, self.diffusivity))
    }

    /// The fleet's per-pass growth factor `exp(Σ_c s_c ln|1 + z_c(k)|)` [-] at `k` [rad/m]
    /// (`|1 + z|` for one vehicle).
    ///
    /// # Errors
    /// As [`PassTheory::change`].
    pub fn growth(&self, wavenumber: f64) -> Result<f64, TheoryError> {
        if let [c] = self.classes.as_slice() {
            return Ok(self.factor_at(0, c.speed, wavenumber)?.norm());
        }
        let mut log = 0.0;
        for (i, c) in self.classes.iter().enumerate() {
            log += c.share * self.factor_at(i, c.speed, wavenumber)?.norm().ln();
        }
        Ok(log.exp())
    }

    /// The share-weighted mean of `|z_c(k) + z_T,c(k)|²` [-] at `k` [rad/m]: what the
    /// pass-scaling error of a step of each class adds on average (see [`crate::scaling`]; the
    /// relaxation of a step, `e^(−M D k²)`, is exact and adds none).
    ///
    /// # Errors
    /// As [`PassTheory::change`].
    pub fn mean_square_change(&self, wavenumber: f64) -> Result<f64, TheoryError> {
        let mut sum = 0.0;
        for (i, c) in self.classes.iter().enumerate() {
            sum += c.share * self.change(i, wavenumber)?.norm_sqr();
        }
        Ok(sum)
    }

    /// The largest of `value(k)` over the resolved wavenumbers of a ring of `samples` N
    /// samples (bins 1..=N/2; the first of equal values), and `value` at `base` [rad/m].
    ///
    /// # Errors
    /// The first error of `value`.
    pub fn max_over_ring(
        &self,
        samples: usize,
        base: f64,
        value: impl Fn(&Self, f64) -> Result<f64, TheoryError>,
    ) -> Result<ModeMax, TheoryError> {
        let ks = washboard_spectrum::wavenumbers(samples, self.spacing);
        let mut best = (f64::NEG_INFINITY, 0usize);
        for (m, &k) in ks.iter().enumerate().skip(1) {
            let g = value(self, k)?;
            if g > best.0 {
                best = (g, m);
            }
        }
        if best.1 == 0 {
            return Err(TheoryError::NoWavenumber { samples });
        }
        Ok(ModeMax {
            max: best.0,
            bin: best.1,
            wavenumber: ks[best.1],
            at_nyquist: best.1 == ks.len() - 1,
            base: value(self, base)?,
        })
    }

    /// The root of [`PassTheory::mean_square_change`] [-] at `k` [rad/m]: `|z + z_T|` itself
    /// for one vehicle (no square root of a square: its rounding is the norm's).
    ///
    /// # Errors
    /// As [`PassTheory::change`].
    pub fn rms_change(&self, wavenumber: f64) -> Result<f64, TheoryError> {
        if let [_] = self.classes.as_slice() {
            return Ok(self.change(0, wavenumber)?.norm());
        }
        Ok(self.mean_square_change(wavenumber)?.sqrt())
    }
}

/// The hardened law's factor `p_m` [m/N] of passes m = 1..=`passes` on a road settling
/// uniformly under the compression `load` N [N] (the linearisation of the module docs):
/// `p_m = p(1 + S̄_m/s₀)^(−β)`, `S̄_1 = 0`, `S̄_{m+1} = S̄_m + p_m·N`.
pub fn hardened_factors(
    p: f64,
    hardening: &washboard_road::Hardening,
    load: f64,
    passes: usize,
) -> Vec<f64> {
    let mut settled = 0.0;
    (0..passes)
        .map(|_| {
            let pm = p * hardening.factor(settled);
            settled += (pm * load).max(0.0);
            pm
        })
        .collect()
}
