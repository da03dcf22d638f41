//! A target known to keep to a road: the estimate put on it.
//!
//! Why: a GPS fix's 2 m of noise across the road is noise the filter
//! must average out, and while it does the estimate's velocity points
//! off the road by the same noise. A car on a known road is on it, so
//! the nearest point of the road is a better position than the filter's
//! and the road's direction a better course. The projection is of the
//! estimate only (the filter runs on its fixes as ever), so a road that is
//! wrong costs no more than its own error (Simon, *Optimal State
//! Estimation*, 2006, §7.5, estimate projection).

use gtt_guidance::TargetKinematics;

use crate::scenario::Target as TargetSpec;
use crate::world::target::{ReplayMotion, TargetError};

/// A road: a polyline of distinct points, north and east, m.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    points: Vec<[f64; 2]>,
}

impl Road {
    /// Through `points` in order (repeats, a car waiting at a spot, are
    /// dropped); `None` without a point.
    pub fn new(points: &[[f64; 2]]) -> Option<Self> {
        let mut distinct: Vec<[f64; 2]> = Vec::with_capacity(points.len());
        for p in points {
            if distinct
                .last()
                .is_none_or(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 1e-9)
            {
                distinct.push(*p);
            }
        }
        (!distinct.is_empty()).then_some(Self { points: distinct })
    }

    /// The road of the script's target when `[target.estimator] road` is
    /// set: its track (read again from its file) or its waypoints from its
    /// start.
    pub fn for_target(spec: &TargetSpec) -> Result<Option<Self>, TargetError> {
        if !spec.estimator.road {
            return Ok(None);
        }
        let points = if let Some(path) = &spec.track_csv {
            ReplayMotion::from_csv(path)?.points()
        } else {
            std::iter::once([spec.north_m, spec.east_m])
                .chain(spec.waypoint.iter().map(|w| [w.north_m, w.east_m]))
                .collect()
        };
        Ok(Self::new(&points))
    }

    /// The nearest point of the road to (n, e) and the road's unit
    /// direction there (none on a one-point road).
    fn nearest(&self, n: f64, e: f64) -> ([f64; 2], Option<[f64; 2]>) {
        let mut best = (f64::INFINITY, self.points[0], None);
        for w in self.points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let len2 = d[0] * d[0] + d[1] * d[1];
            let s = (((n - a[0]) * d[0] + (e - a[1]) * d[1]) / len2).clamp(0.0, 1.0);
            let p = [a[0] + s * d[0], a[1] + s * d[1]];
            let dist = (n - p[0]).hypot(e - p[1]);
            if dist < best.0 {
                let len = len2.sqrt();
                best = (dist, p, Some([d[0] / len, d[1] / len]));
            }
        }
        (best.1, best.2)
    }

    /// `k` on the road: its position the road's nearest point, its
    /// velocity the component along the road there (its speed and course
    /// rates kept: the road's bends are corners the filter sees as turns).
    pub fn project(&self, k: TargetKinematics) -> TargetKinematics {
        let (p, dir) = self.nearest(k.n_m, k.e_m);
        let (vn, ve) = match dir {
            Some(t) => {
                let along = k.vn_mps * t[0] + k.ve_mps * t[1];
                (along * t[0], along * t[1])
            }
            None => (0.0, 0.0),
        };
        TargetKinematics {
            n_m: p[0],
            e_m: p[1],
            vn_mps: vn,
            ve_mps: ve,
            ..k
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On an L-shaped road a point beside the first leg lands on it, its
    /// velocity along it; near the corner, on the nearer leg.
    #[test]
    fn an_estimate_is_put_on_the_nearest_leg() {
        let road =
            Road::new(&[[0.0, 0.0], [100.0, 0.0], [100.0, 0.0], [100.0, 100.0]]).expect("a road");
        let k = TargetKinematics {
            n_m: 40.0,
            e_m: 3.0,
            vn_mps: 8.0,
            ve_mps: 1.0,
            speed_rate_mps2: 0.2,
            course_rate_rps: 0.01,
        };
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        let on = road.project(k);
        assert!(close(on.n_m, 40.0) && close(on.e_m, 0.0), "{on:?}");
        assert!(close(on.vn_mps, 8.0) && close(on.ve_mps, 0.0), "{on:?}");
        assert!(close(on.speed_rate_mps2, 0.2) && close(on.course_rate_rps, 0.01));
        let corner = road.project(TargetKinematics {
            n_m: 104.0,
            e_m: 30.0,
            ..k
        });
        assert!(
            close(corner.n_m, 100.0) && close(corner.e_m, 30.0),
            "{corner:?}"
        );
        assert!(
            close(corner.vn_mps, 0.0) && close(corner.ve_mps, 1.0),
            "{corner:?}"
        );
    }
}
