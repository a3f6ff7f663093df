//! Vehicle parameters (plain data, SI units).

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

    /// Total force [N] while slipping (`w ≠ 0`): spring + damper + `R·sgn(w)`.
    /// At `w = 0` the friction force is not determined by the law (it sticks); this returns
    /// spring + damper only there.
    pub fn slip_force(&self, deflection: f64, relative_velocity: f64) -> f64 {
        let friction = if relative_velocity > 0.0 {
            self.friction
        } else if relative_velocity < 0.0 {
            -self.friction
        } else {
            0.0
        };
        self.spring_force(deflection) + self.damper_force(relative_velocity) + friction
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
