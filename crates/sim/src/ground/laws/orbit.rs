//! `law = "orbit"`: Beard and McLain's orbit follower, re-centred on the
//! target every evaluation.

use gtt_guidance::{GuidanceError, OrbitFollower, OrbitParams, TrackingLaw};
use serde::Deserialize;

use super::{LawFactory, check_k_course};
use crate::located::End::{Closed, Open};
use crate::scenario::{Guidance, Issues};

/// The orbit follower's script parameters.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrbitSpec {
    /// Course-error gain, 1/s, in (0, 5]; default 0.3.
    #[serde(default = "k_course")]
    pub k_course_rps: f64,
    /// Transition gain k_orbit, in (0, 20]; default 2.
    #[serde(default = "k_orbit")]
    pub k_orbit: f64,
}

fn k_course() -> f64 {
    OrbitParams::DEFAULT_K_COURSE_RPS
}

fn k_orbit() -> f64 {
    OrbitParams::DEFAULT_K_ORBIT
}

impl LawFactory for OrbitSpec {
    fn check(&self, v: &mut Issues) {
        check_k_course(v, self.k_course_rps);
        v.range("k_orbit", self.k_orbit, Open(0.0), Closed(20.0), "");
    }

    fn build(&self, shared: &Guidance) -> Result<Box<dyn TrackingLaw>, GuidanceError> {
        let mut p = OrbitParams::new(shared.radius_m, shared.direction);
        p.bank_limit_rad = shared.bank_limit_deg.to_radians();
        p.k_course_rps = self.k_course_rps;
        p.k_orbit = self.k_orbit;
        Ok(Box::new(OrbitFollower::new(p)?))
    }
}
