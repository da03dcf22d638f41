//! `law = "lgvf"`: the Lyapunov guidance vector field (Frew, Lawrence and
//! Morris, JGCD 2008) with target-velocity feed-forward.

use gtt_guidance::{GuidanceError, LgvfLaw, LgvfParams, TrackingLaw};
use serde::Deserialize;

use super::{LawFactory, check_k_course};
use crate::scenario::{Guidance, Issues};

/// The vector field's script parameters.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LgvfSpec {
    /// Course-error gain, 1/s, in (0, 5]; default 0.25 (the seed law's g₁).
    #[serde(default = "k_course")]
    pub k_course_rps: f64,
}

fn k_course() -> f64 {
    LgvfParams::DEFAULT_K_COURSE_RPS
}

impl LawFactory for LgvfSpec {
    fn check(&self, v: &mut Issues) {
        check_k_course(v, self.k_course_rps);
    }

    fn build(&self, shared: &Guidance) -> Result<Box<dyn TrackingLaw>, GuidanceError> {
        let mut p = LgvfParams::new(shared.radius_m, shared.direction);
        p.bank_limit_rad = shared.bank_limit_deg.to_radians();
        p.k_course_rps = self.k_course_rps;
        Ok(Box::new(LgvfLaw::new(p)?))
    }
}
