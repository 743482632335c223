//! The alignment bound against the quasi-static simulator: the paper's example with random
//! disk supports and diametral dipods, and random parts with random and corner supports.
//! Run with `--nocapture` to see the tightness statistics.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use pushplan::geometry::Part;
use pushplan::mechanics::align::{align, disk_exact_bound, orientation_after, psi_facing_fence};
use pushplan::mechanics::distance::DiskFence;
use pushplan::mechanics::push::{push_function, world_result};
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::simulate::{simulate_disk, simulate_part, SimOptions, STEP_TOLERANCE};
use pushplan::mechanics::support::{corner_tripods, diametral_dipod, Support, SupportSampler};
use pushplan::{angle, Tolerances, Vec2};
use rand::Rng;
use rayon::prelude::*;

fn opts(h: f64) -> SimOptions {
    SimOptions {
        max_step: h,
        record: false,
    }
}

/// Largest simulated advance over `supports` for the disk geometry.
fn disk_max(g: &DiskFence, b0: f64, b1: f64, supports: &[Support], h: f64) -> (f64, f64) {
    let tol = Tolerances::default();
    supports
        .par_iter()
        .map(|s| simulate_disk(g, b0, b1, s, &opts(h), &tol).unwrap().advance)
        .fold(
            || (f64::INFINITY, 0.0f64),
            |(lo, hi), x| (lo.min(x), hi.max(x)),
        )
        .reduce(|| (f64::INFINITY, 0.0), |a, b| (a.0.min(b.0), a.1.max(b.1)))
}

#[test]
fn papers_example_simulated_advance_stays_under_the_exact_bound_and_exceeds_eq45() {
    let g = DiskFence::new(1.0, 0.8125, 70f64.to_radians()).unwrap();
    let (b0, b1) = (40f64.to_radians(), 60f64.to_radians());
    let b = disk_exact_bound(&g, b0, b1).unwrap();
    // The paper's printed value of equation 45.
    assert!((b.paper_eq45.unwrap() - 1.054).abs() < 5e-4);
    let sampler = SupportSampler::disk(1.0).unwrap();
    let mut supports: Vec<Support> = Vec::new();
    let mut rng = chunk_rng(7, 0);
    for _ in 0..2000 {
        supports.push(sampler.tripod(&mut rng).unwrap());
    }
    for _ in 0..2000 {
        supports.push(sampler.corner_tripod(&mut rng).unwrap());
    }
    let dipods: Vec<Support> = (0..720)
        .map(|i| diametral_dipod(1.0, i as f64 * PI / 720.0))
        .collect();
    let h = (b1 - b0) / 400.0;
    let (lo_r, hi_r) = disk_max(&g, b0, b1, &supports, h);
    let (lo_d, hi_d) = disk_max(&g, b0, b1, &dipods, h);
    let hi = hi_r.max(hi_d);
    println!(
        "paper example: eq45 {:.4}a, eq45+48 {:.4}a, exact {:.4}a; simulated random/rim tripods [{lo_r:.4}, {hi_r:.4}]a, diametral dipods [{lo_d:.4}, {hi_d:.4}]a; worst dipod / bound = {:.4}",
        b.paper_eq45.unwrap(),
        b.paper_eq45_48.unwrap(),
        b.exact,
        hi_d / b.exact
    );
    let slack = STEP_TOLERANCE * b.exact;
    assert!(hi <= b.exact + slack, "simulated {hi} > bound {}", b.exact);
    // The paper's closed forms are exceeded: equation 45 is not an upper bound for α = 70°.
    assert!(hi > b.paper_eq45_48.unwrap(), "{hi} vs eq45+48");
    // The worst dipods come close to the bound.
    assert!(hi_d > 0.99 * b.exact, "worst dipod {hi_d} vs {}", b.exact);
}

#[test]
fn head_on_disk_dipods_approach_the_bound_and_never_pass_it() {
    let g = DiskFence::new(1.0, 0.6, FRAC_PI_2).unwrap();
    let (b0, b1) = (0.2, 0.9);
    let b = disk_exact_bound(&g, b0, b1).unwrap();
    let dipods: Vec<Support> = (0..720)
        .map(|i| diametral_dipod(1.0, i as f64 * PI / 720.0))
        .collect();
    let (_, hi) = disk_max(&g, b0, b1, &dipods, (b1 - b0) / 400.0);
    println!("head-on disk: worst dipod / bound = {:.4}", hi / b.exact);
    assert!(hi <= b.exact * (1.0 + STEP_TOLERANCE));
    assert!(hi > 0.95 * b.exact, "{hi} vs {}", b.exact);
}

/// A random convex polygon (sorted angles, radii in [0.4, 1]) with the CM at its centroid.
fn random_part(rng: &mut impl Rng) -> Option<Part> {
    let n = rng.random_range(3..9);
    let mut t: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..TAU)).collect();
    t.sort_by(f64::total_cmp);
    let v: Vec<Vec2> = t
        .iter()
        .map(|&a| rng.random_range(0.4..1.0) * angle::unit(a) * 30.0)
        .collect();
    Part::new("r", "mm", v, None, &Tolerances::default()).ok()
}

#[test]
fn random_parts_never_exceed_the_bound_and_reach_the_push_functions_orientation() {
    let tol = Tolerances::default();
    let mut ratios = Vec::new();
    let mut cases = 0;
    let mut seed = 0u64;
    while cases < 16 {
        seed += 1;
        let mut rng = chunk_rng(1000 + seed, 0);
        let Some(p) = random_part(&mut rng) else {
            continue;
        };
        let theta = rng.random_range(0.0..TAU);
        let phi = rng.random_range(0.0..TAU);
        let alpha = rng.random_range(0.35..PI - 0.35);
        let psi = psi_facing_fence(theta, phi, alpha);
        let Ok(al) = align(&p, psi, alpha, &tol) else {
            continue;
        };
        if al.rotation.abs() < 0.05 || al.bound.exact > 40.0 * p.radius() {
            continue; // near an unstable start; the bound is huge and uninformative
        }
        cases += 1;
        // The reached orientation matches the push function (head-on: world_result).
        let f = push_function(&p, &tol);
        let r = f.eval(psi, tol.angle).unwrap();
        assert!(angle::diff(al.psi_final, r).abs() < 1e-9);
        if (alpha - FRAC_PI_2).abs() < 1e-12 {
            let w = world_result(&f, theta, phi, &tol).unwrap();
            assert!(angle::diff(orientation_after(r, phi, alpha), w).abs() < 1e-9);
        }
        let sampler = SupportSampler::polygon(p.hull(), &tol).unwrap();
        let mut supports = corner_tripods(p.hull(), 200);
        while supports.len() < 1000 {
            if supports.len() % 2 == 0 {
                supports.push(sampler.tripod(&mut rng).unwrap());
            } else {
                supports.push(sampler.corner_tripod(&mut rng).unwrap());
            }
        }
        let h = al.rotation.abs() / 200.0;
        let sims: Vec<_> = supports
            .par_iter()
            .map(|s| simulate_part(p.hull(), s, psi, alpha, &opts(h), &tol).unwrap())
            .collect();
        let mut worst: f64 = 0.0;
        for s in &sims {
            assert!(
                s.advance <= al.bound.exact * (1.0 + STEP_TOLERANCE) + al.bound.error,
                "seed {seed}: simulated {} > bound {}",
                s.advance,
                al.bound.exact
            );
            assert!(
                angle::diff(s.rotation, al.rotation).abs() < 1e-9,
                "seed {seed}: rotation {} vs {}",
                s.rotation,
                al.rotation
            );
            let hull_contacts: Vec<usize> = al.contacts.iter().map(|c| c.hull_vertex).collect();
            assert_eq!(s.contacts, hull_contacts, "seed {seed}");
            worst = worst.max(s.advance);
        }
        ratios.push(worst / al.bound.exact);
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "random parts: simulated max / bound over {} cases: min {:.3}, median {:.3}, max {:.3}",
        ratios.len(),
        ratios[0],
        ratios[ratios.len() / 2],
        ratios[ratios.len() - 1]
    );
}

#[test]
fn contact_walk_agrees_with_the_push_function_on_many_random_parts() {
    let tol = Tolerances::default();
    let mut checked = 0;
    for seed in 0..300u64 {
        let mut rng = chunk_rng(5000 + seed, 0);
        let Some(p) = random_part(&mut rng) else {
            continue;
        };
        let f = push_function(&p, &tol);
        for _ in 0..20 {
            let psi = rng.random_range(0.0..TAU);
            let alpha = rng.random_range(0.1..PI - 0.1);
            let (Ok(al), Some(r)) = (align(&p, psi, alpha, &tol), f.eval(psi, tol.angle)) else {
                continue;
            };
            assert!(
                angle::diff(al.psi_final, r).abs() < 1e-9,
                "seed {seed} ψ {psi}: walk {} vs push function {r}",
                al.psi_final
            );
            // Consecutive contact pieces join, and the rotation is their total.
            let total: f64 = al.contacts.iter().map(|c| c.psi_to - c.psi_from).sum();
            assert!((total + al.rotation).abs() < 1e-12);
            checked += 1;
        }
    }
    assert!(checked > 4000, "{checked}");
}
