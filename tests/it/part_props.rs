//! Property tests of the part model and the push/squeeze functions over random convex and
//! star-shaped polygons. Every check is against an independent computation: brute-force
//! maxima over *all* vertices (not the hull), a numerical descent of the brute-force
//! functions, a geometric stable-edge test, or the same part transformed.

use std::f64::consts::{PI, TAU};

use proptest::prelude::*;
use pushplan::analysis::PartAnalysis;
use pushplan::angle;
use pushplan::geometry::{GeometryError, Part};
use pushplan::io::parse_part;
use pushplan::mechanics::push::push_function;
use pushplan::mechanics::squeeze::squeeze_function;
use pushplan::mechanics::StepFunction;
use pushplan::{Tolerances, Vec2};

/// Convex: points on a circle at sorted random angles, stretched and sheared (affine maps
/// keep convexity).
fn convex() -> impl Strategy<Value = Vec<Vec2>> {
    (
        prop::collection::vec(0.0..TAU, 3..14),
        0.3f64..1.0,
        -0.5f64..0.5,
        5.0f64..60.0,
    )
        .prop_filter_map("angles too close", |(mut t, sy, shear, scale)| {
            t.sort_by(f64::total_cmp);
            let n = t.len();
            let ok = (0..n).all(|i| {
                let gap = if i + 1 == n {
                    t[0] + TAU - t[i]
                } else {
                    t[i + 1] - t[i]
                };
                gap > 0.05 && gap < PI - 0.05
            });
            ok.then(|| {
                t.iter()
                    .map(|&a| {
                        let (x, y) = (a.cos(), sy * a.sin());
                        Vec2::new(scale * (x + shear * y), scale * y)
                    })
                    .collect()
            })
        })
}

/// Star-shaped about the origin: sorted random angles, random radii.
fn star() -> impl Strategy<Value = Vec<Vec2>> {
    (3usize..20)
        .prop_flat_map(|n| {
            (
                prop::collection::vec(0.0..TAU, n),
                prop::collection::vec(0.3f64..1.0, n),
                5.0f64..60.0,
            )
        })
        .prop_filter_map("angles too close", |(mut t, r, scale)| {
            t.sort_by(f64::total_cmp);
            let n = t.len();
            let ok = (0..n).all(|i| {
                let gap = if i + 1 == n {
                    t[0] + TAU - t[i]
                } else {
                    t[i + 1] - t[i]
                };
                gap > 0.05 && gap < PI - 0.05
            });
            ok.then(|| {
                t.iter()
                    .zip(&r)
                    .map(|(&a, &r)| Vec2::new(scale * r * a.cos(), scale * r * a.sin()))
                    .collect()
            })
        })
}

fn polygon() -> impl Strategy<Value = Vec<Vec2>> {
    prop_oneof![convex(), star()]
}

fn part(v: Vec<Vec2>) -> Option<Part> {
    Part::new("p", "mm", v, None, &Tolerances::default()).ok()
}

/// Brute force over every vertex (not the hull): `max v·u(ψ)` about the CM.
fn rho_bf(p: &Part, psi: f64) -> f64 {
    let u = angle::unit(psi);
    let c = p.center_of_mass();
    p.vertices()
        .iter()
        .map(|v| (v - c).dot(&u))
        .fold(f64::MIN, f64::max)
}

fn w_bf(p: &Part, psi: f64) -> f64 {
    rho_bf(p, psi) + rho_bf(p, psi + PI)
}

/// Discrete steepest descent: walk by `h` while the function decreases, then halve `h`.
fn descend(f: impl Fn(f64) -> f64, mut x: f64) -> f64 {
    let mut h = 1e-4;
    let mut fx = f(x);
    while h > 1e-11 {
        let (fl, fr) = (f(x - h), f(x + h));
        if fl < fx && fl <= fr {
            x -= h;
            fx = fl;
        } else if fr < fx {
            x += h;
            fx = fr;
        } else {
            h /= 2.0;
        }
    }
    x
}

/// Normalized (breakpoint, result) pairs sorted by breakpoint.
fn pairs(f: &StepFunction) -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = f
        .steps
        .iter()
        .map(|s| (angle::normalize(s.from), angle::normalize(s.result)))
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0));
    v
}

fn same_function(a: &StepFunction, b: &StepFunction, shift: f64, eps: f64) -> Result<(), String> {
    if a.steps.len() != b.steps.len() {
        return Err(format!("{} vs {} steps", a.steps.len(), b.steps.len()));
    }
    if (a.period - b.period).abs() > eps {
        return Err(format!("periods {} vs {}", a.period, b.period));
    }
    let pa = pairs(a);
    for (from, result) in pa {
        let hit = b.steps.iter().any(|s| {
            angle::diff(s.from, from + shift).abs() < eps
                && angle::diff(s.result, result + shift).abs() < eps
        });
        if !hit {
            return Err(format!("no step at {from} -> {result} (+{shift})"));
        }
    }
    Ok(())
}

fn to_ron(v: &[Vec2], cm: Option<Vec2>) -> String {
    let vs: Vec<String> = v
        .iter()
        .map(|p| format!("({:?}, {:?})", p.x, p.y))
        .collect();
    let cm = cm.map_or("None".to_string(), |c| {
        format!("Some(({:?}, {:?}))", c.x, c.y)
    });
    format!(
        "Part(name: \"p\", units: \"mm\", vertices: [{}], center_of_mass: {cm})",
        vs.join(", ")
    )
}

fn has(problems: &[pushplan::io::PartProblem], pred: impl Fn(&GeometryError) -> bool) -> bool {
    problems
        .iter()
        .any(|p| p.geometry.as_ref().is_some_and(&pred))
}

proptest! {
    #![proptest_config(crate::proptest_config(96))]

    #[test]
    fn radius_and_width_pieces_match_brute_force(v in polygon(), psis in prop::collection::vec(-10.0f64..10.0, 20)) {
        let Some(p) = part(v) else { return Ok(()) };
        let tol = Tolerances::default();
        let rho = p.radius_function();
        let w = p.diameter_function(&tol);
        let eps = 1e-9 * p.radius();
        for psi in psis {
            prop_assert!((rho.eval(psi) - rho_bf(&p, psi)).abs() < eps);
            prop_assert!((w.eval(psi) - w_bf(&p, psi)).abs() < eps);
            prop_assert!((rho.eval(psi + TAU) - rho.eval(psi)).abs() < eps);
            prop_assert!((w.eval(psi + PI) - w.eval(psi)).abs() < eps);
        }
        // Every vertex lies inside the hull: ρ bounds each vertex's projection.
        for v in p.vertices() {
            let d = v - p.center_of_mass();
            prop_assert!(d.norm() <= p.radius() + eps);
        }
    }

    #[test]
    fn push_function_maps_stable_orientations_to_themselves(v in polygon()) {
        let Some(p) = part(v) else { return Ok(()) };
        let tol = Tolerances::default();
        let f = push_function(&p, &tol);
        f.check_invariants(tol.angle).map_err(TestCaseError::fail)?;
        for s in &f.steps {
            let r = f.eval(s.result, tol.angle);
            prop_assert!(r.is_some_and(|r| angle::diff(r, s.result).abs() < 1e-12));
        }
        // Independent geometric test: the hull edges onto which the CM projects with a
        // clear margin are exactly the results (near-degenerate edges are not judged).
        let h = p.hull();
        let m = h.len();
        let a = p.radius();
        for k in 0..m {
            let (pa, pb) = (h[k], h[(k + 1) % m]);
            let e = (pb - pa).normalize();
            let margin = (-pa.dot(&e)).min(pb.dot(&e));
            let n = (-e.x).atan2(e.y);
            let found = f.steps.iter().any(|s| angle::diff(s.result, n).abs() < 1e-9);
            // The well is at least sqrt(h² + m²) − h deep (the nearer end vertex's ρ);
            // wells shallower than MIN_WELL_DEPTH_RATIO · a are merged away on purpose.
            let h = pa.dot(&angle::unit(n));
            let depth = (h * h + margin * margin).sqrt() - h;
            if margin > 0.0 && depth > 2.0 * pushplan::tol::MIN_WELL_DEPTH_RATIO * a {
                prop_assert!(found, "stable edge {k} (margin {margin}) missing");
            } else if margin < -1e-6 * a {
                prop_assert!(!found, "unstable edge {k} (margin {margin}) reported");
            }
        }
    }

    #[test]
    fn step_functions_agree_with_numerical_descent(v in polygon(), starts in prop::collection::vec(0.0f64..TAU, 8)) {
        let Some(p) = part(v) else { return Ok(()) };
        let tol = Tolerances::default();
        for (f, g) in [
            (push_function(&p, &tol), &(|x| rho_bf(&p, x)) as &dyn Fn(f64) -> f64),
            (squeeze_function(&p, &tol), &(|x| w_bf(&p, x)) as &dyn Fn(f64) -> f64),
        ] {
            for &psi in &starts {
                if f.breakpoints().any(|b| angle::diff(b, psi).abs() < 1e-3) {
                    continue;
                }
                let want = descend(g, psi);
                let got = f.eval(psi, tol.angle).unwrap();
                if angle::diff(got, want).abs() < 1e-6 {
                    continue;
                }
                // Otherwise the descent stopped in a well shallower than the depth tolerance
                // that the library merges away on purpose: from `want` the function must reach
                // `got` without rising more than that tolerance, and not end higher.
                let depth = pushplan::tol::MIN_WELL_DEPTH_RATIO * p.radius();
                let d = angle::diff(got, want);
                let rise = (0..=2000)
                    .map(|i| g(want + d * i as f64 / 2000.0))
                    .fold(f64::MIN, f64::max)
                    - g(want);
                prop_assert!(
                    rise <= 1.01 * depth && g(got) <= g(want) + depth,
                    "ψ {psi}: step gives {got}, descent {want} (rise {rise}, depth tol {depth})"
                );
            }
        }
    }

    #[test]
    fn functions_invariant_under_translation_rotation_reversal_and_shift(
        v in polygon(), dx in -100.0f64..100.0, dy in -100.0f64..100.0, beta in 0.0f64..TAU, k in 0usize..20,
    ) {
        let tol = Tolerances::default();
        let Some(p) = part(v.clone()) else { return Ok(()) };
        let a = PartAnalysis::new(&p, &tol);
        let n = v.len();
        let rot = nalgebra::Rotation2::new(beta);
        let variants: Vec<(Vec<Vec2>, f64, &str)> = vec![
            (v.iter().map(|q| q + Vec2::new(dx, dy)).collect(), 0.0, "translation"),
            (v.iter().map(|q| rot * q).collect(), beta, "rotation"),
            (v.iter().rev().copied().collect(), 0.0, "reversal"),
            ((0..n).map(|i| v[(i + k) % n]).collect(), 0.0, "cyclic shift"),
        ];
        for (w, shift, what) in variants {
            let q = Part::new("q", "mm", w, None, &tol).map_err(|e| TestCaseError::fail(format!("{what}: {e}")))?;
            let b = PartAnalysis::new(&q, &tol);
            same_function(&a.push, &b.push, shift, 1e-7).map_err(|e| TestCaseError::fail(format!("{what} push: {e}")))?;
            same_function(&a.squeeze, &b.squeeze, shift, 1e-7).map_err(|e| TestCaseError::fail(format!("{what} squeeze: {e}")))?;
            prop_assert_eq!(a.stable_edges.len(), b.stable_edges.len());
            prop_assert!((p.radius() - q.radius()).abs() < 1e-9 * p.radius());
            prop_assert!((p.area() - q.area()).abs() < 1e-9 * p.area());
        }
    }

    #[test]
    fn every_bad_input_class_gives_its_error(v in convex(), i in 0usize..100) {
        let tol = Tolerances::default();
        prop_assume!(Part::new("p", "mm", v.clone(), None, &tol).is_ok());
        let n = v.len();
        let i = i % n;
        let check = |w: &[Vec2], cm: Option<Vec2>, pred: &dyn Fn(&GeometryError) -> bool, what: &str| -> Result<(), TestCaseError> {
            let e = parse_part(&to_ron(w, cm), "bad.ron").err().ok_or_else(|| TestCaseError::fail(format!("{what}: accepted")))?;
            prop_assert!(e.to_string().starts_with("bad.ron"), "{}", e);
            prop_assert!(has(e.problems(), pred), "{what}: {e}");
            Ok(())
        };
        // Too few vertices.
        check(&v[..2], None, &|g| matches!(g, GeometryError::TooFewVertices { count: 2 }), "too few")?;
        // NaN coordinate (RON writes it as NaN).
        let mut w = v.clone();
        w[i].y = f64::NAN;
        check(&w, None, &|g| *g == GeometryError::NonFiniteVertex { vertex: i }, "nan")?;
        // Repeated vertex.
        let mut w = v.clone();
        w.insert(i + 1, v[i]);
        check(&w, None, &|g| matches!(g, GeometryError::RepeatedVertex { .. }), "repeated")?;
        // Spike: ..., v_i, v_{i+1}, midpoint(v_i, v_{i+1}), ...
        let j = (i + 1) % n;
        let mut w: Vec<Vec2> = (0..n).map(|k| v[(i + k) % n]).collect();
        w.insert(2, (v[i] + v[j]) / 2.0);
        check(&w, None, &|g| *g == GeometryError::Spike { vertex: 1 }, "spike")?;
        // Self-intersection: swap two neighbours of a convex polygon with 4+ vertices.
        if n >= 4 {
            let mut w = v.clone();
            w.swap(i, j);
            check(&w, None, &|g| matches!(g, GeometryError::SelfIntersection { .. }), "bow tie")?;
        }
        // Zero area: everything on one line.
        let w: Vec<Vec2> = v.iter().map(|q| Vec2::new(q.x, 2.0 * q.x)).collect();
        check(&w, None, &|g| matches!(g, GeometryError::ZeroArea { .. } | GeometryError::RepeatedVertex { .. }), "zero area")?;
        // CM outside the hull and on its boundary.
        let far = v[i] * 3.0;
        check(&v, Some(far), &|g| matches!(g, GeometryError::CenterOfMassOutsideHull { .. }), "cm outside")?;
        check(&v, Some((v[i] + v[j]) / 2.0), &|g| matches!(g, GeometryError::CenterOfMassOnHullBoundary { .. }), "cm on boundary")?;
        check(&v, Some(Vec2::new(f64::INFINITY, 0.0)), &|g| *g == GeometryError::NonFiniteCenterOfMass, "cm inf")?;
    }

    #[test]
    fn garbage_text_never_panics(s in ".{0,200}", cut in 0usize..400) {
        let _ = parse_part(&s, "g.ron");
        let good = "Part(name: \"t\", units: \"mm\", vertices: [(0.0, 0.0), (4.0, 0.0), (0.0, 3.0)], center_of_mass: None)";
        let cut = cut.min(good.len());
        let _ = parse_part(&format!("{}{}{}", &good[..cut], s, &good[cut..]), "g.ron");
    }

    #[test]
    fn k_fold_symmetric_parts_have_matching_symmetry_and_periods(
        k in 2usize..7, base in prop::collection::vec((0.05f64..0.95, 0.4f64..1.0), 1..4), scale in 5.0f64..50.0,
    ) {
        // A star-shaped polygon: `base` points in one sector of 2π/k, repeated k times.
        let mut t: Vec<(f64, f64)> = base;
        t.sort_by(|a, b| a.0.total_cmp(&b.0));
        t.dedup_by(|a, b| (a.0 - b.0).abs() < 0.05);
        let sector = TAU / k as f64;
        let v: Vec<Vec2> = (0..k)
            .flat_map(|j| t.iter().map(move |&(f, r)| {
                let a = sector * (j as f64 + f);
                Vec2::new(scale * r * a.cos(), scale * r * a.sin())
            }))
            .collect();
        let p = part(v);
        prop_assume!(p.is_some());
        let p = p.unwrap();
        let tol = Tolerances::default();
        let a = PartAnalysis::new(&p, &tol);
        prop_assert_eq!(a.symmetry_order % k, 0, "order {} for k {}", a.symmetry_order, k);
        let kp = (TAU / a.push.period).round() as usize;
        let ks = (TAU / a.squeeze.period).round() as usize;
        prop_assert_eq!(kp % a.symmetry_order, 0);
        let lcm = if a.symmetry_order % 2 == 0 { a.symmetry_order } else { 2 * a.symmetry_order };
        prop_assert_eq!(ks % lcm, 0, "squeeze k {} for symmetry {}", ks, a.symmetry_order);
    }
}
