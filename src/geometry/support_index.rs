//! Which hull vertex supports the part in a direction, in constant expected time.
//!
//! Hull vertex `v` is the support vertex (largest `v·u(ψ)`) for `ψ` in its normal cone,
//! from the outward normal of the edge ending at `v` to that of the edge starting at `v`.
//! [`SupportIndex`] holds the cones' starts sorted by angle, with a grid of buckets over
//! the circle that records how many starts lie below each bucket's lower end, so a lookup
//! is a multiplication and a short scan instead of a walk over the hull or a binary search.
//! At a cone boundary (two vertices equally high, to round-off) either vertex may be
//! returned.

use std::f64::consts::TAU;

use crate::geometry::hull::edge_normal;
use crate::math::Vec2;

/// The normal cones of a counter-clockwise hull, for support-vertex lookups (module docs).
#[derive(Debug, Clone)]
pub struct SupportIndex {
    /// `(start of the cone of v, v)`, sorted by angle in `[0, 2π)`.
    starts: Vec<(f64, usize)>,
    /// `below[k]`: how many starts are at or below `k · 2π / K`.
    below: Vec<usize>,
}

impl SupportIndex {
    /// The index of a counter-clockwise hull (at least one vertex).
    pub fn new(hull: &[Vec2]) -> Self {
        let m = hull.len();
        let mut starts: Vec<(f64, usize)> = (0..m)
            .map(|v| (edge_normal(hull, (v + m - 1) % m), v))
            .collect();
        starts.sort_by(|x, y| x.0.total_cmp(&y.0));
        let k = (2 * m).max(8);
        let below = (0..k)
            .map(|b| {
                let lo = b as f64 * TAU / k as f64;
                starts.partition_point(|s| s.0 <= lo)
            })
            .collect();
        Self { starts, below }
    }

    /// The number of starts at or below `psi`, the same count as a binary search.
    fn count_below(&self, psi: f64) -> usize {
        let n = self.starts.len();
        let k = self.below.len();
        let b = ((psi / TAU * k as f64) as usize).min(k - 1);
        let mut c = self.below[b];
        // The bucket's lower end is at or below ψ up to round-off: correct both ways.
        while c > 0 && self.starts[c - 1].0 > psi {
            c -= 1;
        }
        while c < n && self.starts[c].0 <= psi {
            c += 1;
        }
        c
    }

    /// The support vertex for `psi ∈ [0, 2π)`: the vertex whose cone starts last at or
    /// below `psi` (the last vertex's cone, cyclically, when none does).
    pub fn vertex(&self, psi: f64) -> usize {
        let n = self.starts.len();
        self.starts[(self.count_below(psi) + n - 1) % n].1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_is_supported_by_its_corners() {
        // A square about its centre, counter-clockwise from the lower left corner.
        let h = [
            Vec2::new(-1.0, -1.0),
            Vec2::new(1.0, -1.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(-1.0, 1.0),
        ];
        let idx = SupportIndex::new(&h);
        assert_eq!(idx.vertex(0.25 * std::f64::consts::PI), 2); // up and right: (1, 1)
        assert_eq!(idx.vertex(1.25 * std::f64::consts::PI), 0);
    }

    /// Against the largest height over all vertices, on an irregular hull with one very
    /// wide and several narrow cones (edge directions 2.9°, 26.6°, 56.3°, 64.1°, 166°, 207°,
    /// 311°: convex, counter-clockwise).
    #[test]
    fn lookup_is_the_highest_vertex() {
        let h: Vec<Vec2> = [
            (0.0, -3.0),
            (2.0, -2.9),
            (2.1, -2.85),
            (2.2, -2.7),
            (4.0, 1.0),
            (0.0, 2.0),
            (-3.0, 0.5),
        ]
        .iter()
        .map(|&(x, y)| Vec2::new(x, y))
        .collect();
        let idx = SupportIndex::new(&h);
        let mut checked = 0;
        for i in 0..100_000 {
            let psi = TAU * (i as f64 + 0.5) / 100_000.0;
            let u = crate::angle::unit(psi);
            let best = (0..h.len())
                .max_by(|&p, &q| h[p].dot(&u).total_cmp(&h[q].dot(&u)))
                .unwrap();
            let got = idx.vertex(psi);
            // At a cone boundary both are right to round-off.
            assert!(
                got == best || (h[got].dot(&u) - h[best].dot(&u)).abs() < 1e-12,
                "ψ {psi}: {got} vs {best}"
            );
            checked += usize::from(got == best);
        }
        assert!(checked > 99_990, "{checked}");
        // Exactly on a cone start the cone's own vertex.
        for (start, v) in idx.starts.clone() {
            assert_eq!(idx.vertex(start), v);
        }
    }
}
