//! `law = "npfg"` and `law = "npfg-moving"`: PX4's nonlinear path-following
//! guidance on the loiter circle, about the target estimate (as PX4 flies
//! a moving loiter centre) or on the motion relative to the target. The
//! fields are PX4's parameters, named as PX4 names them (NPFG_PERIOD is
//! `npfg_period`), with PX4's defaults and ranges.

use gtt_guidance::{CircleFrame, GuidanceError, NpfgLaw, NpfgParams, TrackingLaw};
use serde::Deserialize;

use super::LawFactory;
use crate::located::End::Closed;
use crate::scenario::{Guidance, Issues};

/// NPFG's script parameters; `MOVING` picks the frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NpfgSpec<const MOVING: bool> {
    /// NPFG_PERIOD, s, in [1, 100]; default 10.
    #[serde(default = "period")]
    pub npfg_period: f64,
    /// NPFG_DAMPING, in [0.1, 1]; default 0.7.
    #[serde(default = "damping")]
    pub npfg_damping: f64,
    /// NPFG_LB_PERIOD: the period's stability lower bound; default on.
    #[serde(default = "on")]
    pub npfg_lb_period: bool,
    /// NPFG_UB_PERIOD: the period's track-keeping upper bound (with the
    /// lower bound only); default on.
    #[serde(default = "on")]
    pub npfg_ub_period: bool,
    /// NPFG_ROLL_TC, s, in [0, 2]; default 0.5 (0 disables the bounds).
    #[serde(default = "roll_tc")]
    pub npfg_roll_tc: f64,
    /// NPFG_PERIOD_SF, in [1, 10]; default 1.5.
    #[serde(default = "period_sf")]
    pub npfg_period_sf: f64,
}

fn period() -> f64 {
    NpfgParams::DEFAULT_PERIOD_S
}

fn damping() -> f64 {
    NpfgParams::DEFAULT_DAMPING
}

fn on() -> bool {
    true
}

fn roll_tc() -> f64 {
    NpfgParams::DEFAULT_ROLL_TIME_CONST_S
}

fn period_sf() -> f64 {
    NpfgParams::DEFAULT_PERIOD_SAFETY_FACTOR
}

impl<const MOVING: bool> LawFactory for NpfgSpec<MOVING> {
    fn check(&self, v: &mut Issues) {
        v.range(
            "npfg_period",
            self.npfg_period,
            Closed(1.0),
            Closed(100.0),
            "s",
        );
        v.range(
            "npfg_damping",
            self.npfg_damping,
            Closed(0.1),
            Closed(1.0),
            "",
        );
        v.range(
            "npfg_roll_tc",
            self.npfg_roll_tc,
            Closed(0.0),
            Closed(2.0),
            "s",
        );
        v.range(
            "npfg_period_sf",
            self.npfg_period_sf,
            Closed(1.0),
            Closed(10.0),
            "",
        );
    }

    fn build(&self, shared: &Guidance) -> Result<Box<dyn TrackingLaw>, GuidanceError> {
        let frame = CircleFrame::moving_if(MOVING);
        let mut p = NpfgParams::new(shared.radius_m, shared.direction, frame);
        p.bank_limit_rad = shared.bank_limit_deg.to_radians();
        p.period_s = self.npfg_period;
        p.damping = self.npfg_damping;
        p.period_lb = self.npfg_lb_period;
        p.period_ub = self.npfg_ub_period;
        p.roll_time_const_s = self.npfg_roll_tc;
        p.period_safety_factor = self.npfg_period_sf;
        Ok(Box::new(NpfgLaw::new(p)?))
    }
}
