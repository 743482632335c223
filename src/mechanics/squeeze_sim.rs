//! The squeeze simulator: frictionless parallel jaws that both touch turn a part down its
//! width, event by event (used by the plans' evidence, [`crate::evidence`]).

use std::f64::consts::PI;

use crate::angle;
use crate::math::Vec2;

/// `v₊ − v₋` for the support vertices `v₊`, `v₋` of the hull in directions `±u(ψ)`.
fn support_pair(hull: &[Vec2], psi: f64) -> Vec2 {
    let (s, c) = psi.sin_cos();
    let (mut hi, mut lo) = (f64::NEG_INFINITY, f64::INFINITY);
    let (mut vhi, mut vlo) = (Vec2::zeros(), Vec2::zeros());
    for v in hull {
        let h = v.x * c + v.y * s;
        if h > hi {
            hi = h;
            vhi = *v;
        }
        if h < lo {
            lo = h;
            vlo = *v;
        }
    }
    vhi - vlo
}

/// The width `w(ψ)` of the hull along `ψ` and its derivative `w′(ψ)`.
fn width_and_slope(hull: &[Vec2], psi: f64) -> (f64, f64) {
    let (s, c) = psi.sin_cos();
    let d = support_pair(hull, psi);
    (d.x * c + d.y * s, -d.x * s + d.y * c)
}

/// Simulates a squeeze of frictionless parallel jaws both touching a part whose hull (about
/// its CM, counter-clockwise) has part-frame normal `psi` facing one jaw: the part turns
/// down the width until it reaches a minimum. Returns `(jaw closure, rotation of ψ)`; the
/// part's world orientation turns by minus that rotation. `None` when `psi` is at a
/// stationary point of the width (a balanced start) or the hull has fewer than 3 vertices.
///
/// The width is `⟨v₊ − v₋, u(ψ)⟩` for the pair of support vertices `v₊`, `v₋` in
/// directions `±u(ψ)`, which changes only where a hull edge is flush with a jaw (its normal
/// at `ψ` or `ψ + π`). Between those events `w″ = −w < 0`: the width has no interior
/// minimum, and a part turning down the width keeps turning down it until an event. So
/// the simulation steps from event to event in the direction of descent and stops at the
/// first event after which the width would rise: exact up to round-off, however narrow the
/// well (a fixed step would skip wells narrower than itself).
pub fn simulate_squeeze(hull: &[Vec2], psi: f64) -> Option<(f64, f64)> {
    let n = hull.len();
    if n < 3 {
        return None;
    }
    let (w0, _) = width_and_slope(hull, psi);
    // Events: every edge normal and its opposite, in [0, 2π), sorted.
    let mut events: Vec<f64> = Vec::with_capacity(2 * n);
    for i in 0..n {
        let d = hull[(i + 1) % n] - hull[i];
        let nu = d.y.atan2(d.x) - PI / 2.0;
        events.push(angle::normalize(nu));
        events.push(angle::normalize(nu + PI));
    }
    events.sort_by(f64::total_cmp);
    // One event for edges whose normals agree to round-off (parallel edges on both jaws).
    events.dedup_by(|b, a| *b - *a <= 1e-9);
    if events.len() > 1 && events[0] + 2.0 * PI - events[events.len() - 1] <= 1e-9 {
        events.pop();
    }
    let m = events.len();
    let fwd = |k: usize| (k + 1) % m;
    let back = |k: usize| (k + m - 1) % m;
    let ahead = |from: f64, to: f64| (to - from).rem_euclid(2.0 * PI);
    // The slope just after event k in direction `dir`: the support pair of the interval
    // there (found at its middle, away from the ties at its ends), evaluated at the event.
    let slope_after = |k: usize, dir: f64| {
        let e = events[k];
        let gap = if dir > 0.0 {
            ahead(e, events[fwd(k)])
        } else {
            ahead(events[back(k)], e)
        };
        let gap = if gap == 0.0 { 2.0 * PI } else { gap };
        let d = support_pair(hull, e + dir * 0.5 * gap);
        let (se, ce) = e.sin_cos();
        -d.x * se + d.y * ce
    };
    let base = angle::normalize(psi);
    // A start on an event (within round-off): decide from the slopes on both sides.
    let near = (0..m)
        .min_by(|&i, &j| {
            let di = ahead(base, events[i]).min(ahead(events[i], base));
            let dj = ahead(base, events[j]).min(ahead(events[j], base));
            di.total_cmp(&dj)
        })
        .expect("events");
    let on_event = ahead(base, events[near]).min(ahead(events[near], base)) <= 1e-9;
    let (dir, mut k) = if on_event {
        let right = slope_after(near, 1.0) < 0.0;
        let left = slope_after(near, -1.0) > 0.0;
        match (left, right) {
            (false, false) => {
                // A width minimum: the part stays.
                let (w1, _) = width_and_slope(hull, events[near]);
                let d = events[near] - base;
                let d = d - (2.0 * PI) * (d / (2.0 * PI)).round();
                return Some((w0 - w1, d));
            }
            (true, true) => return None, // a maximum: balanced
            (false, true) => (1.0, fwd(near)),
            (true, false) => (-1.0, back(near)),
        }
    } else {
        let (_, slope0) = width_and_slope(hull, psi);
        if slope0 == 0.0 || !slope0.is_finite() {
            return None;
        }
        let dir = -slope0.signum();
        if dir > 0.0 {
            (dir, events.partition_point(|&e| e <= base) % m)
        } else {
            (dir, back(events.partition_point(|&e| e < base) % m))
        }
    };
    let mut travelled = 0.0; // |rotation| so far
    let mut at = base;
    for _ in 0..=m {
        let e = events[k];
        travelled += if dir > 0.0 {
            ahead(at, e)
        } else {
            ahead(e, at)
        };
        at = e;
        if slope_after(k, dir) * dir >= 0.0 {
            let (w1, _) = width_and_slope(hull, e);
            return Some((w0 - w1, dir * travelled));
        }
        k = if dir > 0.0 { fwd(k) } else { back(k) };
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::rect;

    #[test]
    fn a_squeeze_of_a_rectangle_turns_to_its_narrow_width() {
        let p = rect();
        // 10° off the long side facing the jaw: turns back to ψ = 90° (width 25).
        let psi = (90.0f64 + 10.0).to_radians();
        let (closure, dpsi) = simulate_squeeze(p.hull(), psi).unwrap();
        let w0 = 60.0 * psi.cos().abs() + 25.0 * psi.sin().abs();
        assert!((closure - (w0 - 25.0)).abs() < 1e-9, "{closure}");
        assert!((dpsi + 10f64.to_radians()).abs() < 1e-9, "{dpsi}");
        // A start on a flush edge (a width minimum, within round-off) stays there, on
        // either side of the event.
        for psi in [
            PI / 2.0,
            PI / 2.0 + 1e-12,
            PI / 2.0 - 1e-12,
            0.0,
            3.0 * PI / 2.0,
        ] {
            let (closure, dpsi) = simulate_squeeze(p.hull(), psi).unwrap();
            assert!(
                closure.abs() < 1e-9 && dpsi.abs() < 1e-9,
                "{psi}: {closure} {dpsi}"
            );
        }
        // At a width maximum (the diagonal) the squeeze is balanced either way: no answer
        // is forced; just off it, each side goes to its own minimum.
        let diag = (25.0f64).atan2(60.0);
        let (_, a) = simulate_squeeze(p.hull(), diag - 1e-3).unwrap();
        let (_, b) = simulate_squeeze(p.hull(), diag + 1e-3).unwrap();
        assert!(a < 0.0 && b > 0.0, "{a} {b}");
    }
}
