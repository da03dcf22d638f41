//! What every tracking law consumes and produces: the seam that lets the
//! runner swap the seed's law for a rival without knowing either.

use crate::error::{GuidanceError, finite, positive};

/// Standard gravity, m/s², used by the coordinated-turn relation (Eq. 46).
pub const STANDARD_GRAVITY_MPS2: f64 = 9.80665;

/// Orbit direction seen from above, in the NED frame.
///
/// `Cw` (clockwise, the circle's centre on the UAV's right) is +1; `Ccw` is
/// −1. The sign is the `d` of the law's equations (docs/design.md, 'The
/// law') and enters the signed curvature κ = d/R.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Direction {
    /// Clockwise seen from above: turning right, centre on the right.
    Cw,
    /// Counter-clockwise seen from above: turning left, centre on the left.
    Ccw,
}

impl Direction {
    /// +1 for `Cw`, −1 for `Ccw`.
    #[inline]
    pub fn sign(self) -> f64 {
        match self {
            Direction::Cw => 1.0,
            Direction::Ccw => -1.0,
        }
    }

    /// `"cw"` or `"ccw"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Direction::Cw => "cw",
            Direction::Ccw => "ccw",
        }
    }
}

/// The ground target's kinematic state, as the law needs it (seed Eq. 26).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TargetKinematics {
    /// North position, m.
    pub n_m: f64,
    /// East position, m.
    pub e_m: f64,
    /// North velocity v_x, m/s.
    pub vn_mps: f64,
    /// East velocity v_y, m/s.
    pub ve_mps: f64,
    /// Rate of the target's speed v̇_r, m/s².
    pub speed_rate_mps2: f64,
    /// Rate of the target's course ψ̇_r, rad/s.
    pub course_rate_rps: f64,
}

/// One evaluation's inputs: what a ground station (or a flight computer)
/// knows about the UAV, the air mass and the target.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrackingInput {
    /// UAV north position x, m.
    pub uav_n_m: f64,
    /// UAV east position y, m.
    pub uav_e_m: f64,
    /// UAV course ψ (direction of the ground velocity, from North toward
    /// East), rad.
    pub course_rad: f64,
    /// UAV airspeed U₀, m/s (> 0).
    pub airspeed_mps: f64,
    /// Wind toward North w_x, m/s.
    pub wind_n_mps: f64,
    /// Wind toward East w_y, m/s.
    pub wind_e_mps: f64,
    /// The target.
    pub target: TargetKinematics,
}

impl TrackingInput {
    /// Rejects non-finite fields, a non-positive airspeed, and fields
    /// outside the laws' numeric domain ([`crate::domain`]), naming them
    /// all.
    pub fn validate(&self) -> Result<(), GuidanceError> {
        finite("x_m", self.uav_n_m)?;
        finite("y_m", self.uav_e_m)?;
        finite("course_rad", self.course_rad)?;
        positive("airspeed_mps", self.airspeed_mps)?;
        finite("wind_n_mps", self.wind_n_mps)?;
        finite("wind_e_mps", self.wind_e_mps)?;
        finite("target_n_m", self.target.n_m)?;
        finite("target_e_m", self.target.e_m)?;
        finite("target_vn_mps", self.target.vn_mps)?;
        finite("target_ve_mps", self.target.ve_mps)?;
        finite("target_accel_mps2", self.target.speed_rate_mps2)?;
        finite("target_course_rate_rps", self.target.course_rate_rps)?;
        use crate::domain::Fields;
        let mut out = Fields::NONE;
        out.check("x_m", self.uav_n_m);
        out.check("y_m", self.uav_e_m);
        out.check("course_rad", self.course_rad);
        out.check("airspeed_mps", self.airspeed_mps);
        out.check("wind_n_mps", self.wind_n_mps);
        out.check("wind_e_mps", self.wind_e_mps);
        out.check("target_n_m", self.target.n_m);
        out.check("target_e_m", self.target.e_m);
        out.check("target_vn_mps", self.target.vn_mps);
        out.check("target_ve_mps", self.target.ve_mps);
        out.check("target_accel_mps2", self.target.speed_rate_mps2);
        out.check("target_course_rate_rps", self.target.course_rate_rps);
        out.into_result()
    }
}

/// A set of guards: the places where a law left its nominal formula to stay
/// finite and bounded. Empty in nominal operation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Guards(u8);

/// One guard of [`Guards`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Guard {
    /// The UAV is (nearly) over the circle's centre: ψ_sf is undefined, so
    /// the law steers radially outward along the current course.
    OverTarget,
    /// The target's speed along the path normal reaches the ground speed
    /// (|v_n| ≥ V_t): asin in Eq. 25 is clamped, S is floored.
    TargetOutruns,
    /// 1 + Γ (Eq. 43's denominator) is near zero or negative: floored.
    GammaSingular,
    /// The ground-speed model gives V_t too small to steer (wind as strong
    /// as the airspeed): V_t is floored.
    GroundSpeed,
}

impl Guard {
    /// Every guard, in a stable order (the order of log and summary output).
    pub const ALL: [Guard; 4] = [
        Guard::OverTarget,
        Guard::TargetOutruns,
        Guard::GammaSingular,
        Guard::GroundSpeed,
    ];

    /// Stable kebab-case name, used in logs and summaries.
    pub fn name(self) -> &'static str {
        match self {
            Guard::OverTarget => "over-target",
            Guard::TargetOutruns => "target-outruns",
            Guard::GammaSingular => "gamma-singular",
            Guard::GroundSpeed => "ground-speed",
        }
    }

    const fn bit(self) -> u8 {
        match self {
            Guard::OverTarget => 1,
            Guard::TargetOutruns => 2,
            Guard::GammaSingular => 4,
            Guard::GroundSpeed => 8,
        }
    }
}

impl Guards {
    /// No guard acted.
    pub const NONE: Guards = Guards(0);

    /// Adds a guard to the set.
    #[inline]
    pub fn insert(&mut self, g: Guard) {
        self.0 |= g.bit();
    }

    /// Whether `g` acted.
    #[inline]
    pub fn contains(self, g: Guard) -> bool {
        self.0 & g.bit() != 0
    }

    /// Whether no guard acted.
    #[inline]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The guards that acted, in [`Guard::ALL`] order.
    pub fn iter(self) -> impl Iterator<Item = Guard> {
        Guard::ALL.into_iter().filter(move |g| self.contains(*g))
    }
}

impl Guard {
    /// The guard called `name` ([`Guard::name`]).
    pub fn from_name(name: &str) -> Option<Guard> {
        Guard::ALL.into_iter().find(|g| g.name() == name)
    }
}

impl core::str::FromStr for Guards {
    type Err = GuidanceError;

    /// Parses the [`Display`](core::fmt::Display) form: `none`, or names
    /// joined by `+`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let mut out = Guards::NONE;
        if s == "none" {
            return Ok(out);
        }
        for name in s.split('+') {
            match Guard::from_name(name) {
                Some(g) => out.insert(g),
                None => {
                    return Err(GuidanceError::Unknown {
                        what: "guard",
                        expected: "none, or over-target, target-outruns, gamma-singular, ground-speed joined by +",
                    });
                }
            }
        }
        Ok(out)
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for Guards {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for Guards {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Guards;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("`none` or guard names joined by `+`")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Guards, E> {
                v.parse()
                    .map_err(|_| E::invalid_value(serde::de::Unexpected::Str(v), &self))
            }
        }
        d.deserialize_str(V)
    }
}

impl core::fmt::Display for Guards {
    /// `none`, or the guards' names joined by `+` (e.g.
    /// `target-outruns+gamma-singular`).
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.is_empty() {
            return f.write_str("none");
        }
        for (i, g) in self.iter().enumerate() {
            if i > 0 {
                f.write_str("+")?;
            }
            f.write_str(g.name())?;
        }
        Ok(())
    }
}

/// What a law asks of the inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnCommand {
    /// Commanded course rate before the bank limit, rad/s.
    pub psidot_cmd_rps: f64,
    /// Bank reference for the inner loop, rad, within the law's bank limit.
    pub bank_cmd_rad: f64,
    /// Whether the bank limit clipped the coordinated-turn bank.
    pub bank_saturated: bool,
    /// Guards that acted in this evaluation.
    pub guards: Guards,
}

/// A ground target tracking law: state in, bank reference out.
///
/// Implementations are pure: the same input gives the same command, and an
/// evaluation neither allocates nor panics.
pub trait TrackingLaw {
    /// Short stable name (`"moving-path"`, …).
    fn name(&self) -> &'static str;

    /// Evaluates the law once.
    fn command(&self, input: &TrackingInput) -> Result<TurnCommand, GuidanceError>;
}

/// Checks a bank limit: finite and in (0, π/2).
pub(crate) fn check_bank_limit(bank_limit_rad: f64) -> Result<f64, GuidanceError> {
    finite("bank_limit_rad", bank_limit_rad)?;
    if bank_limit_rad > 0.0 && bank_limit_rad < core::f64::consts::FRAC_PI_2 {
        Ok(bank_limit_rad)
    } else {
        Err(GuidanceError::OutOfRange {
            field: "bank_limit_rad",
            value: bank_limit_rad,
            range: "(0, π/2)",
        })
    }
}
