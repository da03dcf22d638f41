//! The onboard knowledge of the target between the ground's estimates:
//! the last estimate flown ahead at its speed and course rates (what a law
//! onboard flies on and the camera is pointed at).

use gtt_guidance::TargetKinematics;

/// The target `k` flown `dt` ahead at its speed and course rates: along
/// the arc its course rate draws (exact for a steady turn), at the mean of
/// its speed over the interval (exact for a steady speed change on a
/// straight), the speed never below zero.
pub fn dead_reckon(k: &TargetKinematics, dt: f64) -> TargetKinematics {
    if dt <= 0.0 {
        return *k;
    }
    let v0 = k.vn_mps.hypot(k.ve_mps);
    let c0 = k.ve_mps.atan2(k.vn_mps);
    let v1 = (v0 + k.speed_rate_mps2 * dt).max(0.0);
    let w = k.course_rate_rps;
    let c1 = c0 + w * dt;
    let vm = 0.5 * (v0 + v1);
    let (dn, de) = if (w * dt).abs() > 1e-9 {
        (
            vm / w * (c1.sin() - c0.sin()),
            vm / w * (c0.cos() - c1.cos()),
        )
    } else {
        (vm * c0.cos() * dt, vm * c0.sin() * dt)
    };
    TargetKinematics {
        n_m: k.n_m + dn,
        e_m: k.e_m + de,
        vn_mps: v1 * c1.cos(),
        ve_mps: v1 * c1.sin(),
        ..*k
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A target in a steady turn, dead-reckoned a quarter of the way
    /// round, lands on its circle: 8 m/s at 6°/s is a 76.4 m radius.
    #[test]
    fn dead_reckoning_follows_a_steady_turn() {
        let (v, w) = (8.0, 6f64.to_radians());
        let r = v / w;
        let k = TargetKinematics {
            n_m: 0.0,
            e_m: 0.0,
            vn_mps: v,
            ve_mps: 0.0,
            speed_rate_mps2: 0.0,
            course_rate_rps: w,
        };
        // At once, and in 10 Hz steps (the onboard computer's): the same
        // point of the circle.
        let once = dead_reckon(&k, 15.0);
        let mut x = k;
        for _ in 0..150 {
            x = dead_reckon(&x, 0.1);
        }
        for p in [once, x] {
            assert!(
                (p.n_m - r).abs() < 1e-6 && (p.e_m - r).abs() < 1e-6,
                "{p:?} R {r:.2}"
            );
            assert!(p.vn_mps.abs() < 1e-9 && (p.ve_mps - v).abs() < 1e-9);
        }
        // Speeding up straight: s = v t + a t²/2.
        let a = dead_reckon(
            &TargetKinematics {
                course_rate_rps: 0.0,
                speed_rate_mps2: 0.5,
                ..k
            },
            4.0,
        );
        assert!(
            (a.n_m - 36.0).abs() < 1e-9 && (a.vn_mps - 10.0).abs() < 1e-9,
            "{a:?}"
        );
        // Never backwards when slowing past zero.
        let stop = dead_reckon(
            &TargetKinematics {
                course_rate_rps: 0.0,
                speed_rate_mps2: -4.0,
                ..k
            },
            4.0,
        );
        assert!(stop.vn_mps >= 0.0);
    }
}
