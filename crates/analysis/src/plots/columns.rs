//! The log columns the figures draw, each in the unit its figures show
//! (angles in degrees), read off a row of `log.csv`.

use gtt_sim::records::log::LogRow;

const DEG: f64 = 180.0 / std::f64::consts::PI;

/// A time series of the figures, derived from one or a few log columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Column {
    /// Aileron deflection, deg.
    Aileron,
    /// Elevator deflection, deg.
    Elevator,
    /// Rudder deflection, deg.
    Rudder,
    /// The target's true speed, m/s.
    TargetSpeed,
    /// The target's estimated speed, m/s.
    TargetEstSpeed,
    /// The true wind speed, m/s.
    Wind,
    /// The onboard estimate of the wind speed, m/s.
    WindEst,
    /// The cross-track error y₁, m.
    Y1,
    /// The course error ψ̃, deg.
    PsiTilde,
    /// The telemetry-to-command latency, s.
    Latency,
    /// The link up (1) or down (0).
    LinkUp,
    /// The commanded calibrated airspeed, m/s.
    AirspeedCmd,
    /// The calibrated airspeed, m/s.
    Airspeed,
    /// The true airspeed, m/s.
    AirspeedTas,
    /// The commanded bank, deg.
    BankCmd,
    /// The bank, deg.
    Bank,
    /// The distance from the ground station's geolocation of the target
    /// to the target, m.
    GeoError,
    /// The camera's slant range to the target, m.
    CamRange,
    /// The target in the camera's view (1) or not (0).
    CamInView,
}

impl Column {
    /// Every column, read in one pass over the log.
    pub(super) const ALL: [Self; 19] = [
        Self::Aileron,
        Self::Elevator,
        Self::Rudder,
        Self::TargetSpeed,
        Self::TargetEstSpeed,
        Self::Wind,
        Self::WindEst,
        Self::Y1,
        Self::PsiTilde,
        Self::Latency,
        Self::LinkUp,
        Self::AirspeedCmd,
        Self::Airspeed,
        Self::AirspeedTas,
        Self::BankCmd,
        Self::Bank,
        Self::GeoError,
        Self::CamRange,
        Self::CamInView,
    ];

    /// The column's value on `r`, if the row has it.
    pub(super) fn read(self, r: &LogRow) -> Option<f64> {
        match self {
            Self::Aileron => r.aileron_rad.map(|v| v * DEG),
            Self::Elevator => r.elevator_rad.map(|v| v * DEG),
            Self::Rudder => r.rudder_rad.map(|v| v * DEG),
            Self::TargetSpeed => Some(r.target_speed_mps),
            Self::TargetEstSpeed => r.target_est_speed_mps,
            Self::Wind => Some(r.wind_n_mps.hypot(r.wind_e_mps)),
            Self::WindEst => Some(r.wind_est_n_mps.hypot(r.wind_est_e_mps)),
            Self::Y1 => r.y1_m,
            Self::PsiTilde => r.psi_tilde_rad.map(|v| v * DEG),
            Self::Latency => r.link_latency_s,
            Self::LinkUp => Some(f64::from(u8::from(r.link_up))),
            Self::AirspeedCmd => Some(r.airspeed_cmd_mps),
            Self::Airspeed => Some(r.airspeed_cas_mps),
            Self::AirspeedTas => Some(r.airspeed_tas_mps),
            Self::BankCmd => Some(r.bank_cmd_rad * DEG),
            Self::Bank => Some(r.bank_rad * DEG),
            Self::GeoError => Some((r.geo_n_m? - r.target_n_m).hypot(r.geo_e_m? - r.target_e_m)),
            Self::CamRange => r.cam_range_m,
            Self::CamInView => r.cam_in_view.map(f64::from),
        }
    }

    /// The column's place in [`Column::ALL`].
    pub(super) fn index(self) -> usize {
        self as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_column_is_at_its_index() {
        for (i, c) in Column::ALL.iter().enumerate() {
            assert_eq!(c.index(), i, "{c:?}");
        }
    }
}
