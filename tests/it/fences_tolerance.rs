//! A fence design holds for fences set up to its angle tolerance off (tails turned with
//! them), for every exit turn from none to the whole angle the part leaves at (the tail's
//! end angle, or the fence's), and for parts whose CM lies anywhere within the CM
//! tolerance: replayed here from a fine grid of initial orientations on each moved part's
//! own push function, not with the library's replay. A control shows the replay fails once
//! a fence is set farther off than the design's margin allows.

use std::f64::consts::{PI, TAU};

use pushplan::angle;
use pushplan::fences::{design, diameter, Belt, DesignOptions, FenceDesign};
use pushplan::geometry::Part;
use pushplan::mechanics::push::push_function;
use pushplan::mechanics::{StepFunction, StepOutcome};
use pushplan::{Tolerances, Vec2};

use crate::cli_support::part_file;

fn load(name: &str) -> Part {
    pushplan::io::load_part_with(part_file(name), &Tolerances::default()).unwrap()
}

/// The part with its CM moved by `shift`.
fn moved(p: &Part, shift: Vec2) -> Part {
    let tol = Tolerances::default();
    Part::new(
        p.name(),
        p.units(),
        p.vertices().to_vec(),
        Some(p.center_of_mass() + shift),
        &tol,
    )
    .unwrap()
}

/// The resting normal after the whole design from `theta0`, with fence `i` set `errs[i]`
/// (radians) off (its tail turned with it) and the part turned by `turns[i]` (a fraction of
/// the angle it leaves at, as set: the tail's end angle or the fence's) where it leaves;
/// `None` when an orientation meets a breakpoint.
fn run(f: &StepFunction, d: &FenceDesign, errs: &[f64], turns: &[f64], theta0: f64) -> Option<f64> {
    let tol = Tolerances::default();
    let mut theta = theta0;
    let mut r = 0.0;
    for (i, fence) in d.fences.iter().enumerate() {
        let beta = fence.angle_deg.to_radians() + errs[i];
        let phi = fence.side.push_angle(beta);
        let psi = phi + PI - theta;
        if let StepOutcome::Breakpoint(_) = f.locate(psi, 1e-9) {
            return None;
        }
        r = f.eval(psi, tol.angle)?;
        let sense = fence.side.exit_sense();
        theta = match &fence.tail {
            // Flush at the tail's end, `γ + err` to the belt's motion, then the turn.
            Some(t) => {
                let gamma = t.end_angle_deg.to_radians() + errs[i];
                phi + PI - r + sense * (beta - gamma) + sense * turns[i] * gamma
            }
            None => phi + PI - r + sense * turns[i] * beta,
        };
    }
    Some(r)
}

/// Every combination of `values` over `n` places.
fn combos(values: &[f64], n: usize) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new()];
    for _ in 0..n {
        out = out
            .into_iter()
            .flat_map(|v| {
                values.iter().map(move |&x| {
                    let mut w = v.clone();
                    w.push(x);
                    w
                })
            })
            .collect();
    }
    out
}

/// Replays `d` on `p` with the CM moved within the design's CM tolerance, every fence at
/// its nominal angle or `scale` times the angle tolerance off, every exit turn none, half
/// or whole. Returns the number of runs and the first that ended on another normal.
fn replay_moved(p: &Part, d: &FenceDesign, scale: f64) -> (usize, Option<String>) {
    let tol = Tolerances::default();
    let n = d.fences.len();
    let eps = scale * d.angle_tolerance_deg.to_radians();
    let last = d.fences.last().unwrap();
    // The final orientation is the middle of the last window: back to flush on the last
    // fence's straight section, then its normal.
    let gamma = last
        .tail
        .as_ref()
        .map_or(last.angle_deg, |t| t.end_angle_deg)
        .to_radians();
    let sense = last.side.exit_sense();
    let flush = d.final_orientations_deg[0].to_radians()
        - sense * (last.angle_deg.to_radians() - gamma)
        - sense * 0.5 * (gamma - d.angle_tolerance_deg.to_radians());
    let nominal = angle::normalize(last.push_angle_deg.to_radians() + PI - flush);
    let period = d.period_deg.to_radians();
    let c = d.cm_tolerance;
    let shifts = [
        Vec2::new(0.0, 0.0),
        Vec2::new(c, 0.0),
        Vec2::new(-c, 0.0),
        Vec2::new(0.0, c),
        Vec2::new(0.0, -c),
    ];
    let mut runs = 0;
    for shift in shifts {
        let q = moved(p, shift);
        let f = push_function(&q, &tol);
        for errs in combos(&[-eps, 0.0, eps], n) {
            for turns in combos(&[0.0, 0.5, 1.0], n) {
                for k in 0..720 {
                    let theta0 = (k as f64 + 0.25) * TAU / 720.0;
                    runs += 1;
                    let what = match run(&f, d, &errs, &turns, theta0) {
                        None => Some("met a breakpoint".to_string()),
                        Some(r) => {
                            let dd = (r - nominal).rem_euclid(period);
                            (dd.min(period - dd) > 1e-6)
                                .then(|| format!("rested on normal {:.4}°", r.to_degrees()))
                        }
                    };
                    if let Some(w) = what {
                        return (
                            runs,
                            Some(format!(
                                "{}: CM moved by {shift:?}, fence errors {errs:?} rad, turns \
                                 {turns:?}, start {:.3}°: {w}",
                                d.part,
                                theta0.to_degrees()
                            )),
                        );
                    }
                }
            }
        }
    }
    (runs, None)
}

fn designs() -> Vec<(Part, FenceDesign)> {
    let quick = DesignOptions {
        sim_passes: 40,
        ..DesignOptions::default()
    };
    let mut out = Vec::new();
    for name in ["rectangle.ron", "square.ron", "equilateral-triangle.ron"] {
        let p = load(name);
        let d = design(&p, &Belt::new(12.0 * diameter(&p)), &quick).unwrap();
        out.push((p, d));
    }
    // The gear: 15° teeth, so only fences below 15° release it cleanly.
    let g = load("gear-24.ron");
    let mut belt = Belt::new(12.0 * diameter(&g));
    belt.entry = Some((diameter(&g), 4.0 * diameter(&g)));
    belt.min_angle = 2f64.to_radians();
    belt.max_angle = 14f64.to_radians();
    let d = design(&g, &belt, &quick).unwrap();
    out.push((g, d));
    out
}

#[test]
fn designs_hold_within_their_angle_and_cm_tolerances() {
    for (p, d) in designs() {
        assert!(d.cm_tolerance > 0.0);
        let (runs, failure) = replay_moved(&p, &d, 1.0);
        assert!(failure.is_none(), "{}", failure.unwrap());
        assert!(runs >= 5 * 720);
        eprintln!("{}: {} fences, {runs} runs", d.part, d.fences.len());
    }
}

/// The control: set one fence after the first far enough off and the design fails, and
/// not before the angle tolerance it states.
#[test]
fn a_fence_set_beyond_the_margin_fails_the_replay() {
    let (p, d) = designs().swap_remove(0);
    assert!(d.fences.len() >= 2, "the rectangle needs two fences");
    let eps = d.angle_tolerance_deg;
    let mut failed_at = None;
    for k in 1..=80 {
        let scale = 1.0 + 0.25 * k as f64;
        if replay_moved(&p, &d, scale).1.is_some() {
            failed_at = Some(scale * eps);
            break;
        }
    }
    let e = failed_at.expect("some fence error breaks the design");
    eprintln!(
        "control: failed at {e}°, margin {:?}",
        d.verification.min_margin_deg
    );
    assert!(
        e > eps,
        "failed at {e}°, within the stated tolerance {eps}°"
    );
    // It breaks no later than the smallest margin plus the tolerance allows.
    let m = d.verification.min_margin_deg.unwrap();
    assert!(
        e <= m + eps + 0.25 * eps + 1e-9,
        "failed at {e}°, margin {m}°"
    );
}

/// Every fence's stated distance bounds the simulated belt travel of parts moved to the
/// boundary of the design's tolerance set (`tolerance_set::moved`: the CM on its circle in
/// eight directions, the vertices on theirs), every fence set at either end of its angle
/// interval (all up, all down, alternating), the part leaving each fence with no exit turn
/// or the whole one: fence 1 from the ends of the moved part's own steps, the start margin
/// inside, and from their middles (at most 24 of them, evenly);
/// each later fence from where the one before left it (the moved part's own push function,
/// the test's own, decides where it rests). The quasi-static simulator pushes the moved part
/// with the fence's face at its angle; its travel along the fence's motion may not exceed
/// the fence's `guaranteed_distance`.
#[test]
fn simulated_travel_of_moved_parts_stays_within_every_fence_distance() {
    use pushplan::action::robust::PartTolerances;
    use pushplan::mechanics::simulate::{simulate_part, SimOptions, STEP_TOLERANCE};
    use pushplan::plan::PlanKind;

    let tol = Tolerances::default();
    let mut all = designs();
    // A design with a vertex tolerance too.
    let r = load("rectangle.ron");
    let loose = DesignOptions {
        sim_passes: 40,
        part_tolerances: Some(PartTolerances {
            cm: 0.02 * r.radius(),
            vertex: 0.002 * r.radius(),
        }),
        ..DesignOptions::default()
    };
    let d = design(&r, &Belt::new(12.0 * diameter(&r)), &loose).unwrap();
    assert!(d.vertex_tolerance > 0.0);
    all.push((r, d));
    let sim = SimOptions::default();
    let (mut checked, mut worst, mut at) = (0usize, 0.0f64, String::new());
    for (p, d) in &all {
        let tols = PartTolerances {
            cm: d.cm_tolerance,
            vertex: d.vertex_tolerance,
        };
        let eps = d.angle_tolerance_deg.to_radians();
        let sm = d.start_margin_deg.to_radians();
        for k in 0..8 {
            let q = crate::tolerance_set::moved(p, &tols, k, &tol).expect("moved part");
            let verts: Vec<(f64, f64)> = q.vertices().iter().map(|v| (v.x, v.y)).collect();
            let c = q.center_of_mass();
            let f = crate::common::push_function(&verts, (c.x, c.y)).expect("push function");
            let sups: Vec<_> = crate::tolerance_set::supports(&q, &tol, 40 + k as u64)
                .into_iter()
                .step_by(2)
                .collect();
            let all_starts = crate::tolerance_set::starts(&verts, (c.x, c.y), PlanKind::Push, sm);
            let stride = all_starts.len().div_ceil(24).max(1);
            let starts: Vec<f64> = all_starts.into_iter().step_by(stride).collect();
            let n = d.fences.len();
            for pattern in 0..4 {
                let errs: Vec<f64> = (0..n)
                    .map(|i| crate::tolerance_set::action_error(pattern, i, eps))
                    .collect();
                for turns in [vec![0.0; n], vec![1.0; n]] {
                    for &psi0 in &starts {
                        for sup in &sups {
                            let mut psi = psi0;
                            for (i, fence) in d.fences.iter().enumerate() {
                                let beta = fence.angle_deg.to_radians() + errs[i];
                                let alpha = fence.side.alpha(beta);
                                let s = simulate_part(q.hull(), sup, psi, alpha, &sim, &tol)
                                    .expect("the simulation runs");
                                let stated = fence.guaranteed_distance;
                                let ratio = s.advance
                                    / (stated * (1.0 + STEP_TOLERANCE) + 1e-9 * p.radius());
                                if ratio > worst {
                                    worst = ratio;
                                    at = format!(
                                        "{} moved {k}, fence {} ({:+.3}°), from ψ {:.4}°: \
                                         travel {} against {stated}",
                                        d.part,
                                        i + 1,
                                        errs[i].to_degrees(),
                                        psi.to_degrees(),
                                        s.advance
                                    );
                                }
                                checked += 1;
                                // Where the part rests, and where it meets the next fence.
                                let Some(r) = f.eval(psi, tol.angle) else {
                                    break;
                                };
                                let Some(next) = d.fences.get(i + 1) else {
                                    break;
                                };
                                let phi = fence.side.push_angle(beta);
                                let sense = fence.side.exit_sense();
                                let gamma = fence
                                    .tail
                                    .as_ref()
                                    .map_or(beta, |t| t.end_angle_deg.to_radians() + errs[i]);
                                let theta = phi + PI - r
                                    + sense * (beta - gamma)
                                    + sense * turns[i] * gamma;
                                let nb = next.angle_deg.to_radians() + errs[i + 1];
                                psi = angle::normalize(next.side.push_angle(nb) + PI - theta);
                            }
                        }
                    }
                }
            }
        }
    }
    eprintln!("{checked} simulated fence pushes; worst travel/stated {worst:.4} ({at})");
    assert!(checked > 1000, "only {checked} simulated pushes");
    assert!(worst <= 1.0, "{at}");
}
