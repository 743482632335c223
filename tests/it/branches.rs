//! Issue 9: knife edges are branches, not refusals. A part whose edge may stop it or let it
//! go on (a CM over a hull vertex, a CM a micron inside an edge's end) is planned so that
//! every branch ends in the claimed orientation. The plans are checked without the
//! planner's or the replay's code:
//!
//! - on parts as made (the CM moved within the stated tolerance, to both sides of the
//!   knife edge), the plan replayed on each part's own push function;
//! - by the quasi-static simulator on those parts, random supports (rim-biased ones
//!   included), each push stopped at its guaranteed distance, the next push starting
//!   wherever the part then is (mid-turn included).

use std::f64::consts::{PI, TAU};

use pushplan::action::robust::PartTolerances;
use pushplan::action::PlanKind;
use pushplan::geometry::Part;
use pushplan::mechanics::push::push_function;
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::simulate::{simulate_part, SimOptions, STEP_TOLERANCE};
use pushplan::mechanics::support::{Support, SupportSampler};
use pushplan::plan::Plan;
use pushplan::planners::part::{plan_model, plan_part, PlannerUsed};
use pushplan::planners::PlanOptions;
use pushplan::verify::verify_plan;
use pushplan::{angle, Tolerances, Vec2};
use rand::Rng;
use rayon::prelude::*;

use crate::cli_support::{part_file, root, run, text};

fn part(v: &[(f64, f64)], cm: Option<Vec2>) -> Part {
    let v = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    Part::new("p", "mm", v, cm, &Tolerances::default()).expect("valid part")
}

/// The part with its CM moved by `shift`.
fn moved(p: &Part, shift: Vec2) -> Part {
    Part::new(
        p.name(),
        p.units(),
        p.vertices().to_vec(),
        Some(p.center_of_mass() + shift),
        &Tolerances::default(),
    )
    .expect("valid part")
}

/// Shifts of the CM within `r`: both ways along both axes and the diagonals, at `r/2` and
/// `0.9 r`.
fn shifts(r: f64) -> Vec<Vec2> {
    let mut out = Vec::new();
    for k in 0..8 {
        let t = k as f64 * TAU / 8.0;
        for f in [0.5, 0.9] {
            out.push(f * r * Vec2::new(t.cos(), t.sin()));
        }
    }
    out
}

/// Whether `n` is a stable normal of `q`'s push function.
fn stable(q: &Part, n: f64) -> bool {
    push_function(q, &Tolerances::default())
        .steps
        .iter()
        .any(|s| angle::diff(s.result, n).abs() < 1e-9)
}

/// The plan replayed exactly on the push function of every part within the CM tolerance
/// in `shifts`: each ends in the plan's orientation. Returns how many of the parts have
/// the first knife edge stable, and how many not.
fn replay_on_parts_as_made(p: &Part, plan: &Plan) -> (usize, usize) {
    let tol = Tolerances::default();
    let cm = plan.part_tolerances.expect("tolerances").cm;
    let knife = plan.knife_normals[0];
    let (mut with, mut without) = (0, 0);
    for s in shifts(cm) {
        let q = moved(p, s);
        if stable(&q, knife) {
            with += 1;
        } else {
            without += 1;
        }
        let f = push_function(&q, &tol);
        let r = verify_plan(&f, &plan.angles(), &tol).unwrap();
        assert!(r.is_verified(), "CM moved by {s:?}: {r:?}");
        let got = r.final_orientations[0];
        let want = plan.final_orientations[0].rem_euclid(r.period);
        assert!(
            angle::diff(got, want).abs() < 1e-6,
            "CM moved by {s:?}: ends at {}°, the plan says {}°",
            got.to_degrees(),
            want.to_degrees()
        );
    }
    (with, without)
}

/// What the simulator saw over a plan.
#[derive(Debug, Default, Clone, Copy)]
struct SimStats {
    runs: usize,
    /// Runs that did not end in the plan's orientation.
    failures: usize,
    /// Pushes that turned the part onto a knife edge and stopped there.
    stopped_on_knife: usize,
    /// Pushes that turned the part past a knife edge.
    passed_knife: usize,
    /// Largest simulated advance to the end of a push over its guaranteed distance, for the
    /// pushes that end on a surely stable edge.
    worst_ratio: f64,
}

/// Simulates `plan` on `q` from world orientation `theta0` with `support`: each push stops
/// at its guaranteed distance (or where the part settles before), the next one starts
/// there. Returns the final world orientation and what was seen.
fn simulate_plan(
    q: &Part,
    plan: &Plan,
    support: &Support,
    theta0: f64,
    knives: &[f64],
) -> Result<(f64, SimStats), String> {
    let tol = Tolerances::default();
    let mut stats = SimStats {
        runs: 1,
        ..SimStats::default()
    };
    let mut theta = theta0;
    for (k, st) in plan.steps.iter().enumerate() {
        let psi = angle::normalize(st.angle + PI - theta);
        let opts = SimOptions {
            max_step: 1.0 / 400.0,
            record: true,
        };
        let sim = simulate_part(q.hull(), support, psi, 0.5 * PI, &opts, &tol)
            .map_err(|e| format!("step {k} from ψ = {}°: {e}", psi.to_degrees()))?;
        let sense = sim.rotation.signum();
        // The turn when the fence has advanced the guaranteed distance.
        let budget = st.guaranteed_distance * (1.0 + STEP_TOLERANCE);
        let turned = if sim.advance <= budget {
            sim.rotation.abs()
        } else {
            let i = sim.trace.iter().position(|&(_, a)| a > budget).unwrap();
            let ((r0, a0), (r1, a1)) = (sim.trace[i - 1], sim.trace[i]);
            r0 + (r1 - r0) * (budget - a0) / (a1 - a0)
        };
        let end = psi - sense * turned;
        let crossed = knives.iter().any(|&n| {
            // A knife normal strictly between the start and the end of the whole push.
            let full_end = psi - sim.rotation;
            let (lo, hi) = (psi.min(full_end), psi.max(full_end));
            (-1..=1).any(|j| {
                let m = n + j as f64 * TAU;
                m > lo + 1e-9 && m < hi - 1e-9
            })
        });
        let on_knife = knives
            .iter()
            .any(|&n| angle::diff(psi - sim.rotation, n).abs() < 1e-6);
        if on_knife {
            stats.stopped_on_knife += 1;
        } else if crossed {
            stats.passed_knife += 1;
        } else if st.guaranteed_distance.is_finite() && st.guaranteed_distance > 0.0 {
            stats.worst_ratio = stats.worst_ratio.max(sim.advance / st.guaranteed_distance);
        }
        theta = st.angle + PI - end;
    }
    Ok((theta, stats))
}

/// Simulates `plan` on every part of [`shifts`] with `n` random starts and supports each,
/// counting the runs that do not end in the plan's orientation.
fn simulate_on_parts_as_made(p: &Part, plan: &Plan, n: usize, seed: u64) -> SimStats {
    let cm = plan.part_tolerances.expect("tolerances").cm;
    let period = plan.period;
    let want = plan.final_orientations[0];
    let all: Vec<(Vec2, usize)> = shifts(cm)
        .into_iter()
        .flat_map(|s| (0..n).map(move |i| (s, i)))
        .collect();
    let runs: Vec<SimStats> = all
        .par_iter()
        .enumerate()
        .map(|(c, &(s, _))| {
            let q = moved(p, s);
            let mut rng = chunk_rng(seed, c);
            let sampler = SupportSampler::polygon(q.hull(), &Tolerances::default()).unwrap();
            let support = match c % 3 {
                0 => sampler.tripod(&mut rng).unwrap(),
                1 => sampler.corner_tripod(&mut rng).unwrap(),
                _ => sampler.corner_k_point(&mut rng, 5).unwrap(),
            };
            let theta0: f64 = rng.random_range(0.0..TAU);
            let (end, stats) = simulate_plan(&q, plan, &support, theta0, &plan.knife_normals)
                .unwrap_or_else(|e| panic!("CM moved by {s:?}, θ₀ = {theta0}: {e}"));
            let d = (end - want).rem_euclid(period);
            let off = d.min(period - d);
            SimStats {
                failures: usize::from(off >= 1e-4),
                ..stats
            }
        })
        .collect();
    runs.into_iter().fold(SimStats::default(), |a, b| SimStats {
        runs: a.runs + b.runs,
        failures: a.failures + b.failures,
        stopped_on_knife: a.stopped_on_knife + b.stopped_on_knife,
        passed_knife: a.passed_knife + b.passed_knife,
        worst_ratio: a.worst_ratio.max(b.worst_ratio),
    })
}

/// Plans `p` with a CM tolerance of `cm` (the default when `None`), checks the plan on
/// parts as made (exact replay, when `replay`) and by simulation, and returns the plan.
fn plan_and_check(p: &Part, cm: Option<f64>, replay: bool, seed: u64) -> Plan {
    let opts = PlanOptions {
        part_tolerances: cm.map(|cm| PartTolerances { cm, vertex: 0.0 }),
        ..PlanOptions::default()
    };
    let pp = plan_part(p, PlanKind::Push, &opts).expect("a plan");
    assert_eq!(pp.planner, PlannerUsed::Branching);
    assert!(pp.report.is_verified());
    assert!(pp
        .plan
        .knife_normals
        .iter()
        .any(|&n| angle::diff(n, 0.0).abs() < 1e-9));
    if replay {
        let (with, without) = replay_on_parts_as_made(p, &pp.plan);
        assert!(with > 0 && without > 0, "{with} stable, {without} not");
    }
    let stats = simulate_on_parts_as_made(p, &pp.plan, 40, seed);
    println!(
        "{} push, CM tolerance {:?}, simulated: {stats:?}",
        p.name(),
        pp.plan.part_tolerances.map(|t| t.cm)
    );
    assert_eq!(stats.failures, 0, "{stats:?}");
    assert!(
        stats.stopped_on_knife > 0 && stats.passed_knife > 0,
        "{stats:?}"
    );
    assert!(stats.worst_ratio <= 1.0, "{stats:?}");
    pp.plan
}

#[test]
fn issue_9_a_cm_over_a_hull_vertex_is_planned_on_both_branches() {
    // parts/l-bracket.ron: the CM (15, 10) has its foot on the hull edge x = 40 (normal 0°)
    // exactly at the edge's end (40, 10): a neutral equilibrium.
    let p = pushplan::io::load_part(part_file("l-bracket.ron")).unwrap();
    // The default CM tolerance (0.027 mm): the wells it can open are too shallow for the
    // push function of a part as made to count, so the simulator is the judge.
    plan_and_check(&p, None, false, 91);
    // 0.5 mm: the parts as made whose edge is stable have a well the push function counts,
    // so the plan is also replayed on each part's own function, on both sides.
    plan_and_check(&p, Some(0.5), true, 92);
}

#[test]
fn issue_9_a_cm_a_micron_inside_or_outside_an_edge_end_is_planned_on_both_branches() {
    // The L-bracket with its CM a micron below and above the end (40, 10) of the edge
    // x = 40: stable but shallow, and unstable.
    let l = pushplan::io::load_part(part_file("l-bracket.ron")).unwrap();
    for dy in [-0.001, 0.001] {
        let p = moved(&l, Vec2::new(0.0, dy));
        plan_and_check(&p, None, false, 93);
    }
}

/// The check above can fail: the plan of the nominal push function, which ignores the knife
/// edge (the part as drawn has no well there), leaves many simulated runs elsewhere.
#[test]
fn a_plan_that_ignores_the_knife_edge_fails_in_simulation() {
    let p = pushplan::io::load_part(part_file("l-bracket.ron")).unwrap();
    let tol = Tolerances::default();
    let model = PlanKind::Push.model(&p, &tol);
    let mut plan = plan_model(model.as_ref(), &PlanOptions::default())
        .expect("a nominal plan")
        .plan;
    plan.part_tolerances = Some(PartTolerances::default_for(&p));
    plan.knife_normals = vec![0.0];
    let stats = simulate_on_parts_as_made(&p, &plan, 40, 94);
    println!("l-bracket nominal push plan, simulated: {stats:?}");
    assert!(stats.failures * 20 > stats.runs, "{stats:?}");
}

#[test]
fn a_rectangle_whose_cm_is_a_micron_from_its_side_and_an_edge_end_is_refused() {
    // The CM 0.001 mm inside the right side x = 60, so its feet on the long sides lie a
    // micron from their ends: both long sides are knife edges, each may send the part a
    // quarter turn on to the right side, and the two arcs of a quarter turn cover the
    // right side's whole capture interval, so no push takes them into one.
    const RECT: [(f64, f64); 4] = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
    let p = part(&RECT, Some(Vec2::new(59.999, 12.5)));
    let e = plan_part(&p, PlanKind::Push, &PlanOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("normal 270.000°") && msg.contains("normal 90.000°"),
        "{msg}"
    );
    assert!(msg.contains("no plan takes every branch"), "{msg}");
}

#[test]
fn the_cli_writes_and_verifies_a_plan_with_branches() {
    let dir = tempfile::tempdir().unwrap();
    let out_file = dir.path().join("l.push.ron");
    let out = run(
        root(),
        &[
            "plan",
            "push",
            &part_file("l-bracket.ron"),
            "-o",
            out_file.to_str().unwrap(),
        ],
    );
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(
        text(&out.stdout).contains("knife edge"),
        "{}",
        text(&out.stdout)
    );
    let written = std::fs::read_to_string(&out_file).unwrap();
    assert!(written.contains("knife_normals_deg"), "{written}");
    let check = |file: &std::path::Path| {
        run(
            root(),
            &[
                "verify",
                file.to_str().unwrap(),
                "--part",
                &part_file("l-bracket.ron"),
            ],
        )
    };
    let out = check(&out_file);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stdout));
    // A file that drops the branches is caught by field.
    let tampered = dir.path().join("t.push.ron");
    let start = written.find("    knife_normals_deg").unwrap();
    let end = start + written[start..].find("],\n").unwrap() + 3;
    std::fs::write(
        &tampered,
        format!("{}{}", &written[..start], &written[end..]),
    )
    .unwrap();
    let out = check(&tampered);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stdout));
    assert!(
        text(&out.stdout).contains("knife_normals_deg"),
        "{}",
        text(&out.stdout)
    );
}

/// The five-sided part's squeeze: the other jaw's contact, the corner (0, 0), lies exactly
/// under the end of the edge with normal 56.31°. With vertices within 0.2 mm, parts as made
/// have that edge stable for the jaws or not; the plan, replayed exactly on each one's own
/// squeeze function, ends in its orientation (to the turn of the final edge's normal).
#[test]
fn a_squeeze_neutral_for_the_jaws_is_planned_on_both_branches() {
    let p = pushplan::io::load_part(part_file("five-sided.ron")).unwrap();
    let tol = Tolerances::default();
    let vertex = 0.2;
    let opts = PlanOptions {
        part_tolerances: Some(PartTolerances {
            cm: PartTolerances::default_for(&p).cm,
            vertex,
        }),
        ..PlanOptions::default()
    };
    let pp = plan_part(&p, PlanKind::Squeeze, &opts).expect("a plan");
    assert_eq!(pp.planner, PlannerUsed::Branching);
    assert!(pp.report.is_verified());
    let knife = 56.31f64.to_radians();
    assert!(pp
        .plan
        .knife_normals
        .iter()
        .any(|&n| angle::diff(n, knife).abs() < 1e-4));
    let period = pp.plan.period;
    let want = pp.plan.final_orientations[0].rem_euclid(period);
    // The plan of the nominal squeeze function, which ignores the branch.
    let nominal = plan_model(PlanKind::Squeeze.model(&p, &tol).as_ref(), &opts)
        .expect("a nominal plan")
        .plan;
    let mut nominal_failures = 0;
    let mut rng = chunk_rng(95, 0);
    let (mut with, mut without) = (0, 0);
    for world in 0..200 {
        let v: Vec<Vec2> = p
            .vertices()
            .iter()
            .map(|&v| {
                let r = vertex * rng.random_range(0.0f64..1.0).sqrt();
                v + r * angle::unit(rng.random_range(0.0..TAU))
            })
            .collect();
        let q = Part::new("q", "mm", v, None, &tol).unwrap();
        let f = PlanKind::Squeeze.function(&q, &tol);
        if f.steps
            .iter()
            .any(|s| angle::diff(s.result, knife).abs() < 0.02)
        {
            with += 1;
        } else {
            without += 1;
        }
        let n = verify_plan(&f, &nominal.angles(), &tol).unwrap();
        let nominal_ok = n.is_verified() && {
            let d = (n.final_orientations[0] - nominal.final_orientations[0]).rem_euclid(period);
            d.min(period - d) < 1f64.to_radians()
        };
        nominal_failures += usize::from(!nominal_ok);
        let r = verify_plan(&f, &pp.plan.angles(), &tol).unwrap();
        assert!(r.is_verified(), "world {world}: {r:?}");
        let d = (r.final_orientations[0] - want).rem_euclid(period);
        assert!(
            d.min(period - d) < 1f64.to_radians(),
            "world {world}: ends at {}°, the plan says {}°",
            r.final_orientations[0].to_degrees(),
            want.to_degrees()
        );
    }
    assert!(with > 0 && without > 0, "{with} stable, {without} not");
    println!("five-sided squeeze: {with} parts with the edge stable, {without} without; the nominal plan fails on {nominal_failures} of 200");
    assert!(nominal_failures > 0);
}

/// Random parts with their CM placed exactly over a hull vertex (its foot on one hull edge
/// at that edge's end): each is planned on both branches, or refused with the reason; every
/// plan, replayed exactly on parts with the CM moved to either side within the tolerance,
/// ends in its orientation.
#[test]
fn random_parts_with_a_cm_over_a_hull_vertex_plan_every_branch() {
    let tol = Tolerances::default();
    let mut rng = chunk_rng(96, 0);
    let (mut planned, mut refused) = (0, 0);
    for case in 0..60 {
        let n = rng.random_range(5..10);
        let mut t: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..TAU)).collect();
        t.sort_by(f64::total_cmp);
        let v: Vec<Vec2> = t
            .iter()
            .map(|&t| rng.random_range(20.0..40.0) * angle::unit(t))
            .collect();
        let Ok(drawn) = Part::new("random", "mm", v.clone(), None, &tol) else {
            continue;
        };
        // The hull in file coordinates, and one of its edges A → B.
        let c = drawn.center_of_mass();
        let hull: Vec<Vec2> = drawn.hull().iter().map(|h| h + c).collect();
        let k = rng.random_range(0..hull.len());
        let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
        let e = (b - a).normalize();
        let inward = Vec2::new(-e.y, e.x);
        let depth = hull
            .iter()
            .map(|h| (h - b).dot(&inward))
            .fold(0.0f64, f64::max);
        let cm = b + rng.random_range(0.2..0.5) * depth * inward;
        let inside = (0..hull.len()).all(|i| {
            let (p, q) = (hull[i], hull[(i + 1) % hull.len()]);
            let d = (q - p).normalize();
            Vec2::new(-d.y, d.x).dot(&(cm - p)) > 1e-6 * depth
        });
        if !inside {
            continue;
        }
        let p = Part::new("random", "mm", v, Some(cm), &tol).unwrap();
        let cm_tol = 0.02 * p.radius();
        // Every CM within the tolerance inside the hull.
        let clear = (0..hull.len()).all(|i| {
            let (p, q) = (hull[i], hull[(i + 1) % hull.len()]);
            let d = (q - p).normalize();
            Vec2::new(-d.y, d.x).dot(&(cm - p)) > 2.0 * cm_tol
        });
        if !clear {
            continue;
        }
        let opts = PlanOptions {
            part_tolerances: Some(PartTolerances {
                cm: cm_tol,
                vertex: 0.0,
            }),
            ..PlanOptions::default()
        };
        let pp = match plan_part(&p, PlanKind::Push, &opts) {
            Ok(pp) => pp,
            Err(e) => {
                let msg = e.to_string();
                assert!(msg.contains("neutral equilibrium"), "case {case}: {msg}");
                refused += 1;
                continue;
            }
        };
        assert_eq!(pp.planner, PlannerUsed::Branching, "case {case}");
        planned += 1;
        let want = pp.plan.final_orientations[0].rem_euclid(pp.plan.period);
        for s in shifts(cm_tol) {
            let q = moved(&p, s);
            let f = push_function(&q, &tol);
            let r = verify_plan(&f, &pp.plan.angles(), &tol).unwrap();
            assert!(r.is_verified(), "case {case}, CM moved by {s:?}: {r:?}");
            let d = (r.final_orientations[0] - want).rem_euclid(r.period);
            assert!(
                d.min(r.period - d) < 1e-6,
                "case {case}, CM moved by {s:?}: ends at {}°, the plan says {}°",
                r.final_orientations[0].to_degrees(),
                want.to_degrees()
            );
        }
    }
    println!("CM over a hull vertex: {planned} parts planned on both branches, {refused} refused");
    assert!(planned >= 10, "{planned} planned, {refused} refused");
}

/// Too coarse a fence for every branch: the refusal names the largest angle tolerance any
/// plan keeps, and that is where plans stop existing.
#[test]
fn the_largest_angle_tolerance_for_every_branch_is_stated_and_holds() {
    let l = part_file("l-bracket.ron");
    let out = run(root(), &["plan", "push", &l, "--angle-tol", "20"]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stdout));
    let err = text(&out.stderr);
    let key = "the largest angle tolerance any such plan keeps is ";
    let at = err.find(key).unwrap_or_else(|| panic!("{err}")) + key.len();
    let largest: f64 = err[at..].split('°').next().unwrap().parse().unwrap();
    assert!(largest > 1.0 && largest < 20.0, "{largest}");
    let below = format!("{}", largest - 0.01);
    let above = format!("{}", largest + 0.01);
    let out = run(root(), &["plan", "push", &l, "--angle-tol", &below]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let out = run(root(), &["plan", "push", &l, "--angle-tol", &above]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stdout));
}
