//! The radius function `ρ(ψ)` and the diameter (width) function `w(ψ)`, exactly, as
//! piecewise sinusoids.
//!
//! With the CM at the origin and `u(ψ) = (cos ψ, sin ψ)`, the radius function is the support
//! function of the hull, the distance from the CM to the supporting line with outward
//! normal `ψ`:
//!
//! ```text
//! ρ(ψ) = max_v v·u(ψ) = |vᵢ| cos(ψ − arg vᵢ)   for ψ in the normal cone [nᵢ₋₁, nᵢ] of vᵢ,
//! ```
//!
//! where `nᵢ` is the outward normal direction of hull edge `i` (from `vᵢ` to `vᵢ₊₁`). The
//! diameter function is the support function of the difference body `K ⊕ (−K)`:
//!
//! ```text
//! w(ψ) = ρ(ψ) + ρ(ψ + π) = (vᵢ − vⱼ)·u(ψ) = |vᵢ − vⱼ| cos(ψ − arg(vᵢ − vⱼ)),
//! ```
//!
//! on each interval where `vᵢ` supports direction `ψ` and `vⱼ` supports `ψ + π` (an
//! antipodal pair; the breakpoints are the union of `ρ`'s kinks and the kinks shifted by π).
//! Both are a [`PiecewiseSinusoid`]: pieces `p·u(ψ)` with slope `p·u(ψ + π/2)`.
//!
//! # Extrema
//!
//! A support function is `C¹` inside each piece and has *upward* slope jumps at the kinks
//! (the jump is the length of the edge there). Inside a piece the slope `−|p| sin(ψ − arg p)`
//! goes from `+` to `−` through `arg p` (a local maximum, a vertex pointing at the fence);
//! at a kink it can go from `−` to `+` (a local minimum: an edge flush with the fence, the
//! CM projecting strictly inside it). Maxima and minima therefore alternate.
//! [`PiecewiseSinusoid::critical_points`] finds them from the exact signs of the slopes at
//! the piece ends and then removes adjacent max/min pairs closer than the angle tolerance,
//! or whose values differ by less than a depth tolerance ([`crate::tol::MIN_WELL_DEPTH_RATIO`]
//! times `a`, shallowest first): degenerate equilibria, e.g. a CM projecting onto a hull
//! vertex, or wells a few nanometres deep. Removing pairs keeps the alternation. For a part
//! with rotational symmetry, pairs go with their images
//! ([`crate::geometry::stable`]'s critical points), so the extrema keep the symmetry: a
//! regular 4000-gon, whose 4000 wells are all shallower than the depth tolerance, keeps
//! them all (one a turn of `2π/4000`; the knife-edge check then refuses to plan on them)
//! rather than the one that happened to be merged last.
//!
//! # Properties
//!
//! - `ρ` and `w` agree with the brute-force maxima over the vertices at every angle;
//! - `w` has period π; both have period 2π;
//! - critical points alternate between maxima and minima.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use crate::angle;
use crate::math::Vec2;
use crate::tol::Tolerances;

/// One piece `p·u(ψ) = |p| cos(ψ − arg p)` on `[from, to]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SinusoidPiece {
    /// Start (radians, unwrapped: pieces after the first may exceed 2π).
    pub from: f64,
    /// End (radians, unwrapped).
    pub to: f64,
    /// The vector `p` (a hull vertex about the CM for `ρ`, a difference `vᵢ − vⱼ` for `w`).
    pub point: Vec2,
    /// Hull index of the vertex supporting direction `ψ` (`vᵢ`).
    pub support: usize,
    /// For `w`: hull index of the vertex supporting `ψ + π` (`vⱼ`); `None` for `ρ`.
    pub opposite: Option<usize>,
    /// `u(from)`, the unit vector at `from` (an edge normal, computed from the edge without
    /// trigonometry; the slopes at the kinks use it).
    pub from_dir: Vec2,
    /// `u(to)`.
    pub to_dir: Vec2,
}

impl SinusoidPiece {
    /// The amplitude `|p|`.
    pub fn amplitude(&self) -> f64 {
        self.point.norm()
    }

    /// The phase `arg p` in `[0, 2π)`: where the sinusoid peaks.
    pub fn phase(&self) -> f64 {
        angle::normalize(self.point.y.atan2(self.point.x))
    }

    /// `p·u(ψ)`.
    pub fn value(&self, psi: f64) -> f64 {
        self.point.dot(&angle::unit(psi))
    }

    /// The slope `p·u(ψ + π/2)`.
    pub fn slope(&self, psi: f64) -> f64 {
        self.point.dot(&angle::unit(psi + FRAC_PI_2))
    }

    /// The slope at `from` (exact at the kink: uses [`SinusoidPiece::from_dir`]).
    pub fn slope_at_from(&self) -> f64 {
        -self.point.perp(&self.from_dir)
    }

    /// The slope at `to`.
    pub fn slope_at_to(&self) -> f64 {
        -self.point.perp(&self.to_dir)
    }

    /// The piece's angular width.
    pub fn width(&self) -> f64 {
        self.to - self.from
    }
}

/// Whether a critical point is a local maximum or minimum.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extremum {
    /// Local maximum (unstable equilibrium; a breakpoint of the push/squeeze function).
    Max,
    /// Local minimum (stable orientation).
    Min,
}

/// A local extremum of a [`PiecewiseSinusoid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalPoint {
    /// Where (radians, unwrapped in `[first piece's from, from + 2π)`).
    pub angle: f64,
    /// Maximum or minimum.
    pub kind: Extremum,
    /// The piece it lies in (for a kink: the piece that ends there).
    pub piece: usize,
    /// Whether it lies at a kink (the end of `piece`) rather than inside it.
    pub at_kink: bool,
    /// The function's value there.
    pub value: f64,
}

/// A continuous piecewise sinusoid on the circle: contiguous pieces covering
/// `[pieces[0].from, pieces[0].from + 2π)`, `pieces[0].from` in `[0, 2π)`.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseSinusoid {
    /// The pieces, in order.
    pub pieces: Vec<SinusoidPiece>,
}

impl PiecewiseSinusoid {
    /// Start of the first piece.
    pub fn start(&self) -> f64 {
        self.pieces.first().map_or(0.0, |p| p.from)
    }

    /// Index of the piece containing `psi` (any real angle).
    pub fn locate(&self, psi: f64) -> usize {
        let s = self.start();
        let x = s + angle::normalize(psi - s);
        match self.pieces.binary_search_by(|p| p.from.total_cmp(&x)) {
            Ok(i) => i,
            Err(0) => 0,
            Err(i) => i - 1,
        }
    }

    /// The function's value at `psi`.
    pub fn eval(&self, psi: f64) -> f64 {
        self.pieces[self.locate(psi)].value(psi)
    }

    /// The slope at `psi` (the right slope at a kink).
    pub fn slope(&self, psi: f64) -> f64 {
        self.pieces[self.locate(psi)].slope(psi)
    }

    /// The local extrema in angle order, alternating between maxima and minima, with
    /// adjacent max/min pairs closer than `angle_tol` in angle or `depth_tol` in value
    /// removed, shallowest first (see the module docs).
    pub fn critical_points(&self, angle_tol: f64, depth_tol: f64) -> Vec<CriticalPoint> {
        self.critical_points_symmetric(angle_tol, depth_tol, 1, 0.0)
    }

    /// [`Self::critical_points`] of a function that a turn of `2π/order` leaves unchanged
    /// (within `value_tol`): pairs are removed orbit by orbit (a pair with its images one,
    /// two, ... turns of `2π/order` on), so the points keep the symmetry, and the last pair
    /// in each turn is kept, shallow or not. The symmetry used is the largest divisor `d` of
    /// `order` under which the extrema found are symmetric: as many in each turn of `2π/d`,
    /// each with the kind of its image and a value within `value_tol` of it (and its image
    /// less than half a turn from where the turn puts it); with none, pairs are removed one
    /// by one as in [`Self::critical_points`].
    pub(crate) fn critical_points_symmetric(
        &self,
        angle_tol: f64,
        depth_tol: f64,
        order: usize,
        value_tol: f64,
    ) -> Vec<CriticalPoint> {
        let mut out = self.extrema();
        let order = (1..=order.max(1))
            .rev()
            .find(|&d| order % d == 0 && symmetric_under(&out, d, value_tol))
            .unwrap_or(1);
        // Remove degenerate adjacent pairs, shallowest first, with their images.
        loop {
            let n = out.len();
            if n <= 2 * order {
                break;
            }
            let mut best: Option<(usize, f64)> = None;
            for i in 0..n {
                let j = (i + 1) % n;
                let gap = if j == 0 {
                    out[0].angle + TAU - out[i].angle
                } else {
                    out[j].angle - out[i].angle
                };
                let depth = (out[j].value - out[i].value).abs();
                if (gap <= angle_tol || depth <= depth_tol) && best.is_none_or(|(_, d)| depth < d) {
                    best = Some((i, depth));
                }
            }
            let Some((i, _)) = best else { break };
            let shift = n / order;
            let mut keep = vec![true; n];
            for t in 0..order {
                keep[(i + t * shift) % n] = false;
                keep[(i + 1 + t * shift) % n] = false;
            }
            let mut flags = keep.into_iter();
            out.retain(|_| flags.next().expect("one flag a point"));
        }
        out
    }

    /// Every local extremum in angle order, alternating between maxima and minima.
    fn extrema(&self) -> Vec<CriticalPoint> {
        let m = self.pieces.len();
        let mut out = Vec::new();
        if m == 0 {
            return out;
        }
        let s = self.start();
        let a: Vec<bool> = self
            .pieces
            .iter()
            .map(|p| p.slope_at_from() > 0.0)
            .collect();
        let b: Vec<bool> = self.pieces.iter().map(|p| p.slope_at_to() > 0.0).collect();
        // The kink at the start (end of the last piece).
        let kink = |k: usize, up: bool, out: &mut Vec<CriticalPoint>| {
            let p = &self.pieces[k];
            let at = if k + 1 == m { s } else { p.to };
            out.push(CriticalPoint {
                angle: at,
                kind: if up { Extremum::Min } else { Extremum::Max },
                piece: k,
                at_kink: true,
                value: p.point.dot(&p.to_dir),
            });
        };
        if b[m - 1] != a[0] {
            kink(m - 1, a[0], &mut out);
        }
        for k in 0..m {
            let p = &self.pieces[k];
            if a[k] != b[k] {
                // Stationary point inside the piece: arg p for a maximum, arg p + π for a
                // minimum (never for a positive support function), clamped to the piece.
                let target = if a[k] { p.phase() } else { p.phase() + PI };
                let mut t = p.from + angle::normalize(target - p.from);
                if t > p.to {
                    // Round-off put it just outside: take the nearer end.
                    t = if t - p.to < p.from + TAU - t {
                        p.to
                    } else {
                        p.from
                    };
                }
                out.push(CriticalPoint {
                    angle: t,
                    kind: if a[k] { Extremum::Max } else { Extremum::Min },
                    piece: k,
                    at_kink: false,
                    value: p.value(t),
                });
            }
            if k + 1 < m && b[k] != a[k + 1] {
                kink(k, a[k + 1], &mut out);
            }
        }
        out
    }
}

/// The radius function of a hull given about the CM, counter-clockwise (as
/// [`crate::geometry::polygon::Part::hull`]).
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::radius::radius_function, Vec2};
/// // A 4 x 2 rectangle about its centre.
/// let hull = [Vec2::new(-2.0, -1.0), Vec2::new(2.0, -1.0), Vec2::new(2.0, 1.0), Vec2::new(-2.0, 1.0)];
/// let rho = radius_function(&hull);
/// assert!((rho.eval(0.0) - 2.0).abs() < 1e-12);
/// assert!((rho.eval(std::f64::consts::FRAC_PI_2) - 1.0).abs() < 1e-12);
/// ```
pub fn radius_function(hull: &[Vec2]) -> PiecewiseSinusoid {
    let m = hull.len();
    if m < 2 {
        return PiecewiseSinusoid { pieces: Vec::new() };
    }
    let dirs: Vec<Vec2> = (0..m)
        .map(|k| {
            let e = hull[(k + 1) % m] - hull[k];
            Vec2::new(e.y, -e.x).normalize()
        })
        .collect();
    let normals: Vec<f64> = dirs.iter().map(|d| d.y.atan2(d.x)).collect();
    let s = angle::normalize(normals[m - 1]);
    let mut pieces = Vec::with_capacity(m);
    let mut from = s;
    for k in 0..m {
        let prev = normals[(k + m - 1) % m];
        let to = if k + 1 == m {
            s + TAU
        } else {
            from + angle::normalize(normals[k] - prev)
        };
        pieces.push(SinusoidPiece {
            from,
            to,
            point: hull[k],
            support: k,
            opposite: None,
            from_dir: dirs[(k + m - 1) % m],
            to_dir: dirs[k],
        });
        from = to;
    }
    PiecewiseSinusoid { pieces }
}

/// Whether the extrema `out` (in angle order) repeat `d` times in a turn: the point `n/d`
/// places on from each is its image a turn of `2π/d` on, with its kind, a value within
/// `value_tol` and an angle less than half that turn from the image's.
fn symmetric_under(out: &[CriticalPoint], d: usize, value_tol: f64) -> bool {
    let n = out.len();
    if d == 1 {
        return true;
    }
    if n == 0 || n % d != 0 {
        return false;
    }
    let (shift, turn) = (n / d, TAU / d as f64);
    (0..n).all(|i| {
        let (a, b) = (&out[i], &out[(i + shift) % n]);
        a.kind == b.kind
            && (a.value - b.value).abs() <= value_tol
            && angle::diff(b.angle, a.angle + turn).abs() < 0.5 * turn
    })
}

/// The diameter function `w(ψ) = ρ(ψ) + ρ(ψ + π)` from the radius function; pieces
/// narrower than `tol.angle` (coincident kinks of parallel edges) are merged into their
/// neighbour.
pub fn diameter_function(rho: &PiecewiseSinusoid, tol: &Tolerances) -> PiecewiseSinusoid {
    let p = &rho.pieces;
    let m = p.len();
    if m == 0 {
        return PiecewiseSinusoid { pieces: Vec::new() };
    }
    let s = rho.start();
    let end = s + TAU;
    // Pieces of ρ(ψ + π) for ψ in [s, s + 2π), shifted back by π.
    let j0 = rho.locate(s + PI);
    // (from, to, support, to_dir) of ρ(· + π), directions turned by π.
    let mut q: Vec<(f64, f64, usize, Vec2)> = Vec::with_capacity(m + 1);
    let mut offset = {
        // Unwrap p[j0] so that it contains s + π.
        let x = s + PI;
        let mut o = 0.0;
        while p[j0].from + o > x {
            o -= TAU;
        }
        while p[j0].to + o <= x {
            o += TAU;
        }
        o
    };
    let mut j = j0;
    loop {
        let from = (p[j].from + offset - PI).max(s);
        let to = (p[j].to + offset - PI).min(end);
        q.push((from, to, p[j].support, -p[j].to_dir));
        if to >= end {
            break;
        }
        j += 1;
        if j == m {
            j = 0;
            offset += TAU;
        }
        if q.len() > m + 1 {
            break; // cannot happen; guards against a malformed input
        }
    }
    if let Some(last) = q.last_mut() {
        last.1 = end;
    }
    let mut pieces: Vec<SinusoidPiece> = Vec::with_capacity(2 * m);
    let (mut i, mut k) = (0usize, 0usize);
    let mut cur = s;
    let mut cur_dir = p[0].from_dir;
    while i < m && k < q.len() {
        let (stop, stop_dir) = if p[i].to <= q[k].1 {
            (p[i].to, p[i].to_dir)
        } else {
            (q[k].1, q[k].3)
        };
        let support = p[i].support;
        let opposite = q[k].2;
        if stop - cur > tol.angle || pieces.is_empty() {
            pieces.push(SinusoidPiece {
                from: cur,
                to: stop,
                point: p[i].point - rho.pieces[opposite].point,
                support,
                opposite: Some(opposite),
                from_dir: cur_dir,
                to_dir: stop_dir,
            });
        } else if let Some(last) = pieces.last_mut() {
            last.to = stop;
            last.to_dir = stop_dir;
        }
        cur = stop;
        cur_dir = stop_dir;
        if p[i].to <= stop {
            i += 1;
        }
        if q[k].1 <= stop {
            k += 1;
        }
    }
    // A sliver first piece: merge it into the second.
    if pieces.len() > 1 && pieces[0].width() <= tol.angle {
        let first = pieces.remove(0);
        pieces[0].from = first.from;
        pieces[0].from_dir = first.from_dir;
    }
    if let Some(last) = pieces.last_mut() {
        last.to = end;
        last.to_dir = p[0].from_dir;
    }
    PiecewiseSinusoid { pieces }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    fn rect() -> Vec<Vec2> {
        vec![
            Vec2::new(-2.0, -1.0),
            Vec2::new(2.0, -1.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(-2.0, 1.0),
        ]
    }

    #[test]
    fn rectangle_radius_function_by_hand() {
        let rho = radius_function(&rect());
        assert_eq!(rho.pieces.len(), 4);
        // At 45° the corner (2, 1) supports: (2 + 1)/√2.
        assert_relative_eq!(rho.eval(PI / 4.0), 3.0 / 2f64.sqrt(), epsilon = 1e-12);
        let crit = rho.critical_points(1e-9, 1e-9);
        let mins: Vec<f64> = crit
            .iter()
            .filter(|c| c.kind == Extremum::Min)
            .map(|c| angle::normalize(c.angle))
            .collect();
        assert_eq!(mins.len(), 4);
        for want in [0.0, FRAC_PI_2, PI, 1.5 * PI] {
            assert!(mins.iter().any(|&m| angle::diff(m, want).abs() < 1e-12));
        }
    }

    #[test]
    fn rectangle_width_function_by_hand() {
        let w = diameter_function(&radius_function(&rect()), &Tolerances::default());
        assert_relative_eq!(w.eval(0.0), 4.0, epsilon = 1e-12);
        assert_relative_eq!(w.eval(FRAC_PI_2), 2.0, epsilon = 1e-12);
        // Diagonal direction: the full diagonal's projection.
        let t = 1f64.atan2(2.0);
        assert_relative_eq!(w.eval(t), 20f64.sqrt(), epsilon = 1e-12);
        for p in &w.pieces {
            assert!(p.width() > 0.0);
        }
    }

    #[test]
    fn shallow_wells_of_a_symmetric_function_go_with_their_images() {
        // A regular hexagon of radius 1: six wells 1 − cos 30° ≈ 0.134 deep, all below a
        // depth tolerance of 1.
        let hex: Vec<Vec2> = (0..6)
            .map(|i| {
                let t = i as f64 * PI / 3.0;
                Vec2::new(t.cos(), t.sin())
            })
            .collect();
        let rho = radius_function(&hex);
        assert_eq!(rho.critical_points(1e-9, 0.01).len(), 12);
        // One by one: merged down to one arbitrary well.
        assert_eq!(rho.critical_points(1e-9, 1.0).len(), 2);
        // With their images: the last well of each sixth of a turn stays.
        let sym = rho.critical_points_symmetric(1e-9, 1.0, 6, 1e-9);
        assert_eq!(sym.len(), 12);
        for (i, c) in sym.iter().enumerate() {
            let want = sym[i % 2].angle + (i / 2) as f64 * PI / 3.0;
            assert!(angle::diff(c.angle, want).abs() < 1e-12, "{i}: {}", c.angle);
        }
        // Order 4 is no symmetry of the hexagon: its largest divisor that is, 2, is used.
        assert_eq!(rho.critical_points_symmetric(1e-9, 1.0, 4, 1e-9).len(), 4);
        // A tolerance that tells the images apart leaves the one-by-one merge.
        let mut off = hex.clone();
        off[1] *= 1.001;
        let rho = radius_function(&off);
        assert_eq!(rho.critical_points_symmetric(1e-9, 1.0, 6, 1e-9).len(), 2);
    }
}
