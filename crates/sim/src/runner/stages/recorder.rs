//! The log: one row per log tick, read off the board.

use std::rc::Rc;

use crate::aircraft::watchdog::WatchdogState;
use crate::records::log::{LogRow, LogSink};
use crate::runner::board::Board;
use crate::runner::clock::{Clock, Tick, Timer};
use crate::runner::failure::RunFailure;
use crate::runner::stage::Observer;
use crate::runner::yardstick::Yardstick;

/// Writes log rows.
pub struct Recorder<'a> {
    sink: &'a mut dyn LogSink,
    metric: Rc<Yardstick>,
    tick: Timer,
    row: LogRow,
}

impl<'a> Recorder<'a> {
    /// Logs into `sink` at `rate_hz`.
    pub fn new(
        sink: &'a mut dyn LogSink,
        metric: Rc<Yardstick>,
        rate_hz: f64,
        clock: Clock,
    ) -> Self {
        Self {
            sink,
            metric,
            tick: Timer::at_rate(clock, rate_hz),
            row: LogRow::default(),
        }
    }

    fn fill(&mut self, now: Tick, board: &Board) {
        let p = &board.aircraft;
        let o = &board.onboard;
        let truth = &board.target.state;
        let errors = self.metric.at(now, board);
        let est = board.law_target();
        let command = board.latest_command();
        let r = &mut self.row;
        r.t_s = board.t_s;
        r.uav_n_m = p.n_m;
        r.uav_e_m = p.e_m;
        r.uav_lat_deg = p.lat_deg;
        r.uav_lon_deg = p.lon_deg;
        r.alt_m = p.alt_m;
        r.course_rad = p.course_rad;
        r.heading_rad = p.heading_rad;
        r.airspeed_cas_mps = p.cas_mps;
        r.airspeed_tas_mps = p.tas_mps;
        r.ground_speed_mps = p.ground_speed_mps;
        r.bank_rad = p.bank_rad;
        r.bank_cmd_rad = o.reference.bank_rad;
        r.airspeed_cmd_mps = o.reference.airspeed_mps;
        r.altitude_cmd_m = o.reference.altitude_m;
        r.target_n_m = truth.n_m;
        r.target_e_m = truth.e_m;
        r.target_speed_mps = truth.speed_mps;
        r.target_course_rad = truth.course_rad;
        // The air mass as the plant flew in it (with its turbulence),
        // else the scripted wind it was given.
        let wind = p.air_mass_ne_mps.unwrap_or([board.wind[0], board.wind[1]]);
        r.wind_n_mps = wind[0];
        r.wind_e_mps = wind[1];
        r.y1_m = errors.map(|e| e.0);
        r.psi_tilde_rad = errors.map(|e| e.1);
        r.link_latency_s = o.applied_latency_s;
        r.link_up = o.watchdog == WatchdogState::Normal;
        r.watchdog_state = o.watchdog;
        r.guard = command.map(|c| c.guards).unwrap_or_default();
        r.set_surfaces(p.surfaces);
        r.target_leg = truth.leg;
        r.wind_est_n_mps = o.wind_est_ne_mps[0];
        r.wind_est_e_mps = o.wind_est_ne_mps[1];
        r.target_est_n_m = est.map(|t| t.n_m);
        r.target_est_e_m = est.map(|t| t.e_m);
        r.target_est_speed_mps = est.map(|t| t.vn_mps.hypot(t.ve_mps));
        r.target_est_course_rad = est.map(|t| t.ve_mps.atan2(t.vn_mps));
        r.psidot_cmd_rps = command.map(|c| c.psidot_cmd_rps);
        r.bank_saturated = o.saturated();
        let frame = board.camera.frame;
        r.cam_in_view = frame.map(|f| u8::from(f.view.in_view));
        r.cam_u_px = frame.and_then(|f| f.view.pixel).map(|p| p[0]);
        r.cam_v_px = frame.and_then(|f| f.view.pixel).map(|p| p[1]);
        r.cam_pan_rad = frame.map(|f| f.gimbal.pan_rad);
        r.cam_tilt_rad = frame.map(|f| f.gimbal.tilt_rad);
        r.cam_range_m = frame.map(|f| f.view.slant_range_m);
        let geo = board.ground.track.located(board.t_s);
        r.geo_n_m = geo.map(|k| k.n_m);
        r.geo_e_m = geo.map(|k| k.e_m);
    }
}

impl Observer for Recorder<'_> {
    fn due(&self, now: Tick) -> bool {
        self.tick.due(now)
    }

    fn observe(&mut self, now: Tick, board: &Board) -> Result<(), RunFailure> {
        self.tick.fire();
        self.fill(now, board);
        self.sink.record(&self.row)?;
        Ok(())
    }

    fn next(&self, now: Tick) -> Option<Tick> {
        self.tick.next_after(now)
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.sink.flush()
    }
}
