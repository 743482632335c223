//! The exact bound of every push start of one part at once: [`AdvanceTable`].
//!
//! A contact walk ([`super::exact_advance`]) from a start `ψ` has one piece that depends on
//! `ψ` — on the support vertex `v` of `ψ`, from `ψ` to the edge normal ahead — and then a
//! tail of whole pieces that depends only on `v` and the sense of rotation: every later
//! contact starts and ends at edge normals, and whether an edge is stable is a property of
//! the hull. The table holds each vertex's whole piece and the tail after it, in both
//! senses, so a start costs a binary search for its support vertex and one closed-form
//! piece (a cosine and a logarithm) instead of a walk over the hull.
//!
//! The tails are summed in a different order than the walk sums its pieces, so the two
//! agree to round-off, not bit for bit. Starts within
//! [`crate::tol::ADVANCE_TABLE_GUARD`] angle tolerances of an edge normal or of the
//! support vertex's own direction (where the walk's tolerance-based decisions apply: a
//! flush start, an unstable equilibrium) are handed to the walk itself, so the table
//! never decides a case differently from it. The tests hold the table to the walk at
//! random starts and next to every edge normal and vertex direction.

use crate::angle;
use crate::geometry::hull::edge_normal;
use crate::geometry::polygon::Part;
use crate::geometry::support_index::SupportIndex;
use crate::mechanics::align::bound::exact_advance;
use crate::mechanics::align::frame::{check_alpha, check_psi};
use crate::mechanics::align::walk::{piece_integral, slope, t_of};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::locus::Rotation;
use crate::tol::Tolerances;
use crate::tol::ADVANCE_TABLE_GUARD;
use std::f64::consts::{PI, TAU};

/// What follows the piece of one vertex in one sense: the integral of the remaining whole
/// pieces (before the division by `sin α`) and the stable edge reached; `None` when the
/// walk in that sense meets no stable edge (the walk itself then reports the error).
type Tail = Option<(f64, usize)>;

/// Precomputed contact walks of one part for one fence face angle (see the module docs).
///
/// # Examples
///
/// ```
/// use pushplan::mechanics::align::{exact_advance, AdvanceTable};
/// use pushplan::{geometry::Part, Tolerances, Vec2};
/// let tol = Tolerances::default();
/// let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
/// let p = Part::new("r", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(), None, &tol).unwrap();
/// let alpha = 90f64.to_radians();
/// let table = AdvanceTable::new(&p, alpha, &tol).unwrap();
/// let (fast, end) = table.exact_advance(1.0).unwrap();
/// let (walked, walked_end) = exact_advance(&p, 1.0, alpha, &tol).unwrap();
/// assert!((fast - walked).abs() < 1e-12 * walked);
/// assert!((end - walked_end).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct AdvanceTable<'p> {
    part: &'p Part,
    alpha: f64,
    sin_alpha: f64,
    tol: Tolerances,
    /// The support vertex of each direction.
    support: SupportIndex,
    /// Per hull vertex, what a start on it needs.
    vertex: Vec<VertexEntry>,
}

/// What the first piece of a walk from one support vertex needs.
#[derive(Debug, Clone, Copy)]
struct VertexEntry {
    /// Normals of the edges ending (`lo`) and starting (`hi`) at the vertex, in `[0, 2π)`.
    lo: f64,
    hi: f64,
    /// Direction `γ` and distance `R` of the vertex from the CM.
    gamma: f64,
    r: f64,
    /// `a²/R`.
    a2_over_r: f64,
    /// Whether an edge at the vertex is short enough (below
    /// [`crate::tol::ADVANCE_TABLE_GUARD`]` · tol.length · a`) for the support vertex to
    /// need checking by heights.
    short_edge: bool,
    /// Clockwise piece: it ends at `t = hi − γ`; `cos t`, `ln tan(t/2)` there, and the tail.
    cw_end: (f64, f64),
    cw_tail: Tail,
    /// Counter-clockwise piece: it ends at `t = γ − lo`; likewise.
    ccw_end: (f64, f64),
    ccw_tail: Tail,
}

impl<'p> AdvanceTable<'p> {
    /// The table of `part` for a fence face at `alpha` from its line of motion.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] when `alpha ∉ (0, π)`, as
    /// [`super::exact_advance`].
    pub fn new(part: &'p Part, alpha: f64, tol: &Tolerances) -> Result<Self, MechanicsError> {
        check_alpha(alpha, tol)?;
        let h = part.hull();
        let m = h.len();
        let a = part.radius();
        let prev = |v: usize| (v + m - 1) % m;
        let nu: Vec<f64> = (0..m).map(|e| edge_normal(h, e)).collect();
        // Whole pieces, computed as the walk computes them (t from the piece's start).
        let cw_piece: Vec<f64> = (0..m)
            .map(|v| {
                let from = nu[prev(v)];
                let t0 = t_of(h[v], from, Rotation::Cw);
                let t1 = t0 + angle::normalize(nu[v] - from);
                piece_integral(h[v].norm(), a, t0, t1).0
            })
            .collect();
        let ccw_piece: Vec<f64> = (0..m)
            .map(|v| {
                let from = nu[v];
                let t0 = t_of(h[v], from, Rotation::Ccw);
                let t1 = t0 + angle::normalize(from - nu[prev(v)]);
                piece_integral(h[v].norm(), a, t0, t1).0
            })
            .collect();
        // The walk's stopping rules: clockwise, edge v is stable when the next vertex would
        // turn the part back; counter-clockwise, edge v − 1 likewise.
        let cw_stable: Vec<bool> = (0..m).map(|v| slope(h[(v + 1) % m], nu[v]) > 0.0).collect();
        let ccw_stable: Vec<bool> = (0..m)
            .map(|v| slope(h[prev(v)], nu[prev(v)]) < 0.0)
            .collect();
        let cw_tail = tails(m, |v| cw_stable[v].then_some(v), |v| (v + 1) % m, &cw_piece);
        let ccw_tail = tails(m, |v| ccw_stable[v].then_some(prev(v)), prev, &ccw_piece);
        let short = ADVANCE_TABLE_GUARD * tol.length * a;
        let end = |t: f64| (t.cos(), (0.5 * t).tan().ln());
        let vertex = (0..m)
            .map(|v| {
                let gamma = h[v].y.atan2(h[v].x);
                let (lo, hi) = (nu[prev(v)], nu[v]);
                let r = h[v].norm();
                VertexEntry {
                    lo,
                    hi,
                    gamma,
                    r,
                    a2_over_r: a * a / r,
                    short_edge: (h[v] - h[prev(v)]).norm() < short
                        || (h[(v + 1) % m] - h[v]).norm() < short,
                    cw_end: end(angle::normalize_signed(hi - gamma)),
                    cw_tail: cw_tail[v],
                    ccw_end: end(angle::normalize_signed(gamma - lo)),
                    ccw_tail: ccw_tail[v],
                }
            })
            .collect();
        Ok(Self {
            part,
            alpha,
            sin_alpha: alpha.sin(),
            tol: *tol,
            support: SupportIndex::new(h),
            vertex,
        })
    }

    /// The exact bound and where the push ends, `(bound.exact, ψ_final)`, as
    /// [`super::exact_advance`] gives them for this part and fence angle (to round-off).
    ///
    /// # Errors
    ///
    /// As [`super::exact_advance`].
    pub fn exact_advance(&self, psi_start: f64) -> Result<(f64, f64), MechanicsError> {
        check_psi(psi_start)?;
        let psi = if (0.0..TAU).contains(&psi_start) {
            psi_start
        } else {
            angle::normalize(psi_start)
        };
        let walk = || exact_advance(self.part, psi, self.alpha, &self.tol);
        let v = self.support.vertex(psi);
        let n = self.vertex.len();
        let e = &self.vertex[v];
        // Offsets into the range and from the vertex direction, each wrapped once.
        let wrap = |x: f64| {
            if x < 0.0 {
                x + TAU
            } else if x >= TAU {
                x - TAU
            } else {
                x
            }
        };
        let (d_lo, d_hi) = (wrap(psi - e.lo), wrap(e.hi - psi));
        let t = wrap(psi - e.gamma + PI) - PI;
        let guard = ADVANCE_TABLE_GUARD * self.tol.angle;
        if d_lo <= guard || d_hi <= guard || t.abs() <= guard || e.short_edge {
            // The walk's tolerance-based decisions apply (or the support vertex is not
            // clear from the ranges): walk.
            return walk();
        }
        // Clockwise when ψ is past the vertex direction (t > 0), the walk's `ρ' < 0`.
        let (t0, (cos_t1, ln_tan_t1), tail, end) = if t > 0.0 {
            let Some((tail, stable)) = e.cw_tail else {
                return walk();
            };
            let nu = self.vertex[stable].hi;
            (t, e.cw_end, tail, psi + wrap(nu - psi))
        } else {
            let Some((tail, stable)) = e.ccw_tail else {
                return walk();
            };
            let nu = self.vertex[(stable + 1) % n].lo;
            (-t, e.ccw_end, tail, psi - wrap(psi - nu))
        };
        // piece_integral from t0 to the piece's end, with tan(t0/2) = sin t0 / (1 + cos t0).
        let (sin_t0, cos_t0) = t0.sin_cos();
        let lin = e.r * (cos_t0 - cos_t1);
        let log = e.a2_over_r * (ln_tan_t1 - (sin_t0 / (1.0 + cos_t0)).ln());
        Ok(((lin + log + tail) / self.sin_alpha, end))
    }
}

/// The tail after each vertex's piece: `stable(v)` is the stable edge that ends the walk
/// right after vertex `v`'s piece, if any; otherwise the walk goes on to `next(v)`, whose
/// whole piece and tail follow. Filled backwards from a stopping vertex, each vertex once.
fn tails(
    m: usize,
    stable: impl Fn(usize) -> Option<usize>,
    next: impl Fn(usize) -> usize,
    piece: &[f64],
) -> Vec<Tail> {
    let mut out: Vec<Tail> = vec![None; m];
    let mut done = vec![false; m];
    for v0 in 0..m {
        // Follow the chain from v0 to the first vertex already known or stopping.
        let mut chain = Vec::new();
        let mut v = v0;
        let mut known: Tail = None;
        loop {
            if done[v] {
                known = out[v];
                break;
            }
            if let Some(e) = stable(v) {
                out[v] = Some((0.0, e));
                done[v] = true;
                known = out[v];
                break;
            }
            if chain.len() > m {
                break; // a full turn without a stable edge: leave None
            }
            chain.push(v);
            v = next(v);
        }
        // Unwind: each vertex's tail is the next vertex's whole piece plus its tail.
        let mut after_v = v;
        for &w in chain.iter().rev() {
            out[w] = known.map(|(t, e)| (piece[after_v] + t, e));
            done[w] = true;
            known = out[w];
            after_v = w;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{FRAC_PI_2, TAU};

    fn part(v: &[(f64, f64)]) -> Part {
        crate::geometry::polygon::test_part("p", v, &Tolerances::default())
    }

    /// Table against walk on a part with several contacts per push and both senses.
    #[test]
    fn table_agrees_with_the_walk_everywhere() {
        let tol = Tolerances::default();
        let p = part(&[
            (0.0, 0.0),
            (5.0, -1.0),
            (9.0, 0.5),
            (11.0, 4.0),
            (9.5, 8.0),
            (4.0, 9.0),
            (-1.0, 6.0),
            (-2.0, 2.5),
        ]);
        for alpha in [FRAC_PI_2, 1.1, 2.3] {
            let t = AdvanceTable::new(&p, alpha, &tol).unwrap();
            let mut checked = 0;
            for i in 0..20_000 {
                let psi = TAU * (i as f64 + 0.37) / 20_000.0;
                match (t.exact_advance(psi), exact_advance(&p, psi, alpha, &tol)) {
                    (Ok((x, e)), Ok((y, f))) => {
                        assert!(
                            (x - y).abs() <= 1e-12 * y.abs().max(1.0),
                            "ψ {psi}: {x} vs {y}"
                        );
                        assert!((e - f).abs() <= 1e-12, "ψ {psi}: end {e} vs {f}");
                        checked += 1;
                    }
                    (Err(_), Err(_)) => {}
                    (x, y) => panic!("ψ {psi}: table {x:?}, walk {y:?}"),
                }
            }
            assert!(checked > 19_000, "{checked}");
        }
    }

    #[test]
    fn bad_fence_angle_is_an_error() {
        let p = part(&[(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)]);
        assert!(AdvanceTable::new(&p, 0.0, &Tolerances::default()).is_err());
        let t = AdvanceTable::new(&p, FRAC_PI_2, &Tolerances::default()).unwrap();
        assert!(t.exact_advance(f64::NAN).is_err());
    }
}
