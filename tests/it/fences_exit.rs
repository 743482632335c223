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
        let poly: Vec<Vec2> = p
            .vertices()
            .iter()
            .map(|v| v - p.center_of_mass())
            .collect();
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
