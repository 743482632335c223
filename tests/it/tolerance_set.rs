//! Every stated distance of a plan is a bound over the whole tolerance set the plan states
//! (issue 19): parts of `parts/` are planned with a CM tolerance, a vertex tolerance and an
//! angle tolerance, then moved to points of that set (the CM on the boundary of its disk in
//! eight directions, every vertex on the boundary of its own disk, outward, inward or
//! sideways), every action's angle set to an end of its interval (independently, in several
//! sign patterns) and, for a push, the fence face slanted by the same tolerance; the
//! quasi-static simulator then pushes (or the width descent squeezes) the moved part from
//! the ends of the first step's coverage (measured from the moved part's own breakpoints,
//! found by the test's own sampling in `common`) and from each class's middle, and no
//! simulated travel may exceed the step's stated distance.
//!
//! With the distances of the nominal part alone (before issue 19) the push plans fail
//! this test: a CM 1 % of the radius off the drawing needs more travel than the nominal
//! bound states.

use std::f64::consts::{FRAC_PI_2, PI};

use pushplan::action::robust::PartTolerances;
use pushplan::geometry::Part;
use pushplan::io::load_part;
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::simulate::{simulate_part, SimOptions, STEP_TOLERANCE};
use pushplan::mechanics::squeeze_sim::simulate_squeeze;
use pushplan::mechanics::support::{corner_tripods, diametral_dipod, Support, SupportSampler};
use pushplan::plan::PlanKind;
use pushplan::planners::part::{plan_part, PlannerUsed};
use pushplan::planners::PlanOptions;
use pushplan::{angle, PlanError, Tolerances, Vec2};

use crate::common;

/// The angle tolerance of every plan (degrees).
const ANGLE_DEG: f64 = 0.5;

/// The part moved to point `k` of its tolerance set: the CM on its circle in direction
/// `k·45°`, the vertices on theirs (pattern `k mod 4`: in place, outward from the CM,
/// inward, or each turned `137.5°` further than the one before).
pub(crate) fn moved(
    part: &Part,
    tols: &PartTolerances,
    k: usize,
    tol: &Tolerances,
) -> Option<Part> {
    let cm = part.center_of_mass();
    let dir = |t: f64| Vec2::new(t.cos(), t.sin());
    let c = cm + tols.cm * dir(k as f64 * PI / 4.0);
    let verts: Vec<Vec2> = part
        .vertices()
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let out = (v - cm).normalize();
            let shift = match k % 4 {
                0 => Vec2::zeros(),
                1 => out,
                2 => -out,
                _ => dir(i as f64 * 137.5f64.to_radians()),
            };
            v + tols.vertex * shift
        })
        .collect();
    Part::new(part.name(), part.units(), verts, Some(c), tol).ok()
}

/// Angle error of action `i` in pattern `k`: `±ε` (all up, all down, alternating either
/// way).
pub(crate) fn action_error(k: usize, i: usize, eps: f64) -> f64 {
    let up = match k % 4 {
        0 => true,
        1 => false,
        2 => i % 2 == 0,
        _ => i % 2 == 1,
    };
    if up {
        eps
    } else {
        -eps
    }
}

/// Supports of the moved part: diametral dipods on its circumscribed disk (the supports
/// the COR-locus bound is for: any pressure within the disk of radius `a` about the CM;
/// the slowest to turn), corner tripods inside its polygon, and a few random ones.
pub(crate) fn supports(p: &Part, tol: &Tolerances, seed: u64) -> Vec<Support> {
    let polygon = p.vertices_about_cm();
    let mut out: Vec<Support> = (0..8)
        .map(|j| diametral_dipod(p.radius(), j as f64 * PI / 8.0))
        .collect();
    out.extend(corner_tripods(&polygon, 6));
    if let Ok(sampler) = SupportSampler::polygon(&polygon, tol) {
        let mut rng = chunk_rng(seed, 0);
        for _ in 0..2 {
            if let Ok(s) = sampler.corner_tripod(&mut rng) {
                out.push(s);
            }
        }
    }
    out
}

/// The part-frame normals facing the first action to start from: each step's middle and
/// its ends `margin` inside the moved part's own breakpoints.
pub(crate) fn starts(verts: &[(f64, f64)], c: (f64, f64), kind: PlanKind, margin: f64) -> Vec<f64> {
    let f = match kind {
        PlanKind::Squeeze => common::squeeze_function(verts),
        _ => common::push_function(verts, c),
    };
    let Some(f) = f else { return Vec::new() };
    let mut out = Vec::new();
    for s in &f.steps {
        out.push(0.5 * (s.from + s.to));
        for end in [s.from + margin, s.to - margin] {
            if end > s.from && end < s.to && (end - s.result).abs() > 1e-6 {
                out.push(end);
            }
        }
    }
    out
}

/// Worst simulated travel over the stated one, and how many travels were simulated, for
/// the plan `pp` of `kind` replayed on `part` (see the module docs).
fn replay(
    nominal: &Part,
    part: &Part,
    kind: PlanKind,
    steps: &[(f64, f64)],
    start_margin: f64,
    k: usize,
    tol: &Tolerances,
) -> (f64, usize, String) {
    let eps = ANGLE_DEG.to_radians();
    let verts: Vec<(f64, f64)> = part.vertices().iter().map(|v| (v.x, v.y)).collect();
    let cm = part.center_of_mass();
    let sups = supports(part, tol, k as u64);
    let sim = SimOptions::default();
    let hull = part.hull();
    let face = FRAC_PI_2 + [0.0, eps, -eps][k % 3];
    let (mut worst, mut n, mut at) = (0.0f64, 0usize, String::new());
    for psi0 in starts(&verts, (cm.x, cm.y), kind, start_margin) {
        // Supports differ only for pushes; a squeeze is decided by the width.
        let runs: Vec<Option<&Support>> = match kind {
            PlanKind::Squeeze => vec![None],
            _ => sups.iter().map(Some).collect(),
        };
        for sup in runs {
            let phis: Vec<f64> = steps
                .iter()
                .enumerate()
                .map(|(i, &(phi, _))| phi + action_error(k, i, eps))
                .collect();
            // World orientation: the first action meets the normal ψ0.
            let mut theta = face + FRAC_PI_2 + phis[0] - psi0;
            for (i, (&phi, &(_, stated))) in phis.iter().zip(steps).enumerate() {
                let alpha = if kind == PlanKind::Squeeze {
                    FRAC_PI_2
                } else {
                    face
                };
                let psi = angle::normalize(alpha + FRAC_PI_2 - theta + phi);
                let (travel, turn) = match kind {
                    PlanKind::Squeeze => match simulate_squeeze(hull, psi) {
                        Some((closure, dpsi)) => (closure, -dpsi),
                        None => break,
                    },
                    _ => {
                        let s = simulate_part(hull, sup.unwrap(), psi, alpha, &sim, tol)
                            .expect("the simulation runs");
                        let mut travel = s.advance;
                        let mut turn = s.rotation;
                        if kind == PlanKind::PushGrasp {
                            let after = angle::normalize(psi - s.rotation);
                            match simulate_squeeze(hull, after) {
                                Some((closure, dpsi)) => {
                                    travel += closure;
                                    turn -= dpsi;
                                }
                                None => break,
                            }
                        }
                        (travel, turn)
                    }
                };
                let ratio = travel / (stated * (1.0 + STEP_TOLERANCE) + 1e-9 * nominal.radius());
                if ratio > worst {
                    worst = ratio;
                    at = format!(
                        "{} {kind}: point {k}, step {i} from ψ0 {:.4}°: {travel} against {stated}",
                        nominal.name(),
                        psi0.to_degrees()
                    );
                }
                n += 1;
                theta += turn;
            }
        }
    }
    (worst, n, at)
}

#[test]
fn simulated_travel_never_exceeds_a_stated_distance_anywhere_in_the_tolerance_set() {
    let tol = Tolerances::default();
    let mut checked = 0usize;
    let mut plans = 0usize;
    // The largest simulated/stated ratio of each kind, and where.
    let mut worst: Vec<(PlanKind, f64, String)> = Vec::new();
    // Part, kind, and the CM and vertex tolerances relative to the part's radius: 1 % and
    // 0.1 % for most, and a CM 5 % off for two pushes, where the nominal bound falls short
    // of what the simulator needs by more than the simulator's own distance from the bound.
    let cases: &[(&str, PlanKind, f64, f64)] = &[
        ("rectangle", PlanKind::Push, 0.01, 0.001),
        ("hinge-plate", PlanKind::Push, 0.01, 0.001),
        ("trapezoid", PlanKind::Push, 0.01, 0.001),
        ("five-sided", PlanKind::Push, 0.01, 0.001),
        ("right-triangle-345", PlanKind::Push, 0.01, 0.001),
        ("offset-cm-plate", PlanKind::Push, 0.01, 0.001),
        ("rectangle", PlanKind::Push, 0.05, 0.0),
        ("hinge-plate", PlanKind::Push, 0.05, 0.0),
        ("rectangle", PlanKind::Squeeze, 0.01, 0.001),
        ("trapezoid", PlanKind::Squeeze, 0.01, 0.001),
        ("hinge-plate", PlanKind::Squeeze, 0.01, 0.001),
        ("rectangle", PlanKind::PushGrasp, 0.01, 0.001),
        ("square", PlanKind::PushGrasp, 0.01, 0.001),
    ];
    for &(name, kind, cm_ratio, vertex_ratio) in cases {
        let path = format!("{}/parts/{name}.ron", env!("CARGO_MANIFEST_DIR"));
        let part = load_part(&path).expect("part loads");
        let a = part.radius();
        let tols = PartTolerances {
            cm: cm_ratio * a,
            vertex: vertex_ratio * a,
        };
        let opts = PlanOptions {
            angle_tolerance: ANGLE_DEG.to_radians(),
            part_tolerances: Some(tols),
            ..PlanOptions::default()
        };
        let pp = match plan_part(&part, kind, &opts) {
            Ok(pp) => pp,
            Err(PlanError::Unorientable { reason }) => {
                println!("{name} {kind}: no plan within the tolerance set: {reason}");
                continue;
            }
            Err(e) => panic!("{name} {kind}: {e}"),
        };
        // A knife-edge step guarantees reaching its edge, not stopping there; the
        // simulator stops at the moved part's own stable edge. Those plans are checked by
        // `knife_edges.rs`.
        if pp.planner == PlannerUsed::Branching {
            println!("{name} {kind}: knife edges within the set, not simulated here");
            continue;
        }
        plans += 1;
        let steps: Vec<(f64, f64)> = pp
            .plan
            .steps
            .iter()
            .map(|s| (s.angle, s.guaranteed_distance))
            .collect();
        for k in 0..8 {
            let Some(m) = moved(&part, &tols, k, &tol) else {
                continue;
            };
            let (w, n, at) = replay(&part, &m, kind, &steps, pp.plan.start_margin, k, &tol);
            checked += n;
            match worst.iter_mut().find(|(k, _, _)| *k == kind) {
                Some(entry) if w > entry.1 => *entry = (kind, w, at),
                Some(_) => {}
                None => worst.push((kind, w, at)),
            }
        }
    }
    assert!(plans >= 10, "only {plans} plans within the tolerance set");
    assert!(checked > 2000, "only {checked} simulated steps");
    println!("{checked} simulated steps over {plans} plans");
    for (kind, w, at) in &worst {
        println!("{kind}: largest simulated/stated {w:.4} ({at})");
    }
    assert_eq!(worst.len(), PlanKind::ALL.len(), "every kind is checked");
    for (_, w, at) in &worst {
        assert!(*w <= 1.0, "a stated distance is exceeded: {at}");
        // The bound must not be vacuous either.
        assert!(*w > 0.5, "largest simulated/stated only {w} ({at})");
    }
}

/// Every action off by almost the angle tolerance, each in its own direction (all `2ⁿ`
/// sign patterns), replayed on the test's own push or squeeze function of the part: the
/// plan still leaves every class in one orientation. The L-bracket's squeeze, whose third
/// step kept only 0.609° (the tolerance once), ended in two orientations 56° apart with
/// its second squeeze set 0.33° off one way and its third the other.
#[test]
fn actions_off_by_the_tolerance_in_opposite_directions_still_orient_the_part() {
    let tol = Tolerances::default();
    let eps = ANGLE_DEG.to_radians();
    let mut patterns = 0usize;
    for (name, kind) in [
        ("l-bracket", PlanKind::Squeeze),
        ("five-sided", PlanKind::Squeeze),
        ("trapezoid", PlanKind::Squeeze),
        ("rectangle", PlanKind::Push),
        ("five-sided", PlanKind::Push),
        ("hinge-plate", PlanKind::Push),
    ] {
        let path = format!("{}/parts/{name}.ron", env!("CARGO_MANIFEST_DIR"));
        let part = load_part(&path).expect("part loads");
        let pp = match plan_part(&part, kind, &PlanOptions::default()) {
            Ok(pp) => pp,
            Err(e) => panic!("{name} {kind}: {e}"),
        };
        let verts: Vec<(f64, f64)> = part.vertices().iter().map(|v| (v.x, v.y)).collect();
        let cm = part.center_of_mass();
        let f = match kind {
            PlanKind::Squeeze => common::squeeze_function(&verts),
            _ => common::push_function(&verts, (cm.x, cm.y)),
        }
        .expect("the part has a function");
        let angles = pp.plan.angles();
        let n = angles.len();
        for signs in 0..(1u32 << n) {
            let off: Vec<f64> = angles
                .iter()
                .enumerate()
                .map(|(i, &phi)| {
                    let s = if signs >> i & 1 == 1 { 1.0 } else { -1.0 };
                    phi + s * 0.99 * eps
                })
                .collect();
            let r = pushplan::verify::verify_plan(&f, &off, &tol).expect("replay");
            assert!(
                r.failures.is_empty() && r.final_orientations.len() == 1,
                "{name} {kind}: signs {signs:b}: {:?}, ends at {:?}",
                r.failures,
                r.final_orientations
            );
            patterns += 1;
        }
    }
    assert!(patterns >= 40, "only {patterns} sign patterns");
}
