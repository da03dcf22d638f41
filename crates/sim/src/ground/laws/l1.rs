//! `law = "l1"` and `law = "l1-moving"`: ArduPlane's L1 loiter on the
//! circle, about the target estimate (as ArduPlane flies a moving loiter
//! centre) or on the motion relative to the target. The fields are
//! ArduPilot's parameters, named as ArduPilot names them (NAVL1_PERIOD is
//! `navl1_period`), with its defaults and ranges.

use gtt_guidance::{CircleFrame, GuidanceError, L1Law, L1Params, TrackingLaw};
use serde::Deserialize;

use super::LawFactory;
use crate::located::End::Closed;
use crate::scenario::{Guidance, Issues};

/// L1's script parameters; `MOVING` picks the frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct L1Spec<const MOVING: bool> {
    /// NAVL1_PERIOD, s, in [1, 60]; default 17.
    #[serde(default = "period")]
    pub navl1_period: f64,
    /// NAVL1_DAMPING, in [0.6, 1]; default 0.75.
    #[serde(default = "damping")]
    pub navl1_damping: f64,
}

fn period() -> f64 {
    L1Params::DEFAULT_PERIOD_S
}

fn damping() -> f64 {
    L1Params::DEFAULT_DAMPING
}

impl<const MOVING: bool> LawFactory for L1Spec<MOVING> {
    fn check(&self, v: &mut Issues) {
        v.range(
            "navl1_period",
            self.navl1_period,
            Closed(1.0),
            Closed(60.0),
            "s",
        );
        v.range(
            "navl1_damping",
            self.navl1_damping,
            Closed(0.6),
            Closed(1.0),
            "",
        );
    }

    fn build(&self, shared: &Guidance) -> Result<Box<dyn TrackingLaw>, GuidanceError> {
        let frame = CircleFrame::moving_if(MOVING);
        let mut p = L1Params::new(shared.radius_m, shared.direction, frame);
        p.bank_limit_rad = shared.bank_limit_deg.to_radians();
        p.period_s = self.navl1_period;
        p.damping = self.navl1_damping;
        Ok(Box::new(L1Law::new(p)?))
    }
}
