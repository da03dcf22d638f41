//! The plant, between events: the onboard references applied, then the
//! airframe and its inner loop advanced in the wind.

use super::{Bus, Continuous, RunFailure, Tick};
use crate::plant::{Environment, Plant};

/// The plant stage: the only holder of the plant.
pub struct PlantStage<'a> {
    plant: &'a mut dyn Plant,
}

impl<'a> PlantStage<'a> {
    /// Wraps `plant`; publishes its initial state on `bus`.
    pub fn new(plant: &'a mut dyn Plant, bus: &mut Bus) -> Self {
        plant.command(&bus.onboard.reference);
        bus.aircraft = plant.state();
        Self { plant }
    }

    /// The plant's name.
    pub fn name(&self) -> &'static str {
        self.plant.name()
    }
}

impl Continuous for PlantStage<'_> {
    fn advance(&mut self, _now: Tick, steps: u32, bus: &mut Bus) -> Result<(), RunFailure> {
        self.plant.command(&bus.onboard.reference);
        let env = Environment {
            wind_ned_mps: bus.wind,
        };
        self.plant.advance(steps, &env)?;
        bus.aircraft = self.plant.state();
        Ok(())
    }
}
