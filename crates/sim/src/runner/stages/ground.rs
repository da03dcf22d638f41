//! The ground station: the law, evaluated for every telemetry packet that
//! arrives, on the target estimate predicted to that instant and the
//! telemetry's true airspeed; every packet is answered, so that the link's
//! health is visible onboard even before the target estimate exists.

use gtt_guidance::TrackingLaw;

use super::{Bus, RunFailure, Stage, Tick};
use crate::runner::bus::CommandPacket;

/// The ground station.
pub struct GroundStation {
    law: Box<dyn TrackingLaw>,
    seq: u64,
}

impl GroundStation {
    /// Runs `law`.
    pub fn new(law: Box<dyn TrackingLaw>) -> Self {
        Self { law, seq: 0 }
    }
}

impl Stage for GroundStation {
    fn due(&self, _now: Tick, bus: &Bus) -> bool {
        !bus.ground_inbox.is_empty()
    }

    fn run(&mut self, _now: Tick, bus: &mut Bus) -> Result<(), RunFailure> {
        for pkt in std::mem::take(&mut bus.ground_inbox) {
            if let Some(target) = bus.estimator.estimate(bus.t_s, &bus.target) {
                let input = pkt.state.tracking_input(pkt.wind_est_ne_mps, target);
                // Inputs are finite by construction; an error keeps the last
                // command (and is counted as a guard of its own).
                let g = &mut bus.ground;
                match self.law.command(&input) {
                    Ok(c) => {
                        g.command = Some(c);
                        g.evaluations += 1;
                        for guard in c.guards.iter() {
                            *g.guards.entry(guard.name().to_owned()).or_default() += 1;
                        }
                    }
                    Err(_) => *g.guards.entry("law-error".to_owned()).or_default() += 1,
                }
            }
            self.seq += 1;
            bus.uplink_outbox.push(CommandPacket {
                seq: self.seq,
                telemetry_sample_s: pkt.sample_s,
                cmd: bus.ground.command.unwrap_or(gtt_guidance::TurnCommand {
                    psidot_cmd_rps: 0.0,
                    bank_cmd_rad: 0.0,
                    bank_saturated: false,
                    guards: Default::default(),
                }),
            });
        }
        Ok(())
    }

    fn next(&self, _now: Tick) -> Option<Tick> {
        None
    }
}
