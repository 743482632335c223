//! A part as made, not as drawn: its CM and vertices are known to tolerances, and a plan
//! must hold for every part within them.
//!
//! # What the tolerances move
//!
//! With the CM anywhere within `δ_cm` of its nominal place and every vertex within `δ_v`
//! of its own:
//!
//! - **Breakpoints** of the push function (directions of hull vertices from the CM) turn by
//!   at most `asin((δ_cm + δ_v)/|v − c|)`; those of the squeeze function (directions
//!   between an antipodal vertex pair `v, w`) by at most `asin(2δ_v/|v − w|)`.
//! - **Stable normals** (edge normals) turn by at most `asin(2δ_v/|e|)` for an edge of
//!   length `|e|`; the CM does not move them.
//!
//! `breakpoint_allowance` is the largest breakpoint turn plus the largest normal turn over the
//! part (a resting normal and a breakpoint may turn towards each other), added to the fence
//! or jaw angle tolerance: a plan whose every step keeps that margin to every breakpoint
//! acts the same on every part within the tolerances, provided no edge changes its
//! stability. `tests/it/perturbed.rs` replays plans on randomly perturbed parts; it caught
//! an earlier version that took the larger of the two turns instead of their sum.
//!
//! - **Stability** flips where the CM's foot on a hull edge lies within `δ_cm + 2δ_v + h tan
//!   asin(2δ_v/|e|)` of the edge's end (push; `h` the edge's distance from the CM: turning
//!   the edge slides the foot), or where the two jaws' contacts overlap by less than `2δ_v +
//!   w tan asin(2δ_v/|e|)` (squeeze, `w` the width): the part may stop on that edge or go on. Such an edge is a *knife edge*
//!   (`edge_knives`); so is a stable edge whose well is shallower than
//!   [`crate::tol::MIN_WELL_DEPTH_RATIO`]` · a`, which the step functions merge away (or,
//!   the last of each turn of a symmetric part, keep): a CM over a hull vertex (a neutral
//!   equilibrium), a finely tessellated round part (thousands of such wells). A plan through a knife edge would hold for one side only, so
//!   [`crate::planners::part::plan_part`] plans both: a step onto a knife edge has a set of
//!   outcomes, and the plan orients every branch ([`super::branches`]). When no plan does,
//!   or most edges are knife edges (a nearly round part), the part is refused, naming the
//!   edges, the offsets and how small the tolerance would have to be.

use std::f64::consts::PI;

use crate::angle;
use crate::geometry::polygon::Part;
use crate::geometry::support_index::SupportIndex;
use crate::math::Vec2;
use crate::tol::MIN_WELL_DEPTH_RATIO;

/// Default CM tolerance, relative to the part's circumscribed radius `a`: `10⁻³ · a`
/// (0.03 mm on a 30 mm part), the CM shift of a uniform part whose outline is cut within
/// a few hundredths of a millimetre, or of a density gradient of about 0.5 % across it.
pub const DEFAULT_CM_TOLERANCE_RATIO: f64 = 1e-3;

/// How far, on a part as made, the CM and the vertices may be from where the part file
/// says (lengths in the part's units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PartTolerances {
    /// The CM lies within this distance of its nominal place.
    pub cm: f64,
    /// Every vertex lies within this distance of its nominal place.
    pub vertex: f64,
}

impl PartTolerances {
    /// The default for `part`: a CM tolerance of [`DEFAULT_CM_TOLERANCE_RATIO`]` · a` and
    /// exact vertices.
    pub fn default_for(part: &Part) -> Self {
        Self {
            cm: DEFAULT_CM_TOLERANCE_RATIO * part.radius(),
            vertex: 0.0,
        }
    }
}

/// A hull edge whose stability can flip within the tolerances (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnifeEdge {
    /// Hull edge index `k` (from `hull()[k]` to `hull()[k + 1]`).
    pub hull_edge: usize,
    /// Its outward normal, in `[0, 2π)`.
    pub normal: f64,
    /// Push: the signed distance from the CM's foot on the edge to the nearer end
    /// (positive inside). Squeeze: the signed overlap of the two jaws' contacts.
    pub offset: f64,
    /// The largest the flipping tolerance may be for the edge to keep its stability:
    /// `|offset|` less the other tolerances (zero when no tolerance is small enough, as
    /// for a well too shallow to count).
    pub room: f64,
}

/// The hull about the CM, with its edges' unit directions and lengths.
fn edges(part: &Part) -> Vec<(Vec2, Vec2, Vec2, f64)> {
    let h = part.hull();
    let m = h.len();
    (0..m)
        .map(|k| {
            let (a, b) = (h[k], h[(k + 1) % m]);
            let len = (b - a).norm();
            (a, b, (b - a) / len, len)
        })
        .collect()
}

/// The outward normal of a counter-clockwise edge with unit direction `e`.
fn normal_of(e: Vec2) -> f64 {
    angle::normalize(e.y.atan2(e.x) - 0.5 * PI)
}

/// The hull's lowest vertices along `n` (within `near` of the lowest, `low`): the other
/// jaw's contacts when one jaw lies on the edge from `pa` along `e`, as the interval
/// `(lo, hi)` of their positions along the edge, and `low`. The support vertex in
/// direction `−n` is looked up, then its neighbours are walked while they are as low (a
/// cone boundary may return either end of a parallel edge).
fn contacts_below(
    hull: &[Vec2],
    support: &SupportIndex,
    pa: Vec2,
    e: Vec2,
    n: Vec2,
    near: f64,
) -> (f64, f64, f64) {
    let m = hull.len();
    let height = |i: usize| hull[i].dot(&n);
    let s = support.vertex(angle::normalize((-n.y).atan2(-n.x)));
    let start = [(s + m - 1) % m, s, (s + 1) % m]
        .into_iter()
        .min_by(|&a, &b| height(a).total_cmp(&height(b)))
        .expect("three candidates");
    let low = height(start);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    let mut take = |i: usize| {
        let t = (hull[i] - pa).dot(&e);
        lo = lo.min(t);
        hi = hi.max(t);
    };
    take(start);
    for step in [1, m - 1] {
        let mut i = (start + step) % m;
        let mut walked = 1;
        while walked < m && height(i) <= low + near {
            take(i);
            i = (i + step) % m;
            walked += 1;
        }
    }
    (lo, hi, low)
}

/// What holds a part on a hull edge, whose place along the edge decides the edge's
/// stability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum EdgeContact {
    /// The CM's foot on the edge (a fence push).
    CenterOfMass,
    /// The other jaw's contacts, projected onto the edge (a squeeze).
    OtherJaw,
}

/// Which pairs of points the breakpoints of a step function are directions between.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Breakpoints {
    /// The directions of the hull vertices from the CM (the push function).
    FromCenterOfMass,
    /// The directions between antipodal vertex pairs (the squeeze function).
    BetweenVertices,
}

/// The hull edges of `part` whose stability under `contact` can flip within `tols`, or
/// whose well is too shallow to count (see the module docs): what a kind's
/// `KindMechanics::knife_edges` is made of.
pub(crate) fn edge_knives(
    part: &Part,
    contact: EdgeContact,
    tols: &PartTolerances,
) -> Vec<KnifeEdge> {
    let a = part.radius();
    let min_depth = MIN_WELL_DEPTH_RATIO * a;
    let hull = part.hull();
    // The other jaw's contacts are found by the support lookup, not a pass over the hull.
    let support = SupportIndex::new(hull);
    let near = part.length_tolerance(&crate::tol::Tolerances::default());
    let mut out = Vec::new();
    for (k, &(pa, pb, e, len)) in edges(part).iter().enumerate() {
        let n = Vec2::new(e.y, -e.x);
        let (offset, height, slack) = match contact {
            // The CM (the origin) has its foot at −pa·e from A and pb·e from B.
            EdgeContact::CenterOfMass => {
                let offset = (-pa.dot(&e)).min(pb.dot(&e));
                (offset, pa.dot(&n), tols.cm + 2.0 * tols.vertex)
            }
            // The other jaw touches the hull's lowest points along −n; their projections
            // onto the edge must overlap the edge.
            EdgeContact::OtherJaw => {
                let (lo, hi, low) = contacts_below(hull, &support, pa, e, n, near);
                let offset = if hi - lo <= near {
                    (lo).min(len - lo)
                } else {
                    hi.min(len) - lo.max(0.0)
                };
                (offset, pa.dot(&n) - low, 2.0 * tols.vertex)
            }
        };
        // Moving its ends by δ_v turns the edge by up to asin(2δ_v/|e|), which slides the
        // foot of a point `height` away along the edge by `height · tan` of that turn: the
        // CM's foot (push), the other jaw's contact (squeeze).
        let turn = if 2.0 * tols.vertex >= len {
            0.5 * PI
        } else {
            (2.0 * tols.vertex / len).asin()
        };
        let slide = height * turn.tan();
        let slack = slack + slide;
        // A stable edge's well: the rise from the edge to its nearer end vertex.
        let shallow = offset > 0.0 && (height.hypot(offset) - height) < min_depth;
        if offset.abs() <= slack || shallow {
            let room = if shallow {
                0.0
            } else {
                match contact {
                    // The CM tolerance that would settle it, the vertices' share kept.
                    EdgeContact::CenterOfMass => {
                        (offset.abs() - 2.0 * tols.vertex - slide).max(0.0)
                    }
                    // Twice the vertex tolerance that would settle it: |offset| = 2δ_v (1 +
                    // height/|e|) to first order.
                    EdgeContact::OtherJaw => offset.abs() / (1.0 + height / len),
                }
            };
            out.push(KnifeEdge {
                hull_edge: k,
                normal: normal_of(e),
                offset,
                room,
            });
        }
    }
    out
}

/// The largest angle (radians) by which a breakpoint of the given kind or a stable normal
/// of `part` can move within `tols` (see the module docs): what a kind's
/// `KindMechanics::angle_allowance` is made of.
pub(crate) fn breakpoint_allowance(
    part: &Part,
    breakpoints: Breakpoints,
    tols: &PartTolerances,
) -> f64 {
    let turn = |d: f64, r: f64| if d >= r { 0.5 * PI } else { (d / r).asin() };
    // The stable normals' largest turn, then the breakpoints': an orientation resting on a
    // normal meets the next action at `r + δ`, so its distance to a breakpoint shrinks by
    // both.
    let mut normals = 0.0f64;
    if tols.vertex > 0.0 {
        for &(_, _, _, len) in &edges(part) {
            normals = normals.max(turn(2.0 * tols.vertex, len));
        }
    }
    let mut worst = 0.0f64;
    let h = part.hull();
    match breakpoints {
        Breakpoints::FromCenterOfMass => {
            for v in h {
                worst = worst.max(turn(tols.cm + tols.vertex, v.norm()));
            }
        }
        Breakpoints::BetweenVertices => {
            if tols.vertex > 0.0 {
                for (i, v) in h.iter().enumerate() {
                    for w in &h[i + 1..] {
                        worst = worst.max(turn(2.0 * tols.vertex, (v - w).norm()));
                    }
                }
            }
        }
    }
    worst + normals
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::kind::PlanKind;
    use crate::tol::Tolerances;

    fn part(v: &[(f64, f64)], cm: Option<(f64, f64)>) -> Part {
        let v = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        Part::new(
            "p",
            "mm",
            v,
            cm.map(|(x, y)| Vec2::new(x, y)),
            &Tolerances::default(),
        )
        .unwrap()
    }

    const RECT: [(f64, f64); 4] = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];

    /// The lookup finds the same contacts as a pass over every hull vertex.
    #[test]
    fn contacts_below_agree_with_every_vertex() {
        let gon = |n: usize, r: f64| -> Vec<(f64, f64)> {
            (0..n)
                .map(|i| {
                    let t = std::f64::consts::TAU * i as f64 / n as f64 + 0.1;
                    (r * t.cos() * (1.0 + 0.3 * (3.0 * t).sin()), r * t.sin())
                })
                .collect()
        };
        for v in [RECT.to_vec(), gon(7, 30.0), gon(40, 25.0), gon(12, 10.0)] {
            let p = part(&v, None);
            let hull = p.hull();
            let support = SupportIndex::new(hull);
            let near = p.length_tolerance(&Tolerances::default());
            for &(pa, _, e, _) in &edges(&p) {
                let n = Vec2::new(e.y, -e.x);
                let low = hull.iter().map(|v| v.dot(&n)).fold(f64::INFINITY, f64::min);
                let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
                for v in hull.iter().filter(|v| v.dot(&n) <= low + near) {
                    lo = lo.min((v - pa).dot(&e));
                    hi = hi.max((v - pa).dot(&e));
                }
                assert_eq!(
                    contacts_below(hull, &support, pa, e, n, near),
                    (lo, hi, low)
                );
            }
        }
    }

    #[test]
    fn a_rectangle_has_no_knife_edge() {
        let p = part(&RECT, None);
        let t = PartTolerances::default_for(&p);
        for kind in PlanKind::ALL {
            assert!(kind.knife_edges(&p, &t).is_empty(), "{kind}");
        }
    }

    #[test]
    fn a_cm_a_micron_inside_an_edge_end_is_a_knife_edge() {
        // The CM 0.001 mm inside the end x = 60 of the bottom edge.
        let p = part(&RECT, Some((59.999, 12.5)));
        let t = PartTolerances::default_for(&p);
        let k = PlanKind::Push.knife_edges(&p, &t);
        assert!(
            k.iter()
                .any(|e| e.hull_edge == 0 && (e.offset - 0.001).abs() < 1e-9),
            "{k:?}"
        );
        // The squeeze function does not depend on the CM.
        assert!(PlanKind::Squeeze.knife_edges(&p, &t).is_empty());
    }

    #[test]
    fn an_edge_is_a_knife_edge_only_within_the_cm_tolerance() {
        // The CM 1 mm inside the end of the bottom edge and the top edge.
        let p = part(&RECT, Some((59.0, 12.5)));
        let near = PartTolerances {
            cm: 1.5,
            vertex: 0.0,
        };
        let far = PartTolerances {
            cm: 0.5,
            vertex: 0.0,
        };
        let k = PlanKind::Push.knife_edges(&p, &near);
        assert_eq!(k.len(), 2, "{k:?}");
        assert!(k.iter().all(|e| (e.room - 1.0).abs() < 1e-9));
        assert!(PlanKind::Push.knife_edges(&p, &far).is_empty());
    }

    #[test]
    fn the_allowance_is_the_cm_tolerance_seen_from_the_nearest_vertex() {
        let p = part(&RECT, None);
        let t = PartTolerances {
            cm: 0.1,
            vertex: 0.0,
        };
        let nearest = 30f64.hypot(12.5);
        let want = (0.1 / nearest).asin();
        assert!((PlanKind::Push.angle_allowance(&p, &t) - want).abs() < 1e-15);
        assert_eq!(PlanKind::Squeeze.angle_allowance(&p, &t), 0.0);
        // Vertices off by 0.1: the breakpoints' turn plus the short edges' normals' turn.
        let t = PartTolerances {
            cm: 0.0,
            vertex: 0.1,
        };
        let want = (0.1 / nearest).asin() + (0.2f64 / 25.0).asin();
        assert!((PlanKind::Push.angle_allowance(&p, &t) - want).abs() < 1e-15);
        // The nearest vertex pair (a short edge's ends) and the short edges' normals.
        let want = 2.0 * (0.2f64 / 25.0).asin();
        let got = PlanKind::Squeeze.angle_allowance(&p, &t);
        assert!((got - want).abs() < 1e-15, "{got} vs {want}");
    }
}
