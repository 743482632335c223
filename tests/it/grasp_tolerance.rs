//! A grasp's stated numbers are bounds over the whole tolerance set it states (issue 19):
//! parts of `parts/` get their guaranteed ranges, verdicts and critical closures from
//! `TolerantGrasp` with a CM tolerance, a vertex tolerance and a jaw angle tolerance; each
//! part is then moved to points of that set (the CM on the boundary of its disk in eight
//! directions, the vertices on the boundary of theirs: `tolerance_set::moved`), the
//! gripper turned by either end of its angle interval, and the quasi-static simulator
//! pushes the moved part with the pushing jaw from the ends and the middles of every
//! range. At every simulated step the part's width across the jaws (brute force over the
//! moved hull) and the push so far must stay within the verdict the grasp states for
//! that start: its swept width and its guaranteed push, and the gap to the other jaw at
//! the stated critical closure must stay positive until the part lies flush.
//!
//! The nominal model's numbers (the part as drawn, before issue 19) fail this test: the
//! test counts their violations on the same moved parts and requires some.

use std::f64::consts::PI;

use pushplan::action::robust::PartTolerances;
use pushplan::geometry::Part;
use pushplan::grasp::tolerance::TolerantGrasp;
use pushplan::grasp::{psi_of, GraspModel, Verdict};
use pushplan::io::load_part;
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::simulate::{simulate_part, SimOptions, STEP_TOLERANCE};
use pushplan::mechanics::support::{corner_tripods, diametral_dipod, Support, SupportSampler};
use pushplan::{angle, Tolerances, Vec2};

const SEED: u64 = 1919;

/// The jaw angle tolerance (degrees).
const ANGLE_DEG: f64 = 0.5;

struct Case {
    name: &'static str,
    opening: f64,
    kappa: f64,
    /// The CM tolerance as a fraction of the circumscribed radius.
    cm_ratio: f64,
    /// The vertex tolerance as a fraction of the circumscribed radius.
    vertex_ratio: f64,
}

const CASES: [Case; 4] = [
    Case {
        name: "rectangle",
        opening: 70.0,
        kappa: 1.0,
        cm_ratio: 0.02,
        vertex_ratio: 0.005,
    },
    Case {
        name: "trapezoid",
        opening: 60.0,
        kappa: 0.5,
        cm_ratio: 0.01,
        vertex_ratio: 0.0,
    },
    Case {
        name: "t-part",
        opening: 60.0,
        kappa: 2.0,
        cm_ratio: 0.01,
        vertex_ratio: 0.002,
    },
    Case {
        name: "hinge-plate",
        opening: 45.0,
        kappa: 1.5,
        cm_ratio: 0.02,
        vertex_ratio: 0.0,
    },
];

fn supports(p: &Part, tol: &Tolerances, seed: u64) -> Vec<Support> {
    let polygon = p.vertices_about_cm();
    let mut out: Vec<Support> = (0..6)
        .map(|j| diametral_dipod(p.radius(), j as f64 * PI / 6.0))
        .collect();
    out.extend(corner_tripods(&polygon, 6));
    if let Ok(sampler) = SupportSampler::polygon(&polygon, tol) {
        let mut rng = chunk_rng(seed, 0);
        for _ in 0..3 {
            if let Ok(s) = sampler.corner_tripod(&mut rng) {
                out.push(s);
            }
        }
    }
    out
}

/// What one simulated grasp did: its total push and the widest it was across the jaws,
/// and the smallest gap to the other jaw at closure `kappa`.
struct Sim {
    push: f64,
    width: f64,
    gap: f64,
}

fn simulate(hull: &[Vec2], sup: &Support, psi0: f64, opening: f64, kappa: f64) -> Sim {
    let tol = Tolerances::default();
    let sim = SimOptions {
        record: true,
        ..SimOptions::default()
    };
    let s = simulate_part(hull, sup, psi0, PI / 2.0, &sim, &tol).expect("simulation runs");
    let sense = -s.rotation.signum();
    let mut out = Sim {
        push: s.advance,
        width: 0.0,
        gap: f64::INFINITY,
    };
    for &(rot, p) in &s.trace {
        let w = crate::grasp_sim::extent(hull, psi0 + sense * rot);
        out.width = out.width.max(w);
        out.gap = out.gap.min(opening - kappa * p - w);
    }
    out
}

/// Violations of the verdict `v` by the simulated grasp `s` (relative slack: the
/// simulator's step error).
fn violations(v: &Verdict, s: &Sim, opening: f64) -> usize {
    let slack = 1.0 + STEP_TOLERANCE;
    let mut bad = 0;
    if s.push > v.guaranteed_distance * slack + 1e-9 {
        bad += 1;
    }
    if s.width > v.swept_width + 1e-9 {
        bad += 1;
    }
    if v.guaranteed && s.gap <= 0.0 {
        bad += 1;
    }
    // At the stated critical closure (when finite), the gap stays non-negative.
    if v.critical_closure.is_finite() && v.critical_closure > 0.0 {
        let at = opening - v.critical_closure * s.push - s.width;
        if at < -1e-9 * opening.max(1.0) {
            bad += 1;
        }
    }
    bad
}

#[test]
fn simulated_grasps_of_parts_moved_within_their_tolerances_stay_within_the_stated_numbers() {
    let tol = Tolerances::default();
    let eps = ANGLE_DEG.to_radians();
    let (mut checked, mut nominal_bad, mut worst_push, mut worst_width) =
        (0usize, 0, 0.0f64, 0.0f64);
    for c in &CASES {
        let path = format!("{}/parts/{}.ron", env!("CARGO_MANIFEST_DIR"), c.name);
        let part = load_part(&path).expect("part loads");
        let a = part.radius();
        let tols = PartTolerances {
            cm: c.cm_ratio * a,
            vertex: c.vertex_ratio * a,
        };
        let grasp = TolerantGrasp::new(&part, PI / 2.0, eps, &tols, &tol).unwrap();
        let nominal = GraspModel::new(&part, PI / 2.0, &tol).unwrap();
        let ranges = grasp.ranges(c.opening, c.kappa);
        assert!(!ranges.is_empty(), "{}: no guaranteed range", c.name);
        let movers: Vec<Part> = (0..8)
            .filter_map(|k| crate::tolerance_set::moved(&part, &tols, k, &tol))
            .collect();
        assert_eq!(movers.len(), 8, "{}: a moved part is invalid", c.name);
        for r in &ranges {
            let aligned = r.from + angle::normalize(r.aligned - r.from);
            let starts = [
                r.from,
                r.to,
                0.5 * (r.from + aligned),
                0.5 * (r.to + aligned),
                aligned,
            ];
            for &theta in &starts {
                let v = grasp.verdict(theta, c.opening, c.kappa, &ranges);
                assert!(
                    v.guaranteed,
                    "{}: {theta} in a range is not guaranteed",
                    c.name
                );
                let old = nominal.verdict(theta, c.opening, c.kappa);
                for (k, m) in movers.iter().enumerate() {
                    let hull = m.hull();
                    let sups = supports(m, &tol, SEED + k as u64);
                    for turn in [-eps, eps] {
                        // The gripper turned by `turn`: the part meets it at ψ − turn.
                        let psi0 = psi_of(theta + turn);
                        for sup in &sups {
                            let s = simulate(hull, sup, psi0, c.opening, c.kappa);
                            let bad = violations(&v, &s, c.opening);
                            assert_eq!(
                                bad,
                                0,
                                "{}: θ = {:.4}° (range [{:.4}°, {:.4}°]), moved part {k}, \
                                 gripper {:+.2}°: simulated push {:.4} width {:.4} gap {:.4} \
                                 against stated push {:.4}, swept width {:.4}, critical \
                                 closure {:.4}",
                                c.name,
                                theta.to_degrees(),
                                r.from.to_degrees(),
                                r.to.to_degrees(),
                                turn.to_degrees(),
                                s.push,
                                s.width,
                                s.gap,
                                v.guaranteed_distance,
                                v.swept_width,
                                v.critical_closure
                            );
                            if v.guaranteed_distance > 0.0 {
                                worst_push = worst_push.max(s.push / v.guaranteed_distance);
                            }
                            worst_width = worst_width.max(s.width / v.swept_width);
                            nominal_bad += violations(&old, &s, c.opening).min(1);
                            checked += 1;
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 2000, "only {checked} simulated grasps");
    assert!(
        nominal_bad > 0,
        "the nominal model's numbers were never exceeded: the test does not tell them apart"
    );
    println!(
        "{checked} simulated grasps of moved parts, none beyond the stated numbers; largest \
         simulated/stated push {worst_push:.4}, width {worst_width:.4}; the nominal model's \
         numbers were exceeded by {nominal_bad} (seed {SEED})"
    );
}
