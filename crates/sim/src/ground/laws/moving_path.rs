//! `law = "moving-path"`: the seed's law (Oliveira & Encarnação, Eq. 43).

use gtt_guidance::law::STANDARD_GRAVITY_MPS2;
use gtt_guidance::{
    GroundSpeedModel, GuidanceError, MovingPathLaw, MovingPathParams, TrackingLaw, TurnConversion,
};
use serde::Deserialize;

use super::LawFactory;
use crate::located::End::{Closed, Open};
use crate::scenario::{Guidance, Issues};

/// The moving-path law's script parameters.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MovingPathSpec {
    /// g₁, 1/s, in (0, 10]; default 0.25 (see the guidance crate's docs).
    #[serde(default = "g1")]
    pub g1: f64,
    /// g₂, 1/m², in (0, 1]; default 3e-5.
    #[serde(default = "g2")]
    pub g2: f64,
    /// `seed` (V_t = U₀ + W_t, default) or `wind-triangle`.
    #[serde(default)]
    pub ground_speed: GroundSpeedModel,
    /// Course rate to bank: `seed` (Eq. 46 on the course rate, default) or
    /// `heading-rate` (the heading rate that achieves the course rate in
    /// wind).
    #[serde(default)]
    pub turn: TurnConversion,
}

fn g1() -> f64 {
    MovingPathParams::DEFAULT_G1
}

fn g2() -> f64 {
    MovingPathParams::DEFAULT_G2
}

impl Default for MovingPathSpec {
    fn default() -> Self {
        Self {
            g1: g1(),
            g2: g2(),
            ground_speed: GroundSpeedModel::default(),
            turn: TurnConversion::default(),
        }
    }
}

impl MovingPathSpec {
    /// The guidance crate's parameters for a script's `[guidance]`.
    pub fn params(&self, shared: &Guidance) -> MovingPathParams {
        MovingPathParams {
            radius_m: shared.radius_m,
            direction: shared.direction,
            g1: self.g1,
            g2: self.g2,
            bank_limit_rad: shared.bank_limit_deg.to_radians(),
            ground_speed: self.ground_speed,
            turn: self.turn,
            gravity_mps2: STANDARD_GRAVITY_MPS2,
        }
    }
}

impl LawFactory for MovingPathSpec {
    fn check(&self, v: &mut Issues) {
        v.range("g1", self.g1, Open(0.0), Closed(10.0), "1/s");
        v.range("g2", self.g2, Open(0.0), Closed(1.0), "1/m²");
    }

    fn build(&self, shared: &Guidance) -> Result<Box<dyn TrackingLaw>, GuidanceError> {
        Ok(Box::new(MovingPathLaw::new(self.params(shared))?))
    }

    fn yardstick_ground_speed(&self) -> GroundSpeedModel {
        self.ground_speed
    }
}
