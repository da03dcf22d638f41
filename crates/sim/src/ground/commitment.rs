//! Turn-direction commitment: while the course error ψ̃ is near ±180° the
//! law's turn direction is decided by the sign of an angle that wraps, so
//! on a noisy estimate it flips at every wrap and the aircraft rolls from
//! one bank limit to the other without turning either way (seen after
//! each recovery on a poor link). Committed, the first direction chosen
//! beyond `ENTER` is kept until |ψ̃| falls below `LEAVE`: the turn never
//! reverses at the wrap. `[guidance] turn_commitment = true`.

use gtt_guidance::{GuidanceError, MovingPathLaw, TrackingInput, TrackingLaw, TurnCommand};

/// |ψ̃| beyond which a turn direction is committed to, rad (150°).
pub const ENTER_RAD: f64 = 150.0 * std::f64::consts::PI / 180.0;
/// |ψ̃| below which the commitment is released, rad (120°): the gap is the
/// hysteresis, so that noise about the threshold does not re-decide.
pub const LEAVE_RAD: f64 = 120.0 * std::f64::consts::PI / 180.0;

/// The commitment and the error space it judges ψ̃ in (the moving-path
/// yardstick's, whatever the law).
#[derive(Debug, Clone)]
pub struct TurnCommitment {
    yardstick: MovingPathLaw,
    /// While committed: whether the committed turn is to positive bank.
    committed: Option<bool>,
}

impl TurnCommitment {
    /// Judging ψ̃ with `yardstick`.
    pub fn new(yardstick: MovingPathLaw) -> Self {
        Self {
            yardstick,
            committed: None,
        }
    }

    /// The committed direction (positive bank or not), if any.
    pub fn committed(&self) -> Option<bool> {
        self.committed
    }

    /// `cmd`, the law's answer to `input`, with its turn direction held to
    /// the committed one.
    pub fn apply(&mut self, input: &TrackingInput, mut cmd: TurnCommand) -> TurnCommand {
        let Ok(terms) = self.yardstick.evaluate(input) else {
            return cmd;
        };
        let psi = terms.psi_tilde_rad.abs();
        if psi < LEAVE_RAD {
            self.committed = None;
        } else if psi > ENTER_RAD || self.committed.is_some() {
            let positive = *self.committed.get_or_insert(cmd.bank_cmd_rad >= 0.0);
            if (cmd.bank_cmd_rad >= 0.0) != positive {
                let dir = if positive { 1.0 } else { -1.0 };
                cmd.bank_cmd_rad = dir * cmd.bank_cmd_rad.abs();
                cmd.psidot_cmd_rps = dir * cmd.psidot_cmd_rps.abs();
            }
        }
        cmd
    }
}

/// `law`'s answer to `input`, its turn held to `commitment`'s direction
/// where one is kept: how the ground station and the onboard computer
/// both evaluate the law.
pub fn command(
    law: &dyn TrackingLaw,
    commitment: Option<&mut TurnCommitment>,
    input: &TrackingInput,
) -> Result<TurnCommand, GuidanceError> {
    let result = law.command(input);
    match commitment {
        Some(c) => result.map(|cmd| c.apply(input, cmd)),
        None => result,
    }
}

#[cfg(test)]
mod tests {
    use gtt_guidance::{MovingPathParams, TargetKinematics, TrackingLaw};

    use super::*;

    fn law() -> MovingPathLaw {
        MovingPathLaw::new(MovingPathParams::paper(gtt_guidance::Direction::Ccw)).unwrap()
    }

    /// The UAV on the circle about a still target, its course `course`
    /// (rad) from the circle's tangent.
    fn input(course: f64) -> TrackingInput {
        TrackingInput {
            uav_n_m: -MovingPathParams::paper(gtt_guidance::Direction::Ccw).radius_m,
            uav_e_m: 0.0,
            course_rad: course,
            airspeed_mps: 18.0,
            wind_n_mps: 0.0,
            wind_e_mps: 0.0,
            target: TargetKinematics::default(),
        }
    }

    /// ψ̃ chattering across ±180° (the course estimate's noise at the
    /// wrap): the law alone reverses its turn at every wrap; committed, the
    /// turn keeps its first direction throughout, and is released once
    /// |ψ̃| is back under 120°.
    #[test]
    fn the_turn_never_reverses_at_the_wrap() {
        let law = law();
        // The tangent's course at this point, from ψ̃ = 0 there.
        let tangent = {
            let t = law.evaluate(&input(0.0)).unwrap();
            -t.psi_tilde_rad
        };
        let at_error = |psi: f64| input(tangent + psi);
        let chatter: Vec<f64> = (0..20)
            .map(|k| if k % 2 == 0 { 179f64 } else { -179.0 }.to_radians())
            .collect();
        let signs: Vec<bool> = chatter
            .iter()
            .map(|&p| law.command(&at_error(p)).unwrap().bank_cmd_rad >= 0.0)
            .collect();
        assert!(
            signs.windows(2).any(|w| w[0] != w[1]),
            "the law alone never reversed at the wrap: nothing to test"
        );
        let mut c = TurnCommitment::new(law);
        let committed: Vec<bool> = chatter
            .iter()
            .map(|&p| {
                let i = at_error(p);
                c.apply(&i, law.command(&i).unwrap()).bank_cmd_rad >= 0.0
            })
            .collect();
        assert!(committed.windows(2).all(|w| w[0] == w[1]), "{committed:?}");
        // Between 120° and 150° the commitment holds; below 120° it goes.
        let i = at_error(-135f64.to_radians());
        c.apply(&i, law.command(&i).unwrap());
        assert!(c.committed().is_some());
        let i = at_error(90f64.to_radians());
        let free = law.command(&i).unwrap();
        assert_eq!(
            c.apply(&i, free).bank_cmd_rad.to_bits(),
            free.bank_cmd_rad.to_bits()
        );
        assert!(c.committed().is_none());
    }
}
