//! The two forms in which the autopilots' loiter laws (NPFG, L1) fly a
//! moving target: the frame the law sees the motion in.
//!
//! Neither PX4 nor ArduPlane has a moving-circle mode: both orbit a fixed
//! centre, and their follow modes move that centre. [`CircleFrame::Loiter`]
//! is that: at every evaluation the circle's centre is put at the target
//! estimate and the law runs on the ground velocity and the wind, unaware
//! that the centre moves. [`CircleFrame::Moving`] applies the same law to
//! the motion relative to the target (the seed's idea): the UAV's position
//! and velocity relative to the target, and the wind relative to the
//! target, w − v_r. With a target of constant velocity the air velocity is
//! unchanged by that change of frame (v_g − v_r − (w − v_r) = v_g − w) and
//! so is the UAV's acceleration: a law that commands an acceleration in the
//! air mass (NPFG) is exact in the target's frame, where the target's
//! velocity acts as a wind. Neither form uses the target's acceleration.

use crate::law::{Guard, Guards, TrackingInput};
use crate::steer::guarded_ground_speed;
use crate::vec2::V2;

/// The frame a loiter law sees the motion in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum CircleFrame {
    /// As the autopilots fly it: a loiter about the target estimate, on the
    /// ground velocity and the wind.
    #[default]
    Loiter,
    /// The law applied to the motion relative to the target.
    Moving,
}

impl CircleFrame {
    /// `Moving` when `moving`, else `Loiter`: the form a registered law's
    /// name chooses (`l1-moving` against `l1`).
    pub const fn moving_if(moving: bool) -> Self {
        if moving {
            CircleFrame::Moving
        } else {
            CircleFrame::Loiter
        }
    }

    /// The guard a loiter law raises when the speed it steers with is too
    /// low to steer by: the ground speed about a loiter centre, or, in the
    /// target's frame, the speed relative to a target that outruns the UAV.
    pub const fn slow_guard(self) -> Guard {
        match self {
            CircleFrame::Loiter => Guard::GroundSpeed,
            CircleFrame::Moving => Guard::TargetOutruns,
        }
    }
}

/// The kinematics a loiter law consumes, in its frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameKinematics {
    /// UAV position relative to the circle's centre (the target), m.
    pub pos: V2,
    /// UAV ground velocity in the frame, m/s.
    pub ground_vel: V2,
    /// Wind in the frame, m/s.
    pub wind: V2,
}

impl FrameKinematics {
    /// The input's kinematics in `frame`. The ground velocity is the wind
    /// triangle's along the course ([`guarded_ground_speed`], which inserts
    /// its guard where the triangle has no solution).
    pub fn of(input: &TrackingInput, frame: CircleFrame, guards: &mut Guards) -> Self {
        let v_g = guarded_ground_speed(input, guards);
        let pos = V2::new(
            input.uav_n_m - input.target.n_m,
            input.uav_e_m - input.target.e_m,
        );
        let ground_vel = V2::from_angle(input.course_rad).scale(v_g);
        let wind = V2::new(input.wind_n_mps, input.wind_e_mps);
        match frame {
            CircleFrame::Loiter => Self {
                pos,
                ground_vel,
                wind,
            },
            CircleFrame::Moving => {
                let v_r = V2::new(input.target.vn_mps, input.target.ve_mps);
                Self {
                    pos,
                    ground_vel: ground_vel - v_r,
                    wind: wind - v_r,
                }
            }
        }
    }
}
