//! The exit-turn bound (`β`, the fence angle) against the simulated exit, with uniform
//! tripods, corner supports and adversarial supports near the rim at the tip's side: never
//! exceeded, always in the rail's sense; and the simulation reaches most of it (the bound is
//! not loose).

use pushplan::fences::exit::{exit_turn_bound, simulate_exit};
use pushplan::fences::{edge_of_normal, Side};
use pushplan::mechanics::push::push_function;
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::support::{Support, SupportSampler};
use pushplan::{angle, Tolerances, Vec2};

use crate::cli_support::part_file;

#[test]
fn the_exit_turn_never_exceeds_the_fence_angle() {
    let tol = Tolerances::default();
    let mut worst: f64 = 0.0;
    let mut runs = 0;
    for name in [
        "rectangle.ron",
        "trapezoid.ron",
        "t-part.ron",
        "equilateral-triangle.ron",
    ] {
        let p = pushplan::io::load_part_with(part_file(name), &tol).unwrap();
        let h = p.hull();
        let poly: Vec<Vec2> = p.vertices_about_cm();
        let sampler = SupportSampler::polygon(&poly, &tol).unwrap();
        let f = push_function(&p, &tol);
        let edges: Vec<usize> = f
            .steps
            .iter()
            .filter_map(|s| edge_of_normal(&p, angle::normalize(s.result), 1e-6))
            .collect();
        for (k, &e) in edges.iter().enumerate() {
            for side in [Side::Left, Side::Right] {
                for beta in [15f64, 30.0, 45.0] {
                    let beta = beta.to_radians();
                    let mut rng = chunk_rng(11, 100 * k + beta.to_degrees() as usize);
                    let mut supports = vec![
                        sampler.tripod(&mut rng).unwrap(),
                        sampler
                            .corner_tripod(&mut rng)
                            .or_else(|_| sampler.corner_k_point(&mut rng, 4))
                            .unwrap(),
                    ];
                    // Adversarial: weight at the rim next to both ends of the edge (the tip's
                    // side and the far side), balanced about the CM through the opposite rim.
                    let m = h.len();
                    for v in [h[e], h[(e + 1) % m]] {
                        let w = -v * (0.999 * p.radius() / v.norm());
                        let pts = vec![v * 0.999, w];
                        let wt = vec![w.norm(), (v * 0.999).norm()];
                        if let Ok(s) = Support::new(pts, wt, &tol) {
                            supports.push(s);
                        }
                    }
                    for s in &supports {
                        for start in [1e-4, 0.05, 0.5] {
                            let r = simulate_exit(h, s, e, side, beta, start, 1.0 / 800.0, &tol)
                                .unwrap();
                            assert!(r.turn >= -1e-12, "{name} edge {e}: turn {}", r.turn);
                            assert!(
                                r.turn < exit_turn_bound(beta),
                                "{name} edge {e}: turn {} ≥ bound {beta}",
                                r.turn
                            );
                            worst = worst.max(r.turn / beta);
                            runs += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(runs > 100);
    assert!(
        worst > 0.9,
        "the worst simulated exit uses {worst} of the bound"
    );
}

/// Adversarial supports near the tip, many draws: most of the weight (90% to 99.9%) in a
/// point just inside (0.2% to 5% of the way to the CM) just inside the trailing end `A`, the CM's
/// foot `F` or the leading end `B` of the flush edge, the rest a uniform tripod scaled to
/// balance it about the CM; every start along `F..A`. The turn stays in the rail's sense
/// and below the fence angle, and the part leaves the tip exactly at `A`.
#[test]
fn adversarial_supports_near_the_tip_never_exceed_the_bound() {
    use rand::Rng;
    let tol = Tolerances::default();
    let mut runs = 0;
    let mut worst: f64 = 0.0;
    for name in ["rectangle.ron", "trapezoid.ron", "equilateral-triangle.ron"] {
        let p = pushplan::io::load_part_with(part_file(name), &tol).unwrap();
        let h = p.hull();
        let m = h.len();
        let a = p.radius();
        let poly: Vec<Vec2> = p.vertices_about_cm();
        let sampler = SupportSampler::polygon(&poly, &tol).unwrap();
        let inscribed = (0..m)
            .map(|j| {
                let nu = angle::unit(pushplan::geometry::hull::edge_normal(h, j));
                nu.dot(&h[j])
            })
            .fold(f64::INFINITY, f64::min);
        let f = push_function(&p, &tol);
        let edges: Vec<usize> = f
            .steps
            .iter()
            .filter_map(|s| edge_of_normal(&p, angle::normalize(s.result), 1e-6))
            .collect();
        for (k, &e) in edges.iter().enumerate() {
            let (p0, p1) = (h[e], h[(e + 1) % m]);
            let nu = angle::unit(pushplan::geometry::hull::edge_normal(h, e));
            let foot = nu * nu.dot(&p0);
            for draw in 0..24 {
                let mut rng = chunk_rng(23, 1000 * k + draw);
                let side = if draw % 2 == 0 {
                    Side::Left
                } else {
                    Side::Right
                };
                let (a_pt, b_pt) = match side {
                    Side::Left => (p1, p0),
                    Side::Right => (p0, p1),
                };
                let centre = [a_pt, foot, b_pt][draw % 3];
                // A point just inside the rim at `centre` (on its segment to the CM: inside
                // these convex parts).
                let q = centre * (1.0 - rng.random_range(0.002..0.05));
                let heavy = rng.random_range(0.9..0.999);
                // Balanced about the CM by a point opposite `q` inside the hull's inscribed
                // disk (these parts are convex) and a uniform tripod (centroid at the CM).
                let t = sampler.tripod(&mut rng).unwrap();
                let opp = -q * (0.9 * inscribed / q.norm());
                // heavy q + w_o opp + rest·tripod(centroid 0) = 0 → w_o = heavy |q| / |opp|.
                let w_o = heavy * q.norm() / opp.norm();
                let rest = (1.0 - heavy - w_o).max(0.0);
                let mut pts = vec![q, opp];
                let mut wts = vec![heavy, w_o];
                for (pt, w) in t.points().iter().zip(t.weights()) {
                    pts.push(*pt);
                    wts.push(rest * w);
                }
                let Ok(s) = Support::new(pts, wts, &tol) else {
                    continue;
                };
                for beta in [15f64, 30.0, 45.0] {
                    let beta = beta.to_radians();
                    let start = rng.random_range(1e-4..0.9);
                    let r = simulate_exit(h, &s, e, side, beta, start, 1.0 / 800.0, &tol).unwrap();
                    assert!(r.turn >= -1e-12, "{name} edge {e}: turn {}", r.turn);
                    assert!(
                        r.turn < exit_turn_bound(beta),
                        "{name} edge {e}: turn {} ≥ bound {beta}",
                        r.turn
                    );
                    // Released exactly at `A`: the tip is at the trailing end's position.
                    let a_rel = r.cm_from_tip + rot(a_pt, r.orientation);
                    assert!(
                        a_rel.norm() <= 1e-6 * a,
                        "{name} edge {e}: A is {} from the tip at release",
                        a_rel.norm()
                    );
                    worst = worst.max(r.turn / beta);
                    runs += 1;
                }
            }
        }
    }
    assert!(runs > 300, "{runs} runs");
    assert!(
        worst > 0.3,
        "the worst adversarial exit uses {worst} of the bound"
    );
}

fn rot(v: Vec2, th: f64) -> Vec2 {
    let (s, c) = th.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}
