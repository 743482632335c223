//! Property tests: CORs of random supports (by Newton, independent of the boundary
//! construction) never fall outside the COR-locus boundary; their extremes approach r_tip and
//! r_min; the Newton COR satisfies equation 8 and matches a derivative-free minimization;
//! sampling is reproducible whatever the thread count.
//!
//! Counts: the proptest runs 32 geometries × (4096 tripods + 1024 k-point + 1024 rim-corner
//! tripods), i.e. 131,072 random tripods, plus the fixed-geometry tests below.

use std::f64::consts::PI;

use proptest::prelude::*;
use pushplan::mechanics::cor::{cor, cor_from, CorKind};
use pushplan::mechanics::locus::{LocusShape, PushGeometry};
use pushplan::mechanics::sample::{chunk_rng, sample_cors, SupportKind};
use pushplan::mechanics::support::{Support, SupportSampler};
use pushplan::{angle, Tolerances, Vec2};

fn geometry(a: f64, k_over_a: f64, offset: f64, alpha: f64) -> PushGeometry {
    let u = angle::unit(alpha);
    let c = a * (k_over_a * u + offset * Vec2::new(-u.y, u.x));
    PushGeometry::new(a, c, alpha).unwrap()
}

proptest! {
    #![proptest_config(crate::proptest_config(32))]
    #[test]
    fn random_supports_never_leave_the_boundary(
        a in 0.1f64..10.0,
        k in prop_oneof![0.03f64..0.7, 0.7f64..1.0, 1.0f64..2.0, -1.0f64..-0.03],
        offset in -1.5f64..1.5,
        alpha in prop_oneof![0.1f64..3.04, 3.24f64..6.18],
        seed in any::<u64>(),
    ) {
        let tol = Tolerances::default();
        let g = geometry(a, k, offset, alpha);
        let b = g.boundary(4096, &tol).unwrap();
        let disk = SupportSampler::disk(a).unwrap();
        for (kind, m) in [
            (SupportKind::Tripod, 4096),
            (SupportKind::KPoint(3 + (seed % 5) as usize), 1024),
            (SupportKind::CornerTripod, 1024),
        ] {
            let st = sample_cors(&g, &b, &disk, kind, m, seed, &tol).unwrap();
            prop_assert_eq!(st.count, m);
            prop_assert_eq!(st.outside, 0, "{:?}: max excess {} (tolerance {})", kind, st.max_excess, st.tolerance);
        }
    }
}

#[test]
fn extremes_approach_r_tip_and_r_min() {
    let tol = Tolerances::default();
    let disk = SupportSampler::disk(1.0).unwrap();
    for &k in &[0.3, 0.6, 0.9] {
        let g = geometry(1.0, k, 0.4, 1.2);
        let b = g.boundary(4096, &tol).unwrap();
        let rt = g.r_tip(&tol).unwrap();
        let rm = g.r_min(&tol).unwrap();
        // The farthest CORs come from rim-corner tripods (near-dipods); the nearest
        // approach to the contact side from interior tripods.
        let corner =
            sample_cors(&g, &b, &disk, SupportKind::CornerTripod, 100_000, 5, &tol).unwrap();
        let inner = sample_cors(&g, &b, &disk, SupportKind::Tripod, 100_000, 6, &tol).unwrap();
        assert!(corner.max_distance <= rt * (1.0 + 1e-9));
        assert!(
            corner.max_distance >= 0.999 * rt,
            "k={k}: {} vs r_tip {rt}",
            corner.max_distance
        );
        assert!(inner.max_toward_contact <= rm * (1.0 + 1e-9));
        assert!(
            inner.max_toward_contact >= 0.93 * rm,
            "k={k}: {} vs r_min {rm}",
            inner.max_toward_contact
        );
        // The slowest sampled rotation never beats the locus bound, and gets close.
        let bound = b.slowest_rotation().unwrap().lever_arm;
        assert!(corner.max_lever_arm <= bound * (1.0 + 1e-9));
        assert!(corner.max_lever_arm >= 0.999 * bound);
    }
}

#[test]
fn tripods_reach_the_outer_boundary_in_every_direction() {
    // The paper's claim (section 4): dipods generate the boundary, and tripods fill the
    // locus. Bin sampled CORs of rim-corner and interior tripods by direction; in every bin
    // where the boundary is on or outside the rim (|φ| below the equation 32 crossing), the
    // farthest one reaches it. (Inside the
    // disk, random tripods approach the equation 30 branch only slowly: ~0.95 of it in 120,000
    // samples near the disk crossing; that branch is checked exactly by the next test.)
    let tol = Tolerances::default();
    let disk = SupportSampler::disk(1.0).unwrap();
    for &k in &[0.4, 0.8, 1.2] {
        let g = geometry(1.0, k, -0.2, 1.7);
        let b = g.boundary(4096, &tol).unwrap();
        let bins = 24;
        let mut best = vec![f64::NAN; bins];
        for (kind, seed) in [
            (SupportKind::CornerTripod, 11u64),
            (SupportKind::Tripod, 12),
        ] {
            let mut rng = chunk_rng(seed, 0);
            let mut prev = None;
            for _ in 0..60_000 {
                let s = match kind {
                    SupportKind::CornerTripod => disk.corner_tripod(&mut rng).unwrap(),
                    _ => disk.tripod(&mut rng).unwrap(),
                };
                let sol = cor_from(&s, g.c(), g.alpha(), prev, &tol).unwrap();
                let r = sol.cor.unwrap();
                if sol.kind == CorKind::Smooth {
                    prev = Some(r);
                }
                let (_, phi) = g.to_local_polar(r);
                let i = (((phi.abs() / PI) * bins as f64) as usize).min(bins - 1);
                let c = b.containment(r);
                let bin_top = (i + 1) as f64 * PI / bins as f64;
                if bin_top <= g.disk_crossing_phi(&tol).unwrap() {
                    let v = r.norm() / c.boundary_rho;
                    best[i] = if best[i].is_nan() { v } else { best[i].max(v) };
                }
            }
        }
        let checked: Vec<f64> = best.iter().copied().filter(|v| !v.is_nan()).collect();
        assert!(
            checked.len() >= 3,
            "k={k}: only {} bins outside the disk",
            checked.len()
        );
        for (i, v) in best.iter().enumerate().filter(|(_, v)| !v.is_nan()) {
            assert!(
                *v >= 0.99,
                "k={k}: bin {i} reaches only {v:.4} of the boundary"
            );
            assert!(*v <= 1.0 + 1e-6);
        }
    }
}

#[test]
fn equation_30_branch_is_exactly_where_the_eq20_dipod_stops_pinning_the_cor() {
    // Inside the disk the boundary is generated by dipods with one leg at the COR and one at
    // −a r̂ (figure 4-5). Just inside the equation 30 curve such a dipod's COR is its inner leg
    // (subgradient test); just outside, it is not. Independent of the equation 30 formula.
    let tol = Tolerances::default();
    for &k in &[0.3, 0.8, 1.5] {
        let g = geometry(1.0, k, 0.6, 2.2);
        let b = g.boundary(256, &tol).unwrap();
        let mut checked = 0;
        for p in b.points() {
            let rho = p.norm();
            if rho >= 1.0 - 1e-3 {
                continue;
            }
            for (f, pinned) in [(1.0 - 1e-5, true), (1.0 + 1e-5, false)] {
                let w = f * p;
                let far = -(1.0 / rho) * p;
                let s = Support::new(vec![w, far], vec![1.0, w.norm()], &tol).unwrap();
                let sol = cor(&s, g.c(), g.alpha(), &tol).unwrap();
                assert_eq!(
                    sol.kind == CorKind::AtSupportPoint(0),
                    pinned,
                    "k={k}, boundary point {p:?} scaled by {f}"
                );
            }
            checked += 1;
        }
        assert!(checked > 20);
    }
}

/// A derivative-free minimization of E on a shrinking grid (no gradient, no Newton).
fn grid_min(s: &Support, g: &PushGeometry) -> Vec2 {
    let e = g.axis();
    let k = e.dot(&g.c());
    let en = |r: Vec2| {
        let l = k - e.dot(&r);
        if l <= 0.0 {
            f64::INFINITY
        } else {
            s.distance_moment(r) / l
        }
    };
    let span = 2.0 * (g.a() + g.a() * g.a() / k);
    let mut best = Vec2::zeros();
    let mut h = span / 40.0;
    let mut centre = Vec2::zeros();
    let mut bv = f64::INFINITY;
    for _ in 0..60 {
        for i in -40..=40 {
            for j in -40..=40 {
                let p = centre + h * Vec2::new(i as f64, j as f64);
                let v = en(p);
                if v < bv {
                    bv = v;
                    best = p;
                }
            }
        }
        centre = best;
        h *= 0.25;
        if h < 1e-13 * span {
            break;
        }
    }
    best
}

#[test]
fn newton_cor_satisfies_equation_8_and_matches_a_grid_search() {
    let tol = Tolerances::default();
    let disk = SupportSampler::disk(1.0).unwrap();
    let mut rng = chunk_rng(99, 0);
    let mut smooth = 0;
    let mut at_point = 0;
    for n in 0..120 {
        let k = [0.2, 0.5, 0.8, 1.3][n % 4];
        let g = geometry(1.0, k, 0.3, 0.9 + n as f64 * 0.05);
        let s = if n % 3 == 0 {
            disk.k_point(&mut rng, 5).unwrap()
        } else {
            disk.tripod(&mut rng).unwrap()
        };
        let sol = cor(&s, g.c(), g.alpha(), &tol).unwrap();
        let r = sol.cor.unwrap();
        let e = g.axis();
        let l = e.dot(&(g.c() - r));
        assert!(l > 0.0);
        match sol.kind {
            CorKind::Smooth => {
                smooth += 1;
                // Equation 8: d α⃗ = v (α⃗·(c − r)) (mirrored sense).
                let d = s.distance_moment(r);
                let v = s.direction_moment(r);
                assert!(
                    (d * e - l * v).norm() < 1e-8,
                    "eq. 8 residual {}",
                    (d * e - l * v).norm()
                );
            }
            CorKind::AtSupportPoint(i) => {
                at_point += 1;
                assert_eq!(r, s.points()[i]);
            }
            CorKind::Translation => unreachable!(),
        }
        let gm = grid_min(&s, &g);
        assert!(
            (gm - r).norm() < 1e-6 * (1.0 + r.norm()),
            "Newton {r:?} vs grid {gm:?}"
        );
    }
    assert!(
        smooth > 20 && at_point > 20,
        "smooth {smooth}, at a support point {at_point}"
    );
}

#[test]
fn newton_converges_from_any_start_in_the_half_plane() {
    let tol = Tolerances::default();
    let disk = SupportSampler::disk(1.0).unwrap();
    let mut rng = chunk_rng(7, 3);
    for n in 0..200 {
        let g = geometry(1.0, [0.05, 0.4, 0.9][n % 3], -0.5, 2.0);
        let s = disk.tripod(&mut rng).unwrap();
        let reference = cor(&s, g.c(), g.alpha(), &tol).unwrap().cor.unwrap();
        let e = g.axis();
        for &(dist, ang) in &[
            (0.0, 0.0),
            (5.0, 1.0),
            (50.0, 3.5),
            (0.9, 5.0),
            (300.0, 4.7),
        ] {
            let mut start = dist * angle::unit(ang);
            if e.dot(&(g.c() - start)) <= 0.0 {
                start = -start;
            }
            let sol = cor_from(&s, g.c(), g.alpha(), Some(start), &tol).unwrap();
            let r = sol.cor.unwrap();
            assert!(
                (r - reference).norm() < 1e-7 * (1.0 + r.norm()),
                "start {start:?}: {r:?} vs {reference:?}"
            );
            assert!(sol.iterations <= 60);
        }
    }
}

#[test]
fn translation_is_a_distinct_result() {
    let tol = Tolerances::default();
    let s = SupportSampler::disk(1.0)
        .unwrap()
        .tripod(&mut chunk_rng(1, 1))
        .unwrap();
    let sol = cor(&s, Vec2::new(0.6, 0.0), PI / 2.0, &tol).unwrap();
    assert_eq!(sol.kind, CorKind::Translation);
    assert!(sol.cor.is_none() && sol.energy.is_none());
    assert_eq!(sol.rotation_rate(Vec2::new(0.6, 0.0), PI / 2.0), 0.0);
}

#[test]
fn polygon_supports_stay_in_the_polygon_and_inside_the_disk_locus() {
    // An L-shaped (non-convex) part, CM at the origin; its circumscribed disk bounds it.
    let tol = Tolerances::default();
    let raw = [
        (0.0, 0.0),
        (4.0, 0.0),
        (4.0, 1.0),
        (1.0, 1.0),
        (1.0, 3.0),
        (0.0, 3.0),
    ];
    // Area centroid of the L: (1.7/1.0...) computed from the two rectangles.
    let (a1, c1) = (4.0, Vec2::new(2.0, 0.5));
    let (a2, c2) = (2.0, Vec2::new(0.5, 2.0));
    let cm = (a1 * c1 + a2 * c2) / (a1 + a2);
    let poly: Vec<Vec2> = raw.iter().map(|&(x, y)| Vec2::new(x, y) - cm).collect();
    let a = poly.iter().map(|p| p.norm()).fold(0.0, f64::max);
    let sampler = SupportSampler::polygon(&poly, &tol).unwrap();
    let g = geometry(a, 0.35, 0.2, 1.1);
    let b = g.boundary(4096, &tol).unwrap();
    for kind in [
        SupportKind::Tripod,
        SupportKind::KPoint(6),
        SupportKind::CornerTripod,
    ] {
        let st = sample_cors(&g, &b, &sampler, kind, 20_000, 3, &tol).unwrap();
        assert_eq!(st.outside, 0, "{kind:?}");
    }
    let mut rng = chunk_rng(4, 0);
    for _ in 0..500 {
        let s = sampler.k_point(&mut rng, 4).unwrap();
        for p in s.points() {
            let q = p + cm;
            let in_l = (q.x >= 0.0 && q.x <= 4.0 && q.y >= 0.0 && q.y <= 1.0)
                || (q.x >= 0.0 && q.x <= 1.0 && q.y >= 0.0 && q.y <= 3.0);
            assert!(in_l, "{q:?} outside the L");
        }
    }
}

#[test]
fn sampling_is_reproducible_whatever_the_thread_count() {
    let tol = Tolerances::default();
    let g = geometry(1.0, 0.5, 0.1, 1.3);
    let b = g.boundary(512, &tol).unwrap();
    let disk = SupportSampler::disk(1.0).unwrap();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| sample_cors(&g, &b, &disk, SupportKind::Tripod, 20_000, 42, &tol).unwrap())
    };
    assert_eq!(run(1), run(2));
    assert_eq!(run(1), run(3));
    assert_ne!(
        run(2),
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| sample_cors(&g, &b, &disk, SupportKind::Tripod, 20_000, 43, &tol).unwrap())
    );
}

#[test]
fn rim_only_locus_stays_in_the_disk() {
    // α·c ≥ a: the tip a²/(α·c) is not a boundary point and the locus is inside the disk.
    let tol = Tolerances::default();
    let g = geometry(1.0, 1.4, 0.0, 1.0);
    assert_eq!(g.shape(&tol), Some(LocusShape::RimOnly));
    let b = g.boundary(2048, &tol).unwrap();
    let disk = SupportSampler::disk(1.0).unwrap();
    let st = sample_cors(&g, &b, &disk, SupportKind::CornerTripod, 50_000, 8, &tol).unwrap();
    assert!(st.max_distance <= 1.0 + 1e-12);
    assert!(st.max_distance >= 0.999);
    assert_eq!(st.outside, 0);
}
