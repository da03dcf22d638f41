//! The air mass: a steady wind plus gust steps.

use crate::scenario::Wind as WindSpec;

/// Wind vector toward which the air moves, NED m/s.
pub type WindNed = [f64; 3];

/// Converts a meteorological wind (speed, direction it blows *from*) to the
/// NED vector of the air's motion.
pub fn from_meteorological(speed_mps: f64, from_deg: f64) -> WindNed {
    let from = from_deg.to_radians();
    [-speed_mps * from.cos(), -speed_mps * from.sin(), 0.0]
}

#[derive(Debug, Clone, PartialEq)]
struct Step {
    start_s: f64,
    end_s: f64,
    wind: WindNed,
}

/// Steady wind plus gust steps, as a function of time.
#[derive(Debug, Clone, PartialEq)]
pub struct WindField {
    steady: WindNed,
    steps: Vec<Step>,
}

impl WindField {
    /// From the script's `[wind]` table.
    pub fn new(spec: &WindSpec) -> Self {
        let steps = spec
            .gust
            .iter()
            .map(|g| {
                let mut w = from_meteorological(g.speed_mps, g.from_deg);
                w[2] = g.down_mps;
                Step {
                    start_s: g.start_s,
                    end_s: g.duration_s.map_or(f64::INFINITY, |d| g.start_s + d),
                    wind: w,
                }
            })
            .collect();
        Self {
            steady: from_meteorological(spec.speed_mps, spec.from_deg),
            steps,
        }
    }

    /// The wind at time `t_s`.
    pub fn at(&self, t_s: f64) -> WindNed {
        let mut w = self.steady;
        for s in &self.steps {
            if t_s >= s.start_s && t_s < s.end_s {
                for (a, b) in w.iter_mut().zip(s.wind) {
                    *a += b;
                }
            }
        }
        w
    }

    /// The times at which the wind changes (gust starts and ends), sorted.
    pub fn change_times(&self) -> Vec<f64> {
        let mut t: Vec<f64> = self
            .steps
            .iter()
            .flat_map(|s| [s.start_s, s.end_s])
            .filter(|t| t.is_finite())
            .collect();
        t.sort_by(f64::total_cmp);
        t.dedup();
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Gust;

    #[test]
    fn meteorological_direction_is_where_wind_comes_from() {
        // A wind from the North blows toward the South.
        let w = from_meteorological(5.0, 0.0);
        assert!((w[0] + 5.0).abs() < 1e-12 && w[1].abs() < 1e-12);
        // From the West (270°) it blows toward the East.
        let w = from_meteorological(3.0, 270.0);
        assert!((w[1] - 3.0).abs() < 1e-12 && w[0].abs() < 1e-9);
    }

    #[test]
    fn gust_steps_add_within_their_window() {
        let field = WindField::new(&WindSpec {
            speed_mps: 2.0,
            from_deg: 180.0,
            gust: vec![Gust {
                start_s: 10.0,
                duration_s: Some(5.0),
                speed_mps: 4.0,
                from_deg: 180.0,
                down_mps: 1.0,
            }],
            turbulence: None,
        });
        assert!((field.at(9.9)[0] - 2.0).abs() < 1e-12);
        assert!((field.at(10.0)[0] - 6.0).abs() < 1e-12);
        assert!((field.at(12.0)[2] - 1.0).abs() < 1e-12);
        assert!((field.at(15.0)[0] - 2.0).abs() < 1e-12);
        assert_eq!(field.change_times(), vec![10.0, 15.0]);
    }
}
