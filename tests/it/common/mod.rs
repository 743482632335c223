//! Test-only push and squeeze functions of convex polygons, built by dense numerical
//! sampling of the potentials plus golden-section descent onto each extremum. Deliberately
//! independent of the crate's part model (which computes them exactly from the geometry).
//!
//! - Push: the fence meets the part with outward normal `ψ`; the potential is the support
//!   height of the polygon about the CM, `h(ψ) = max_v ⟨v − cm, (cos ψ, sin ψ)⟩`. The part
//!   turns downhill; minima are the stable normals, maxima the breakpoints.
//! - Squeeze: the potential is the width `h(ψ) + h(ψ + π)` (any reference point).
//!
//! Extremes closer together than [`MIN_SEPARATION`] grid spacings are treated as
//! unreliable: the builders return `None` and property tests discard such polygons.
//!
//! `benches/plan.rs` includes this file by path and uses only part of it.

use std::f64::consts::{PI, TAU};

use pushplan::mechanics::{Step, StepFunction};

/// Samples per turn.
pub const SAMPLES: usize = 1 << 15;
/// Smallest number of grid spacings between a breakpoint and a result.
pub const MIN_SEPARATION: f64 = 8.0;
/// Spacing of the parabola fit at maxima (well inside the smooth piece: kinks are at least
/// `MIN_SEPARATION` grid spacings away).
pub const PARABOLA_STEP: f64 = 1e-4;
/// Tolerance (radians) for recognizing a symmetry of the sampled function.
pub const SYMMETRY_TOL: f64 = 1e-6;

/// A stand-in for the guaranteed distance, for tests only: proportional to the rotation
/// `|result − ψ|` (radians, times a unit length). The real bound comes from the COR locus.
pub fn stand_in_distance(psi: f64, result: f64) -> f64 {
    (result - psi).abs()
}

/// Support height of `verts` about `o` in direction `psi`.
pub fn support(verts: &[(f64, f64)], o: (f64, f64), psi: f64) -> f64 {
    let (c, s) = (psi.cos(), psi.sin());
    verts
        .iter()
        .map(|&(x, y)| (x - o.0) * c + (y - o.1) * s)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Area centroid of a simple polygon.
pub fn centroid(verts: &[(f64, f64)]) -> (f64, f64) {
    let (mut a, mut cx, mut cy) = (0.0, 0.0, 0.0);
    let o = verts[0];
    for i in 0..verts.len() {
        let (x0, y0) = (verts[i].0 - o.0, verts[i].1 - o.1);
        let j = (i + 1) % verts.len();
        let (x1, y1) = (verts[j].0 - o.0, verts[j].1 - o.1);
        let cr = x0 * y1 - x1 * y0;
        a += cr;
        cx += (x0 + x1) * cr;
        cy += (y0 + y1) * cr;
    }
    (o.0 + cx / (3.0 * a), o.1 + cy / (3.0 * a))
}

/// The push function of the convex polygon `verts` with centre of mass `cm`.
pub fn push_function(verts: &[(f64, f64)], cm: (f64, f64)) -> Option<StepFunction> {
    from_potential(|psi| support(verts, cm, psi))
}

/// The squeeze function of the convex polygon `verts`.
pub fn squeeze_function(verts: &[(f64, f64)]) -> Option<StepFunction> {
    let c = centroid(verts);
    from_potential(|psi| support(verts, c, psi) + support(verts, c, psi + PI))
}

fn golden(g: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let r = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - r * (b - a);
    let mut d = a + r * (b - a);
    let (mut gc, mut gd) = (g(c), g(d));
    for _ in 0..80 {
        if gc < gd {
            b = d;
            d = c;
            gd = gc;
            c = b - r * (b - a);
            gc = g(c);
        } else {
            a = c;
            c = d;
            gc = gd;
            d = a + r * (b - a);
            gd = g(d);
        }
    }
    0.5 * (a + b)
}

/// Refines a smooth maximum: golden section stops near `sqrt(ε)` on a smooth peak, so two
/// parabola fits through points `PARABOLA_STEP` apart bring it to about `1e-12`.
fn parabolic_max(g: &dyn Fn(f64) -> f64, mut x: f64) -> f64 {
    let h = PARABOLA_STEP;
    for _ in 0..2 {
        let (a, b, c) = (g(x - h), g(x), g(x + h));
        let den = a - 2.0 * b + c;
        if den < 0.0 {
            x += 0.5 * h * (a - c) / den;
        }
    }
    x
}

/// Builds the step function of the potential `g` (turning downhill).
pub fn from_potential(g: impl Fn(f64) -> f64) -> Option<StepFunction> {
    let n = SAMPLES;
    let dx = TAU / n as f64;
    let v: Vec<f64> = (0..n).map(|i| g(i as f64 * dx)).collect();
    let mut ext: Vec<(f64, bool)> = Vec::new(); // (angle, is_max)
    for i in 0..n {
        let (p, c, q) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
        let x = i as f64 * dx;
        if c > p && c >= q {
            let x0 = golden(&|t| -g(t), x - dx, x + dx);
            ext.push((parabolic_max(&g, x0).rem_euclid(TAU), true));
        } else if c < p && c <= q {
            ext.push((golden(&g, x - dx, x + dx).rem_euclid(TAU), false));
        }
    }
    ext.sort_by(|a, b| a.0.total_cmp(&b.0));
    let first_max = ext.iter().position(|e| e.1)?;
    ext.rotate_left(first_max);
    let m = ext.len();
    if m < 2 || m % 2 != 0 {
        return None;
    }
    let base = ext[0].0;
    let unwrap = |x: f64| base + (x - base).rem_euclid(TAU);
    let mut steps = Vec::new();
    for j in (0..m).step_by(2) {
        if !ext[j].1 || ext[j + 1].1 {
            return None; // not alternating
        }
        let from = unwrap(ext[j].0);
        let result = unwrap(ext[j + 1].0);
        let to = if j + 2 < m {
            unwrap(ext[j + 2].0)
        } else {
            base + TAU
        };
        if result - from < MIN_SEPARATION * dx || to - result < MIN_SEPARATION * dx {
            return None;
        }
        steps.push(Step { from, to, result });
    }
    Some(make_periodic(steps))
}

/// Finds the largest symmetry `2π/k` of the steps and rebuilds them exactly periodic.
fn make_periodic(steps: Vec<Step>) -> StepFunction {
    let n = steps.len();
    let at = |i: usize| {
        let s = steps[i % n];
        let o = (i / n) as f64 * TAU;
        (s.from + o, s.result + o)
    };
    let k = (1..=n)
        .rev()
        .find(|&k| {
            if n % k != 0 {
                return false;
            }
            let (sh, p) = (n / k, TAU / k as f64);
            (0..n).all(|i| {
                let (a, b) = (at(i), at(i + sh));
                (b.0 - a.0 - p).abs() < SYMMETRY_TOL && (b.1 - a.1 - p).abs() < SYMMETRY_TOL
            })
        })
        .expect("k = 1 always works");
    let (m, p) = (n / k, TAU / k as f64);
    let mut out = Vec::with_capacity(n);
    for j in 0..k {
        let o = j as f64 * p;
        for i in 0..m {
            let to = if i + 1 < m {
                steps[i + 1].from
            } else {
                steps[0].from + p
            };
            out.push(Step {
                from: steps[i].from + o,
                to: to + o,
                result: steps[i].result + o,
            });
        }
    }
    StepFunction {
        steps: out,
        period: p,
    }
}

/// Convex hull (counter-clockwise, no collinear points) by the monotone chain.
pub fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let chain = |it: &mut dyn Iterator<Item = (f64, f64)>| {
        let mut c: Vec<(f64, f64)> = Vec::new();
        for p in it {
            while c.len() >= 2 && cross(c[c.len() - 2], c[c.len() - 1], p) <= 1e-12 {
                c.pop();
            }
            c.push(p);
        }
        c.pop();
        c
    };
    let mut h = chain(&mut pts.iter().copied());
    h.extend(chain(&mut pts.iter().rev().copied()));
    h
}

/// Rotates `verts` by `a` about the origin.
pub fn rotate(verts: &[(f64, f64)], a: f64) -> Vec<(f64, f64)> {
    let (c, s) = (a.cos(), a.sin());
    verts
        .iter()
        .map(|&(x, y)| (c * x - s * y, s * x + c * y))
        .collect()
}

/// Random star-shaped polygons with `n` vertices in `vertices`: sorted random angles and
/// radii from 20 to 40 (the mechanics see their convex hull).
pub fn star_polygon(
    vertices: std::ops::Range<usize>,
) -> impl proptest::strategy::Strategy<Value = Vec<(f64, f64)>> {
    use proptest::prelude::*;
    vertices
        .prop_flat_map(|n| {
            (
                prop::collection::vec(0.0f64..1.0, n),
                prop::collection::vec(20.0f64..40.0, n),
            )
        })
        .prop_map(|(mut a, r)| {
            a.sort_by(f64::total_cmp);
            a.iter()
                .zip(&r)
                .map(|(t, r)| {
                    let t = t * TAU;
                    (r * t.cos(), r * t.sin())
                })
                .collect()
        })
}
