//! Wrapped angles (ψ̃ in (−180°, 180°]) drawn without the jumps across
//! the panel where they wrap.

/// `points` cut into runs that each stay on one side of a wrap: a jump of
/// more than half the period between neighbours is a wrap, not motion.
pub(super) fn unwrapped_runs(points: &[(f64, f64)], period: Option<f64>) -> Vec<&[(f64, f64)]> {
    let Some(p) = period else {
        return vec![points];
    };
    let mut runs = Vec::new();
    let mut start = 0;
    for i in 1..points.len() {
        if (points[i].1 - points[i - 1].1).abs() > 0.5 * p {
            runs.push(&points[start..i]);
            start = i;
        }
    }
    runs.push(&points[start..]);
    runs.retain(|r| !r.is_empty());
    runs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_wrapped_angle_is_cut_at_its_wraps_only() {
        let pts = [
            (0.0, 170.0),
            (1.0, 179.0),
            (2.0, -179.0),
            (3.0, -170.0),
            (4.0, 10.0),
        ];
        let runs = unwrapped_runs(&pts, Some(360.0));
        assert_eq!(runs.len(), 2, "{runs:?}");
        assert_eq!(runs[0], &pts[..2]);
        // A fast swing of less than half a turn is motion, not a wrap.
        assert_eq!(runs[1], &pts[2..]);
        assert_eq!(unwrapped_runs(&pts, None).len(), 1);
        assert!(unwrapped_runs(&[], Some(360.0)).is_empty());
    }
}
