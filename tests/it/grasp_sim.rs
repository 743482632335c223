//! The guaranteed grasp ranges checked by the quasi-static simulator: from starts inside a
//! range (its two ends, where the guarantee is tightest, and halfway to the aligned pose)
//! the pushing jaw pushes the part with seeded random supports inside its own polygon
//! (corner tripods, random tripods, random corner tripods and corner 4-point supports: the
//! adversarial ones sit on the polygon's rim), and at every simulated step the gap between
//! the part and the other jaw, `W − κ·p − (the part's extent beyond the pushing jaw)`, is
//! measured from the simulated pose by brute force: it must stay positive until the part
//! is flush. Just outside the ranges the test reports how often it closes first (the
//! guarantee's tightness; figures in the module docs of `pushplan::grasp`).

use std::f64::consts::PI;

use pushplan::grasp::{psi_of, GraspModel};
use pushplan::io::load_part;
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::simulate::{simulate_part, SimOptions};
use pushplan::mechanics::support::{corner_tripods, Support, SupportSampler};
use pushplan::{angle, Tolerances, Vec2};

const SEED: u64 = 1111;

fn supports(vertices: &[Vec2], tol: &Tolerances, seed: u64) -> Vec<Support> {
    let mut out = corner_tripods(vertices, 12);
    let sampler = SupportSampler::polygon(vertices, tol).expect("polygon sampler");
    let mut rng = chunk_rng(seed, 0);
    for i in 0..24 {
        let s = match i % 3 {
            0 => sampler.tripod(&mut rng),
            1 => sampler.corner_tripod(&mut rng),
            _ => sampler.corner_k_point(&mut rng, 4),
        };
        if let Ok(s) = s {
            out.push(s);
        }
    }
    assert!(out.len() >= 12, "too few supports: {}", out.len());
    out
}

/// The extent of `hull` (about the CM) beyond the pushing jaw at part-frame normal `psi`:
/// brute force over the vertices.
pub(crate) fn extent(hull: &[Vec2], psi: f64) -> f64 {
    let u = angle::unit(psi);
    let hi = hull.iter().map(|h| h.dot(&u)).fold(f64::MIN, f64::max);
    let lo = hull.iter().map(|h| h.dot(&u)).fold(f64::MAX, f64::min);
    hi - lo
}

/// The smallest gap to the other jaw over a simulated push from `psi0` (negative: the
/// other jaw touched before the part was flush).
fn min_gap(hull: &[Vec2], sup: &Support, psi0: f64, opening: f64, kappa: f64) -> f64 {
    let tol = Tolerances::default();
    let sim = SimOptions {
        record: true,
        ..SimOptions::default()
    };
    let s = simulate_part(hull, sup, psi0, PI / 2.0, &sim, &tol).expect("simulation runs");
    // ψ falls as the part turns counter-clockwise (ψ = α + π/2 − Θ).
    let sense = -s.rotation.signum();
    s.trace
        .iter()
        .map(|&(rot, p)| opening - kappa * p - extent(hull, psi0 + sense * rot))
        .fold(f64::INFINITY, f64::min)
}

struct Case {
    name: &'static str,
    opening: f64,
    kappa: f64,
}

const CASES: [Case; 4] = [
    // The hinge grasp at γ = 30°.
    Case {
        name: "hinge-plate",
        opening: 45.0,
        kappa: 1.5,
    },
    Case {
        name: "rectangle",
        opening: 70.0,
        kappa: 1.0,
    },
    Case {
        name: "trapezoid",
        opening: 60.0,
        kappa: 0.5,
    },
    Case {
        name: "t-part",
        opening: 60.0,
        kappa: 2.0,
    },
];

#[test]
fn simulated_grasps_inside_the_guaranteed_ranges_never_close_first() {
    let tol = Tolerances::default();
    let mut checked = 0usize;
    let mut tightest = f64::INFINITY;
    let mut outside = [(0usize, 0usize); 2];
    const OFFSETS_DEG: [f64; 2] = [0.5, 3.0];
    for c in &CASES {
        let path = format!("{}/parts/{}.ron", env!("CARGO_MANIFEST_DIR"), c.name);
        let part = load_part(&path).expect("part loads");
        let model = GraspModel::new(&part, PI / 2.0, &tol).unwrap();
        let polygon: Vec<Vec2> = part.vertices_about_cm();
        let sups = supports(&polygon, &tol, SEED);
        let hull = part.hull();
        let ranges = model.ranges(c.opening, c.kappa);
        assert!(!ranges.is_empty(), "{}: no guaranteed range", c.name);
        for r in &ranges {
            let aligned = r.from + angle::normalize(r.aligned - r.from);
            let inside = [
                r.from,
                r.to,
                0.5 * (r.from + aligned),
                0.5 * (r.to + aligned),
            ];
            for &theta in &inside {
                let psi = psi_of(theta);
                if (angle::diff(psi, r.stable_normal)).abs() < 1e-6 {
                    continue;
                }
                for sup in &sups {
                    let g = min_gap(hull, sup, psi, c.opening, c.kappa);
                    assert!(
                        g > 0.0,
                        "{}: from θ = {:.4}° inside [{:.4}°, {:.4}°] the other jaw closes first \
                         (gap {g})",
                        c.name,
                        theta.to_degrees(),
                        r.from.to_degrees(),
                        r.to.to_degrees()
                    );
                    tightest = tightest.min(g / c.opening);
                    checked += 1;
                }
            }
            // Just outside, on the side away from the aligned pose, within the same step.
            for (k, off) in OFFSETS_DEG.iter().map(|d| d.to_radians()).enumerate() {
                for theta in [r.from - off, r.to + off] {
                    let v = model.verdict(theta, c.opening, c.kappa);
                    let same_edge = v
                        .psi_final
                        .is_some_and(|f| angle::diff(f, r.stable_normal).abs() < 1e-9);
                    if !same_edge || v.doubt.is_some() {
                        continue;
                    }
                    assert!(!v.guaranteed, "{}: {theta} outside is guaranteed", c.name);
                    for sup in &sups {
                        let g = min_gap(hull, sup, psi_of(theta), c.opening, c.kappa);
                        outside[k].0 += 1;
                        if g <= 0.0 {
                            outside[k].1 += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 500, "only {checked} simulated grasps inside");
    println!(
        "{checked} simulated grasps inside the ranges, none closed first; smallest gap {:.4} \
         of the opening (seed {SEED})",
        tightest
    );
    for (k, (n, f)) in outside.iter().enumerate() {
        println!(
            "{}° outside: {f} of {n} simulated grasps closed first ({:.1} %)",
            OFFSETS_DEG[k],
            100.0 * *f as f64 / (*n).max(1) as f64
        );
    }
}
