//! The closed forms of section 5 against the paper's own equations (solved here by plain
//! bisection, independently of the library), and the computed boundary against them at its
//! extremes: the tip, r_min, the disk crossing, the radii of curvature.

use std::f64::consts::PI;

use approx::assert_relative_eq;
use pushplan::mechanics::cor::{cor, CorKind};
use pushplan::mechanics::locus::{LocusShape, PushGeometry, Rotation};
use pushplan::mechanics::support::diametral_dipod;
use pushplan::{angle, Tolerances, Vec2};

fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let flo = f(lo);
    assert!(flo * f(hi) < 0.0, "no sign change in [{lo}, {hi}]");
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if (f(m) > 0.0) == (flo > 0.0) {
            lo = m;
        } else {
            hi = m;
        }
    }
    0.5 * (lo + hi)
}

/// A geometry with `α⃗·c = k` (and some tangential offset), `a = 1` unless given.
fn geom(a: f64, k: f64, alpha_deg: f64, offset: f64) -> PushGeometry {
    let al = alpha_deg.to_radians();
    let u = angle::unit(al);
    let c = k * u + offset * Vec2::new(-u.y, u.x);
    PushGeometry::new(a, c, al).unwrap()
}

const KS: [f64; 6] = [0.05, 0.2, 0.45, 0.69, 0.8, 0.95];

#[test]
fn r_min_solves_equation_29_at_eta_pi() {
    let tol = Tolerances::default();
    for &a in &[0.5, 1.0, 3.0] {
        for &kk in &KS {
            let k = kk * a;
            let g = geom(a, k, 70.0, 0.3);
            // equation 29 with cos η = −1, L = k − r: r²(a + r) + (r − a)L² + 2r²L = 0.
            let f = |r: f64| {
                let l = k - r;
                r * r * (a + r) + (r - a) * l * l + 2.0 * r * r * l
            };
            let r = bisect(1e-9 * a, k.min(a) * 0.999_999, f);
            assert_relative_eq!(g.r_min(&tol).unwrap(), r, max_relative = 1e-9);
        }
    }
}

#[test]
fn r_tip_solves_equation_23_for_the_perpendicular_dipod() {
    let tol = Tolerances::default();
    for &kk in &KS {
        let (a, k) = (2.0, 2.0 * kk);
        let g = geom(a, k, 110.0, -0.4);
        // ω = π/2: |q| = r³/(r² + a²) must equal r²/(k + r) (equation 23 with η = 0).
        let r = bisect(a, 1e3 * a, |r| {
            r.powi(3) / (r * r + a * a) - r * r / (k + r)
        });
        assert_relative_eq!(g.r_tip(&tol).unwrap(), r, max_relative = 1e-9);
        // Tip at polar angle π + α (CW, 0 < α < π).
        assert_eq!(g.rotation(&tol), Rotation::Cw);
        assert!(angle::diff(g.tip_angle(&tol).unwrap(), PI + 110f64.to_radians()).abs() < 1e-12);
    }
}

#[test]
fn boundary_reaches_the_closed_form_extremes() {
    let tol = Tolerances::default();
    for &kk in &KS {
        let g = geom(1.0, kk, 80.0, 0.2);
        let b = g.boundary(2048, &tol).unwrap();
        let e = g.axis();
        let far = b.points().iter().map(|p| p.norm()).fold(0.0, f64::max);
        let near_contact = b.points().iter().map(|p| e.dot(p)).fold(f64::MIN, f64::max);
        let rt = g.r_tip(&tol).unwrap();
        assert_relative_eq!(far, rt, max_relative = 1e-9);
        assert_relative_eq!(near_contact, g.r_min(&tol).unwrap(), max_relative = 1e-9);
        // The equation 30 branch crosses the disk at the equation 32 angle: the polyline vertex
        // nearest ρ = a on the inner side has that φ.
        let phis = b.half_phis();
        let rhos: Vec<f64> = b.points()[..phis.len()].iter().map(|p| p.norm()).collect();
        let cross = g.disk_crossing_phi(&tol).unwrap();
        let i = (0..phis.len())
            .filter(|&i| rhos[i] <= 1.0 + 1e-12)
            .min_by(|&i, &j| phis[i].total_cmp(&phis[j]))
            .unwrap();
        if g.shape(&tol) == Some(LocusShape::TipBranch) {
            assert!(
                (phis[i] - cross).abs() < 1e-9,
                "k = {kk}: {} vs {cross}",
                phis[i]
            );
        }
        // Continuity: no jump between consecutive vertices larger than a tenth of a.
        for w in b.points().windows(2) {
            assert!((w[1] - w[0]).norm() < 0.1 + 0.05 * rt, "jump at k = {kk}");
        }
    }
}

#[test]
fn equation_32_is_where_equation_29_meets_the_rim() {
    let tol = Tolerances::default();
    for &kk in &KS {
        let (a, k) = (1.5, 1.5 * kk);
        let g = geom(a, k, 60.0, 0.0);
        // equation 29 at r = a: a²·2a − 2a² L cos η = 0 with L = k + a cos η → cos η solves
        // a − (k + a x) x = 0.
        let x = bisect(0.0, 1.0, |x| a - (k + a * x) * x);
        assert_relative_eq!(
            g.disk_crossing_phi(&tol).unwrap().cos(),
            x,
            max_relative = 1e-9
        );
    }
}

/// Radius of the circle through three points.
fn circumradius(p: Vec2, q: Vec2, r: Vec2) -> f64 {
    let a = (q - r).norm();
    let b = (p - r).norm();
    let c = (p - q).norm();
    let area2 = (q - p).perp(&(r - p)).abs();
    a * b * c / (2.0 * area2)
}

#[test]
fn radius_of_curvature_matches_eq34_at_r_min_and_not_eq42_at_the_tip() {
    let tol = Tolerances::default();
    for &kk in &[0.2, 0.45, 0.8] {
        let g = geom(1.0, kk, 90.0, 0.1);
        let b = g.boundary(8192, &tol).unwrap();
        let p = b.points();
        let n = p.len();
        let h = n / 2;
        // Near the tip (vertex 0) and near r_min (vertex h); a few vertices either side.
        let s_tip = circumradius(p[n - 3], p[0], p[3]);
        let s_min = circumradius(p[h - 3], p[h], p[h + 3]);
        assert_relative_eq!(
            s_min,
            g.min_radius_of_curvature(&tol).unwrap(),
            max_relative = 1e-5
        );
        // At the tip the boundary has a⁴/(2 r_tip³), not the paper's equation 42 (module docs of
        // `locus`): checked here from the polyline and below from dipod CORs.
        assert_relative_eq!(
            s_tip,
            g.tip_radius_of_curvature(&tol).unwrap(),
            max_relative = 1e-4
        );
        let eq42 = g.tip_radius_of_curvature_eq42(&tol).unwrap();
        assert!(eq42 > 1.5 * s_tip, "eq. 42 now agrees? {eq42} vs {s_tip}");
        // Independent of the equation 36 root search: circle through the Newton CORs of the
        // diametral dipods at the tip and δ either side of it.
        let e = g.axis();
        let w0 = e.y.atan2(e.x) + PI / 2.0;
        let c = |dw: f64| {
            cor(&diametral_dipod(1.0, w0 + dw), g.c(), g.alpha(), &tol)
                .unwrap()
                .cor
                .unwrap()
        };
        // Step small enough that the three CORs are within s/50 of each other (the expected
        // value only picks the step; the comparison below is against it).
        let mut d = 1e-2;
        while (c(d) - c(0.0)).norm() > 0.02 * g.tip_radius_of_curvature(&tol).unwrap() {
            d *= 0.5;
        }
        let s_dip = circumradius(c(-d), c(0.0), c(d));
        assert_relative_eq!(
            s_dip,
            g.tip_radius_of_curvature(&tol).unwrap(),
            max_relative = 5e-4
        );
    }
}

#[test]
fn perpendicular_diametral_dipod_turns_about_the_tip() {
    // The extremal dipod ±a e⊥ (ω = π/2, figure 4-6): its energy-minimizing COR, found by
    // Newton, is the closed-form tip.
    let tol = Tolerances::default();
    for &kk in &[0.1, 0.3, 0.6, 0.9] {
        for &alpha in &[50.0, 90.0, 135.0, 250.0] {
            let g = geom(1.0, kk, alpha, 0.25);
            let e = g.axis();
            let s = diametral_dipod(1.0, e.y.atan2(e.x) + PI / 2.0);
            let sol = cor(&s, g.c(), g.alpha(), &tol).unwrap();
            assert_eq!(sol.kind, CorKind::Smooth);
            let tip = g.tip_point(&tol).unwrap();
            assert!(
                (sol.cor.unwrap() - tip).norm() < 1e-8,
                "{:?} vs {tip:?}",
                sol.cor
            );
        }
    }
}

#[test]
fn diametral_dipods_lie_on_the_outer_boundary() {
    // Paper, section 4.4: the outer boundary is generated by diametral dipods. Their CORs
    // (by Newton, independent of the equation 36 root search) must be on the boundary.
    let tol = Tolerances::default();
    for &kk in &[0.2, 0.5, 0.8] {
        let g = geom(1.0, kk, 75.0, -0.3);
        let b = g.boundary(4096, &tol).unwrap();
        for i in 0..90 {
            let s = diametral_dipod(1.0, i as f64 * PI / 90.0);
            let sol = cor(&s, g.c(), g.alpha(), &tol).unwrap();
            let r = sol.cor.unwrap();
            if r.norm() > 1.0 + 1e-6 {
                let ex = b.containment(r).radial_excess;
                assert!(
                    ex.abs() < 2.0 * b.max_sagitta() + 1e-7,
                    "k={kk} i={i} excess {ex}"
                );
            }
        }
    }
}

#[test]
fn slowest_rotation_is_at_the_tip_for_k_below_a_and_on_the_rim_above() {
    // The paper says r_tip is the farthest COR, hence the largest lever arm α·(c − r).
    // Checked numerically against the boundary's refined support function and against a
    // dense polyline; for α·c ≥ a the tip is not on the boundary and the rim point −a e wins.
    let tol = Tolerances::default();
    for &kk in &[0.02, 0.1, 0.3, 0.5, 0.7, 0.75, 0.9, 0.99] {
        for &alpha in &[30.0, 90.0, 160.0] {
            let g = geom(1.0, kk, alpha, 0.5);
            let s = g.slowest_rotation(&tol).unwrap().unwrap();
            let rt = g.r_tip(&tol).unwrap();
            assert_relative_eq!(s.lever_arm, kk + rt, max_relative = 1e-10);
            let dense = g.boundary(8192, &tol).unwrap();
            let e = g.axis();
            let best = dense
                .points()
                .iter()
                .map(|p| e.dot(&(g.c() - p)))
                .fold(f64::MIN, f64::max);
            assert!(
                best <= kk + rt + 1e-9,
                "polyline beats the tip: {best} > {}",
                kk + rt
            );
        }
    }
    for &kk in &[1.0, 1.3, 3.0] {
        let g = geom(1.0, kk, 90.0, 0.0);
        assert_eq!(g.shape(&tol), Some(LocusShape::RimOnly));
        let s = g.slowest_rotation(&tol).unwrap().unwrap();
        assert_relative_eq!(s.lever_arm, kk + 1.0, max_relative = 1e-10);
    }
}

#[test]
fn ccw_is_the_mirror_of_cw() {
    let tol = Tolerances::default();
    let cw = geom(1.0, 0.4, 90.0, 0.2);
    let ccw = geom(1.0, -0.4, 90.0, 0.2);
    assert_eq!(cw.rotation(&tol), Rotation::Cw);
    assert_eq!(ccw.rotation(&tol), Rotation::Ccw);
    let (b1, b2) = (
        cw.boundary(64, &tol).unwrap(),
        ccw.boundary(64, &tol).unwrap(),
    );
    // Reflection across the line through the CM perpendicular to α⃗ (here the x axis); the
    // reflection reverses the order of the vertices.
    let (p, q) = (b1.points(), b2.points());
    let n = p.len();
    for i in 0..n {
        let m = Vec2::new(p[i].x, -p[i].y);
        assert!(
            (m - q[(n - i) % n]).norm() < 1e-12,
            "vertex {i}: {m:?} vs {:?}",
            q[(n - i) % n]
        );
    }
    assert!((ccw.tip_point(&tol).unwrap() - Vec2::new(0.0, 2.5)).norm() < 1e-12);
}

#[test]
fn bad_geometry_is_an_error_and_translation_has_no_locus() {
    let tol = Tolerances::default();
    assert!(PushGeometry::new(0.0, Vec2::zeros(), 1.0).is_err());
    assert!(PushGeometry::new(-1.0, Vec2::zeros(), 1.0).is_err());
    assert!(PushGeometry::new(f64::NAN, Vec2::zeros(), 1.0).is_err());
    assert!(PushGeometry::new(1.0, Vec2::new(f64::INFINITY, 0.0), 1.0).is_err());
    assert!(PushGeometry::new(1.0, Vec2::zeros(), f64::NAN).is_err());
    assert!(PushGeometry::new(1.0, Vec2::zeros(), 0.0).is_err());
    let t = PushGeometry::new(1.0, Vec2::new(0.7, 0.0), PI / 2.0).unwrap();
    assert_eq!(t.rotation(&tol), Rotation::Translation);
    assert!(t.r_tip(&tol).is_none() && t.r_min(&tol).is_none());
    assert!(t.boundary(64, &tol).is_err());
    assert!(t.slowest_rotation(&tol).unwrap().is_none());
}

#[test]
fn quotient_locus_inside_is_the_equation_20_circle() {
    // For |r| < a: the dipod with one leg at the COR (any direction) and one at −a r̂
    // sweeps a circle of radius b = a r/(r + a) (equation 20); compute q = r² v/d directly.
    let g = geom(1.0, 0.5, 90.0, 0.0);
    let r = Vec2::new(0.3, -0.2);
    let q = g.quotient_boundary(r, 64).unwrap();
    let rr = r.norm();
    let b = rr / (rr + 1.0);
    let centre = -rr * r / (rr + 1.0);
    for p in &q {
        assert_relative_eq!((p - centre).norm(), b, max_relative = 1e-12);
    }
    // Outside: each point is r² v/d of a diametral dipod, computed here from the points.
    let r = Vec2::new(1.5, 0.7);
    let q = g.quotient_boundary(r, 16).unwrap();
    let rh = r / r.norm();
    for (i, p) in q.iter().enumerate() {
        let w = i as f64 / 16.0 * PI;
        let dir = angle::unit(rh.y.atan2(rh.x) + w);
        let (w1, w2) = (dir, -dir);
        let v = 0.5 * ((w1 - r) / (w1 - r).norm() + (w2 - r) / (w2 - r).norm());
        let d = 0.5 * ((w1 - r).norm() + (w2 - r).norm());
        assert!((p - r.norm_squared() * v / d).norm() < 1e-12);
    }
}
