//! The trade-off front: the evaluations no other beats on both of two
//! figures (both minimised), sorted along the first.

/// The indices of the points of `points` (x, y) that no other point
/// dominates (≤ on both and < on one), sorted by x; of equal points, the
/// first is kept. Non-finite points are never on the front.
pub fn nondominated(points: &[(f64, f64)]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].0.is_finite() && points[i].1.is_finite())
        .collect();
    // Along x, then y, then first come: a sweep keeping each point that
    // lowers the best y seen so far.
    order.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
            .then(a.cmp(&b))
    });
    let mut front = Vec::new();
    let mut best_y = f64::INFINITY;
    for i in order {
        if points[i].1 < best_y {
            best_y = points[i].1;
            front.push(i);
        }
    }
    front
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Checks the sweep against the definition, pair by pair.
    fn by_definition(p: &[(f64, f64)]) -> Vec<usize> {
        let dominates =
            |a: (f64, f64), b: (f64, f64)| a.0 <= b.0 && a.1 <= b.1 && (a.0 < b.0 || a.1 < b.1);
        let mut v: Vec<usize> = (0..p.len())
            .filter(|&i| p[i].0.is_finite() && p[i].1.is_finite())
            .filter(|&i| !(0..p.len()).any(|j| j != i && dominates(p[j], p[i])))
            // Of exact duplicates, the first only.
            .filter(|&i| !(0..i).any(|j| p[j] == p[i]))
            .collect();
        v.sort_by(|&a, &b| p[a].0.total_cmp(&p[b].0));
        v
    }

    #[test]
    fn the_front_is_what_nothing_dominates() {
        let p = [
            (1.0, 5.0),
            (2.0, 3.0),
            (2.5, 3.5), // dominated by (2, 3)
            (3.0, 1.0),
            (4.0, 1.0), // dominated by (3, 1)
            (0.5, 9.0),
            (2.0, 3.0), // a duplicate
            (f64::NAN, 0.0),
        ];
        assert_eq!(nondominated(&p), vec![5, 0, 1, 3]);
        assert_eq!(nondominated(&p), by_definition(&p));
    }

    #[test]
    fn agrees_with_the_definition_on_scattered_points() {
        let mut rng = gtt_sim::rng::Rng::stream(9, "front-test");
        for _ in 0..50 {
            let p: Vec<(f64, f64)> = (0..40)
                .map(|_| {
                    // Coarse values, so ties on one axis happen.
                    (
                        (rng.uniform() * 10.0).round(),
                        (rng.uniform() * 10.0).round(),
                    )
                })
                .collect();
            assert_eq!(nondominated(&p), by_definition(&p), "{p:?}");
        }
    }
}
