//! Vehicle parameters (plain data, SI units).

use crate::ContactMode;

/// One suspension element between body and road:
/// `F = c·x + c₃·x³ + d·(w + ζ|w|) + R·sgn(w)` with `x = y − u`, `w = ẏ − u̇`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Suspension {
    /// Linear stiffness c [N/m].
    pub stiffness: f64,
    /// Linear damping d [N s/m].
    pub damping: f64,
    /// Bilinear damping ratio ζ [-]: the damper force is `d·(w + ζ|w|)`.
    pub bilinear: f64,
    /// Coulomb friction force R [N] (seal friction), with sticking at `w = 0`.
    pub friction: f64,
    /// Cubic (progressive) stiffness c₃ [N/m³]; 0 for the paper's linear spring.
    pub cubic_stiffness: f64,
}

impl Suspension {
    /// A linear spring–damper (ζ = 0, R = 0, c₃ = 0).
    pub fn linear(stiffness: f64, damping: f64) -> Self {
        Self {
            stiffness,
            damping,
            bilinear: 0.0,
            friction: 0.0,
            cubic_stiffness: 0.0,
        }
    }

    /// True when the element is linear (no bilinear part, friction or cubic term).
    pub fn is_linear(&self) -> bool {
        self.bilinear == 0.0 && self.friction == 0.0 && self.cubic_stiffness == 0.0
    }

    /// Spring force `c·x + c₃·x³` [N] at deflection `x = y − u` [m].
    pub fn spring_force(&self, deflection: f64) -> f64 {
        self.stiffness * deflection + self.cubic_stiffness * deflection.powi(3)
    }

    /// Damper force `d·(w + ζ|w|)` [N] at relative velocity `w = ẏ − u̇` [m/s].
    pub fn damper_force(&self, relative_velocity: f64) -> f64 {
        self.damping * (relative_velocity + self.bilinear * relative_velocity.abs())
    }

    /// Damping coefficient `d(1 + sζ)` [N s/m] of the slip branch with sign `s = ±1`.
    pub fn slip_damping(&self, sign: f64) -> f64 {
        self.damping * (1.0 + sign * self.bilinear)
    }

    /// Force [N] of the law in slip mode `mode` (stick counts as the positive branch): spring
    /// `c x + c₃ x³`, damper `d(w + sζ w)` and friction `s R` with the mode's sign `s` — the
    /// mode's smooth law, also where `w` has already left the mode's region (integrators
    /// evaluate it there within a step). This is the one place the element law is written; the
    /// exact path uses [`Suspension::slip_damping`] and the friction `s R` of it.
    #[inline]
    pub fn mode_force(&self, mode: ContactMode, deflection: f64, relative_velocity: f64) -> f64 {
        let sign = if mode == ContactMode::SlipNegative {
            -1.0
        } else {
            1.0
        };
        let w = relative_velocity;
        self.spring_force(deflection)
            + self.damping * (w + self.bilinear * sign * w)
            + sign * self.friction
    }

    /// Total force [N] while slipping (`w ≠ 0`): spring + damper + `R·sgn(w)`
    /// ([`Suspension::mode_force`] of the mode `sgn(w)`). At `w = 0` the friction force is not
    /// determined by the law (it sticks); this returns spring + damper only there.
    pub fn slip_force(&self, deflection: f64, relative_velocity: f64) -> f64 {
        if relative_velocity > 0.0 {
            self.mode_force(ContactMode::SlipPositive, deflection, relative_velocity)
        } else if relative_velocity < 0.0 {
            self.mode_force(ContactMode::SlipNegative, deflection, relative_velocity)
        } else {
            self.spring_force(deflection) + self.damper_force(relative_velocity)
        }
    }
}

/// The quarter car of the paper's §3: one mass on one suspension element, `m ÿ = −F`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCar {
    /// Sprung mass m [kg].
    pub mass: f64,
    /// The suspension element.
    pub suspension: Suspension,
}

impl QuarterCar {
    /// Natural angular frequency `ω0 = √(c/m)` [rad/s].
    pub fn natural_frequency(&self) -> f64 {
        (self.suspension.stiffness / self.mass).sqrt()
    }
}

/// One axle of the half car: its distance from the centre of gravity and its suspension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axle {
    /// Distance s [m] from the centre of gravity (positive; front ahead, rear behind).
    pub distance: f64,
    /// The suspension element of this axle.
    pub suspension: Suspension,
}

/// The pitch-plane half car of the paper's §2 (Fig. 1): heave z and pitch θ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfCar {
    /// Body mass m [kg].
    pub mass: f64,
    /// Pitch moment of inertia J [kg m²] about the centre of gravity.
    pub inertia: f64,
    /// Front axle, at `+s_f` ahead of the centre of gravity.
    pub front: Axle,
    /// Rear axle, at `−s_r` behind the centre of gravity.
    pub rear: Axle,
}

impl HalfCar {
    /// Wheelbase `L = s_f + s_r` [m].
    pub fn wheelbase(&self) -> f64 {
        self.front.distance + self.rear.distance
    }
}

/// A tyre: a linear spring–damper between the wheel and the road, `N_t = c_t δ + d_t δ̇` with the
/// tyre compression δ [m] measured from the static equilibrium (dynamic part; see
/// [`WheeledQuarterCar`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tyre {
    /// Radial stiffness c_t [N/m] (> 0).
    pub stiffness: f64,
    /// Radial damping d_t [N s/m] (≥ 0; 0 for the usual undamped tyre).
    pub damping: f64,
}

/// An unsprung mass (wheel, hub, brake, axle share) on its tyre.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wheel {
    /// Unsprung mass m_u [kg] (> 0).
    pub mass: f64,
    /// The tyre between the wheel and the road.
    pub tyre: Tyre,
}

/// The two-mass quarter car: the body (`body.mass` is the sprung mass m_s) on the suspension
/// `body.suspension`, which acts between the body and the wheel; the wheel (m_u) on the tyre,
/// which alone loads the road. Coordinates: body `y_s`, wheel `y_u` [m], both from static
/// equilibrium, positive up; `m_s ÿ_s = −F(y_s − y_u, ẏ_s − ẏ_u)`,
/// `m_u ÿ_u = F − F_t` with the tyre's dynamic force `F_t = c_t (y_u − u) + d_t (ẏ_u − u̇)`
/// (tension positive, as the suspension's `F`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheeledQuarterCar {
    /// The sprung body and the suspension between body and wheel.
    pub body: QuarterCar,
    /// The unsprung wheel and its tyre.
    pub wheel: Wheel,
}

impl WheeledQuarterCar {
    /// Total mass `m_s + m_u` [kg] (the static load is this times g).
    pub fn total_mass(&self) -> f64 {
        self.body.mass + self.wheel.mass
    }
}

/// The pitch-plane half car with a wheel and tyre on each axle: the body (heave z, pitch θ,
/// `body.mass`/`body.inertia` sprung), each axle's suspension between the body point and its
/// wheel, each tyre between its wheel and the road (4 degrees of freedom).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheeledHalfCar {
    /// The sprung body with its two axles' suspensions and distances.
    pub body: HalfCar,
    /// The front wheel (at `+s_f`).
    pub front_wheel: Wheel,
    /// The rear wheel (at `−s_r`).
    pub rear_wheel: Wheel,
}

/// How the wheel (or, for the lumped model, the suspension's road end) meets the road.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "snake_case")]
pub enum ContactLaw {
    /// The total contact force (static load plus dynamic force) can only push: where it would
    /// fall below zero the wheel lifts off and flies until it meets the road again.
    #[default]
    Unilateral,
    /// The paper's glued contact: the road can pull the wheel (negative total force allowed).
    Bilateral,
}
