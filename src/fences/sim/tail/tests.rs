//! Unit tests of the tail simulator: the derivation's rate and drift against the simulated
//! kinematics, designed tails keeping the edge (zero and default tolerances), shorter tails
//! losing it (the rule's tightness), and the hand-over to the tip exit.

use super::*;
use crate::action::robust::PartTolerances;
use crate::angle;
use crate::fences::belt::Side;
use crate::fences::exit::simulate_exit_observed;
use crate::fences::tail::{design_tail, TailSpec, TAIL_PIECES};
use crate::geometry::polygon::{test_part, Part};
use crate::mechanics::families::adversarial_supports;
use crate::mechanics::sample::chunk_rng;
use crate::mechanics::support::{diametral_dipod, SupportSampler};

const STEP: f64 = 1.0 / 800.0;
const SIDES: [Side; 2] = [Side::Left, Side::Right];

fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

fn rect() -> Part {
    let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
    test_part("rect", &v, &Tolerances::default())
}

fn square() -> Part {
    let v = [(0.0, 0.0), (30.0, 0.0), (30.0, 30.0), (0.0, 30.0)];
    test_part("square", &v, &Tolerances::default())
}

fn triangle() -> Part {
    let h = 30.0 * 3f64.sqrt() / 2.0;
    test_part(
        "triangle",
        &[(0.0, 0.0), (30.0, 0.0), (15.0, h)],
        &Tolerances::default(),
    )
}

/// A regular 24-gon of radius 20: nearly the disk the tail is designed for.
fn gon24() -> Part {
    let v: Vec<(f64, f64)> = (0..24)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 24.0;
            (20.0 * a.cos(), 20.0 * a.sin())
        })
        .collect();
    test_part("24-gon", &v, &Tolerances::default())
}

fn exact() -> PartTolerances {
    PartTolerances {
        cm: 0.0,
        vertex: 0.0,
    }
}

fn spec(beta_deg: f64, pt: PartTolerances, eps: f64) -> TailSpec {
    TailSpec {
        beta: beta_deg.to_radians(),
        end: 1f64.to_radians(),
        angle_tolerance: eps,
        part_tolerances: pt,
        pieces: TAIL_PIECES,
    }
}

/// The first point of `poly`'s boundary on the ray from the CM at angle `w`, moved in by a
/// thousandth of its distance.
fn rim(poly: &[Vec2], w: f64) -> Option<Vec2> {
    let u = angle::unit(w);
    let n = poly.len();
    let mut best = f64::INFINITY;
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let e = b - a;
        let den = cross(u, e);
        if den.abs() < 1e-15 {
            continue;
        }
        let (t, s) = (cross(a, e) / den, cross(a, u) / den);
        if t > 0.0 && (0.0..=1.0).contains(&s) {
            best = best.min(t);
        }
    }
    best.is_finite().then(|| u * (0.999 * best))
}

/// Nearly a dipod: all the weight at `q`, balanced about the CM by `c1`, `c2` (`None` when
/// the CM is not inside their triangle).
fn balanced(q: Vec2, c1: Vec2, c2: Vec2, tol: &Tolerances) -> Option<Support> {
    let det = cross(c1, c2);
    let (w1, w2) = (cross(-q, c2) / det, cross(c1, -q) / det);
    (w1 > 0.0 && w2 > 0.0)
        .then(|| Support::new(vec![q, c1, c2], vec![1.0, w1, w2], tol).ok())
        .flatten()
}

/// A point on the part's rim along `w`, balanced by two on the rim `spread` either side of
/// the opposite direction.
fn rim_tripod(poly: &[Vec2], w: f64, spread: f64, tol: &Tolerances) -> Option<Support> {
    let pi = std::f64::consts::PI;
    let (q, c1, c2) = (
        rim(poly, w)?,
        rim(poly, w + pi + spread)?,
        rim(poly, w + pi - spread)?,
    );
    balanced(q, c1, c2, tol)
}

/// The edge's outward normal.
fn normal(p: &Part, edge: usize) -> f64 {
    crate::geometry::hull::edge_normal(p.hull(), edge)
}

/// Supports inside the part: a uniform tripod, corner supports on every hull vertex (the
/// worst found for the rectangle, square and triangle), corner tripods, adversarial rim
/// supports (`adversarial` of them, evenly picked), rim tripods along the edge's normal and
/// the vertex dipods nearest it (the 24-gon's worst).
fn part_supports(p: &Part, edge: usize, seed: usize, adversarial: usize) -> Vec<Support> {
    part_supports_with(p, edge, seed, adversarial, 2)
}

/// [`part_supports`] with `corners` draws of each corner support.
fn part_supports_with(
    p: &Part,
    edge: usize,
    seed: usize,
    adversarial: usize,
    corners: usize,
) -> Vec<Support> {
    let tol = Tolerances::default();
    let poly = p.vertices_about_cm();
    let sampler = SupportSampler::polygon(&poly, &tol).unwrap();
    let mut rng = chunk_rng(23, seed);
    let m = p.hull().len();
    let mut out = vec![sampler.tripod(&mut rng).unwrap()];
    // (a square has no corner tripod strictly around its CM)
    for _ in 0..corners {
        out.extend(sampler.corner_k_point(&mut rng, m.max(4)).ok());
        out.extend(sampler.corner_tripod(&mut rng).ok());
    }
    let adv = adversarial_supports(&poly, p.hull(), &tol);
    let every = adv.len().div_ceil(adversarial.max(1)).max(1);
    out.extend(adv.into_iter().step_by(every));
    let nu = normal(p, edge);
    for w in [nu, nu + std::f64::consts::PI] {
        out.extend(rim_tripod(&poly, w, 2f64.to_radians(), &tol));
    }
    out.extend(vertex_dipods(p, edge, 2));
    out
}

/// The slowest-turning supports of the disk the tail is designed for (radius `a` about the
/// CM, mostly outside the part): diametral dipods along the edge's normal and up to 1° off
/// it (the worst found, within 0.25°: the locus tip `a²/e`); `all: false` only along it
/// and 0.75° off.
fn disk_supports(p: &Part, edge: usize, all: bool) -> Vec<Support> {
    let nu = normal(p, edge);
    let offsets: &[f64] = if all {
        &[0.0, -0.5, -1.0, 0.5]
    } else {
        &[0.0, -0.75]
    };
    offsets
        .iter()
        .map(|d| diametral_dipod(p.radius(), nu + d.to_radians()))
        .collect()
}

/// Dipods inside the part: each hull vertex (moved in by a thousandth) balanced by the rim
/// opposite, the `count` whose direction is nearest the edge's normal's line.
fn vertex_dipods(p: &Part, edge: usize, count: usize) -> Vec<Support> {
    let tol = Tolerances::default();
    let poly = p.vertices_about_cm();
    let nu = normal(p, edge);
    let off = |v: &Vec2| cross(v / v.norm(), angle::unit(nu)).abs();
    let mut hull: Vec<Vec2> = p.hull().to_vec();
    hull.sort_by(|a, b| off(a).total_cmp(&off(b)));
    hull.iter()
        .filter_map(|v| {
            let q = v * 0.999;
            let c = rim(&poly, v.y.atan2(v.x) + std::f64::consts::PI)?;
            Support::new(vec![q, c], vec![c.norm(), q.norm()], &tol).ok()
        })
        .take(count)
        .collect()
}

#[test]
fn the_curve_is_point_at() {
    let tol = Tolerances::default();
    for side in SIDES {
        let shape = design_tail(&rect(), &[1], side, &spec(40.0, exact(), 0.0), &tol).unwrap();
        let c = Curve::new(&shape);
        for i in 0..=400 {
            let g = 0.8 * (i as f64 / 400.0) - 0.05;
            let d = c.at(g) - shape.point_at(Vec2::zeros(), g);
            assert!(d.norm() <= 1e-12 * shape.length(), "γ {g}: {d:?}");
        }
    }
}

/// `ω = sin γ / (k + t·r)` and `dk/dx = cos γ − ω (R + h + n·r)` (the rule's derivation in
/// [`crate::fences::tail`]) against a turn of 10⁻⁶ rad about the solver's COR with the
/// simulator's geometry (turn, then advance the tail until tangent to the edge's line), at
/// states taken from simulations, half-way along the tail.
#[test]
fn the_rate_and_the_drift_are_the_derivations() {
    let tol = Tolerances::default();
    let (mut worst_rate, mut worst_drift, mut checked) = (0.0f64, 0.0f64, 0);
    for (p, edge) in [(rect(), 1), (rect(), 0), (triangle(), 0), (gon24(), 0)] {
        let mut supports = part_supports(&p, edge, edge, 1);
        supports.extend(disk_supports(&p, edge, false));
        for side in SIDES {
            let shape = design_tail(&p, &[edge], side, &spec(40.0, exact(), 0.0), &tol).unwrap();
            for s in &supports {
                let run = Run::new(p.hull(), s, edge, &shape, &tol).unwrap();
                let (mut q, mut start) = (run.start(), None);
                // Run to 15°, then to a state away from the pieces' ends.
                let near_node = |g: f64| shape.nodes.iter().any(|n| (n - g).abs() < 1e-4);
                while run.gamma(q.th) > 15f64.to_radians() || near_node(run.gamma(q.th)) {
                    match run.step(&q, &mut start, STEP).unwrap() {
                        Step::Moved(q1, _) => q = q1,
                        Step::Lost(_) => panic!("lost"),
                    }
                }
                let k = run.lever(&q);
                assert!(k > 1e-3 * run.g.e, "k {k}");
                let r = run.cor_at(k, None).unwrap().unwrap();
                let dth = 1e-6 * run.sense;
                let q1 = run.turn(&q, q.p + rotate(r, q.th), dth).unwrap();
                let (dx, dk) = (q1.travel - q.travel, run.lever(&q1) - k);
                let g = run.gamma(q.th);
                let piece = shape.nodes[1..].partition_point(|&x| x > g);
                let big_r = shape.radii[piece];
                let (t, n, h) = (-run.g.dir, -run.g.nu_v, run.g.foot.norm());
                let omega = g.sin() / (k + t.dot(&r));
                let drift = g.cos() - omega * (big_r + h + n.dot(&r));
                worst_rate = worst_rate.max((dth.abs() / dx / omega - 1.0).abs());
                // Relative to the larger of the drift's two terms (they nearly cancel).
                let size = g.cos().max(omega * (big_r + h + n.dot(&r)).abs());
                worst_drift = worst_drift.max((dk / dx - drift).abs() / size);
                checked += 1;
            }
        }
    }
    println!("{checked} states: rate within {worst_rate:.2e}, drift within {worst_drift:.2e}");
    assert!(checked >= 60);
    assert!(worst_rate < 1e-5, "rate off by {worst_rate}");
    assert!(worst_drift < 1e-5, "drift off by {worst_drift}");
}

/// Simulates every support on `shape`, returning the worst lever ratio (panics on a loss).
fn keeps(p: &Part, supports: &[Support], edge: usize, shape: &TailShape, what: &str) -> f64 {
    let tol = Tolerances::default();
    let mut worst: f64 = 0.0;
    for (i, s) in supports.iter().enumerate() {
        let r = simulate_tail(p.hull(), s, edge, shape, STEP, &tol).unwrap();
        assert!(
            !r.lost && r.max_lever_ratio < 1.0,
            "{what}: support {i} lost the edge (ratio {})",
            r.max_lever_ratio
        );
        worst = worst.max(r.max_lever_ratio);
    }
    worst
}

#[test]
fn designed_tails_keep_the_edge_for_every_support() {
    let tol = Tolerances::default();
    // Every edge (the 24-gon's are all alike: one of them).
    for (p, edges) in [
        (rect(), vec![0, 1, 2, 3]),
        (square(), vec![0, 1, 2, 3]),
        (triangle(), vec![0, 1, 2]),
        (gon24(), vec![13]),
    ] {
        let (mut in_part, mut disk) = (0.0f64, 0.0f64);
        for &edge in &edges {
            for (k, beta) in [20.0, 40.0, 60.0].into_iter().enumerate() {
                for side in SIDES {
                    let what = format!("{} edge {edge} {side:?} {beta}°", p.name());
                    let shape =
                        design_tail(&p, &[edge], side, &spec(beta, exact(), 0.0), &tol).unwrap();
                    let sup = part_supports(&p, edge, 10 * edge + k, 2);
                    in_part = in_part.max(keeps(&p, &sup, edge, &shape, &what));
                    let sup = disk_supports(&p, edge, false);
                    disk = disk.max(keeps(&p, &sup, edge, &shape, &what));
                }
            }
        }
        println!(
            "{}: largest lever ratio {in_part:.4} (supports in the part), {disk:.4} (disk)",
            p.name()
        );
        // The rule is tight for the disk's slowest supports.
        assert!(disk > 0.85, "{}: {disk}", p.name());
        if p.name() == "24-gon" {
            assert!(in_part > 0.95, "{in_part}");
        }
    }
}

/// `p` with its CM moved by `d` (part frame about the nominal CM).
fn moved_cm(p: &Part, d: Vec2) -> Part {
    let tol = Tolerances::default();
    Part::new(
        p.name(),
        "mm",
        p.vertices().to_vec(),
        Some(p.center_of_mass() + d),
        &tol,
    )
    .unwrap()
}

/// `shape` turned by `eps` with the fence (its tangent angles shifted).
fn turned(shape: &TailShape, eps: f64) -> TailShape {
    TailShape {
        side: shape.side,
        nodes: shape.nodes.iter().map(|g| g + eps).collect(),
        radii: shape.radii.clone(),
    }
}

#[test]
fn tolerant_tails_keep_the_edge_of_the_part_as_made_and_the_fence_as_set() {
    let tol = Tolerances::default();
    let eps = 0.5f64.to_radians();
    for (p, edge) in [(rect(), 1), (rect(), 0), (triangle(), 0)] {
        let pt = PartTolerances::default_for(&p);
        let nu = angle::unit(normal(&p, edge));
        let t = Vec2::new(-nu.y, nu.x);
        let mut worst: f64 = 0.0;
        for side in SIDES {
            let shape = design_tail(&p, &[edge], side, &spec(40.0, pt, eps), &tol).unwrap();
            for (j, d) in [nu, -nu, t, -t].into_iter().enumerate() {
                let q = moved_cm(&p, d * pt.cm);
                assert_eq!(q.hull().len(), p.hull().len());
                let mut sup = part_supports(&q, edge, j, 0)[..5].to_vec();
                sup.extend(disk_supports(&q, edge, false));
                for sign in [-1.0, 1.0] {
                    let what = format!("{} edge {edge} {side:?} CM {d:?} fence {sign}ε", p.name());
                    worst = worst.max(keeps(&q, &sup, edge, &turned(&shape, sign * eps), &what));
                }
            }
        }
        println!("{} edge {edge}: largest lever ratio {worst:.4}", p.name());
    }
}

/// The smallest scale (to 2⁻¹⁰) of `shape` at which `s` keeps the edge.
fn loss_scale(p: &Part, s: &Support, edge: usize, shape: &TailShape) -> f64 {
    let tol = Tolerances::default();
    let (mut lo, mut hi) = (0.5, 1.0);
    for _ in 0..9 {
        let mid = 0.5 * (lo + hi);
        let r = simulate_tail(p.hull(), s, edge, &shape.scaled(mid), STEP, &tol).unwrap();
        if r.lost {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// The tightness of the rule: the designed tail scaled down until some support loses the
/// edge, for the supports found worst (the part's corner supports and near-dipods, the
/// disk's near-dipod along the edge's normal), left rail, 40°.
#[test]
fn a_shorter_tail_loses_the_edge() {
    let tol = Tolerances::default();
    // (part, edge, its supports lose it at 0.8, the loss scale's range: part, disk)
    let cases = [
        (rect(), 0, false, (0.70, 0.75), (0.94, 0.97)),
        (rect(), 1, true, (0.87, 0.91), (0.97, 0.995)),
        (square(), 0, true, (0.83, 0.87), (0.96, 0.99)),
        (triangle(), 0, false, (0.74, 0.77), (0.95, 0.98)),
        (gon24(), 0, true, (0.96, 0.98), (0.96, 0.99)),
    ];
    for (p, edge, loses, part_range, disk_range) in cases {
        let shape = design_tail(&p, &[edge], Side::Left, &spec(40.0, exact(), 0.0), &tol).unwrap();
        let sup = part_supports_with(&p, edge, 0, 6, 8);
        // The two worst at full length, by their largest lever ratio.
        let mut ranked: Vec<(f64, usize)> = sup
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let r = simulate_tail(p.hull(), s, edge, &shape, STEP, &tol).unwrap();
                (r.max_lever_ratio, i)
            })
            .collect();
        ranked.sort_by(|a, b| b.0.total_cmp(&a.0));
        let part = ranked[..2]
            .iter()
            .map(|&(_, i)| loss_scale(&p, &sup[i], edge, &shape))
            .fold(0.0, f64::max);
        let disk = disk_supports(&p, edge, true)
            .iter()
            .map(|s| loss_scale(&p, s, edge, &shape))
            .fold(0.0, f64::max);
        println!(
            "{} edge {edge}: lost below {part:.4} (supports in the part), {disk:.4} (disk)",
            p.name()
        );
        assert_eq!(part > 0.8, loses, "{}: {part}", p.name());
        assert!(disk > 0.8);
        assert!(part > part_range.0 && part < part_range.1, "{part}");
        assert!(disk > disk_range.0 && disk < disk_range.1, "{disk}");
    }
}

#[test]
fn the_exit_starts_where_the_tail_ends() {
    let tol = Tolerances::default();
    let mut worst: f64 = 0.0;
    for (p, edge) in [(rect(), 0), (rect(), 1), (triangle(), 0), (square(), 0)] {
        let mut sup = part_supports(&p, edge, 3, 2);
        sup.extend(disk_supports(&p, edge, false));
        for side in SIDES {
            let shape = design_tail(&p, &[edge], side, &spec(30.0, exact(), 0.0), &tol).unwrap();
            let end_offset = *shape.points(Vec2::zeros()).last().unwrap();
            for s in &sup {
                let mut last = (f64::NAN, Vec2::zeros());
                let sim =
                    simulate_tail_observed(p.hull(), s, edge, &shape, STEP, &tol, &mut |a, c| {
                        last = (a, c)
                    })
                    .unwrap();
                assert!(!sim.lost);
                // The observer's frame: the CM from the tail's start.
                assert!((last.1 - end_offset - sim.cm_from_end).norm() < 1e-9 * p.radius());
                assert!((last.0 * side.exit_sense() - sim.turn).abs() < 1e-12);
                let mut first = None;
                let ex = simulate_exit_observed(
                    p.hull(),
                    s,
                    edge,
                    side,
                    shape.end_angle(),
                    sim.exit_start,
                    STEP,
                    &tol,
                    &mut |_, c| {
                        first.get_or_insert(c);
                    },
                )
                .unwrap();
                let d = first.unwrap() - sim.cm_from_end;
                assert!(d.norm() < 1e-9 * p.radius(), "CM off by {d:?}");
                let start = ex.orientation - ex.turn * side.exit_sense();
                let dth = angle::normalize(start - sim.orientation + 1.0) - 1.0;
                assert!(dth.abs() < 1e-12, "orientation off by {dth}");
                assert_eq!(
                    exit_after_tail(p.hull(), s, edge, &shape, &sim, STEP, &tol),
                    Ok(ex)
                );
                // The residual turn: in the rail's sense, below the end angle.
                assert!(ex.turn >= 0.0 && ex.turn < shape.end_angle(), "{}", ex.turn);
                worst = worst.max(ex.turn / shape.end_angle());
            }
        }
    }
    println!("residual exit turn at most {worst:.4} of the end angle");
}

#[test]
fn halving_the_step_changes_the_lever_ratio_little() {
    let tol = Tolerances::default();
    let mut worst = [0.0f64; 2];
    for (j, (p, edge)) in [(rect(), 1), (gon24(), 0)].into_iter().enumerate() {
        let shape = design_tail(&p, &[edge], Side::Left, &spec(40.0, exact(), 0.0), &tol).unwrap();
        for s in part_supports(&p, edge, 1, 0)
            .iter()
            .chain(&disk_supports(&p, edge, false))
        {
            let a = simulate_tail(p.hull(), s, edge, &shape, STEP, &tol).unwrap();
            let b = simulate_tail(p.hull(), s, edge, &shape, 0.5 * STEP, &tol).unwrap();
            let d = (a.max_lever_ratio - b.max_lever_ratio).abs();
            let d_end = (a.exit_start - b.exit_start).abs();
            worst[j] = worst[j].max(d.max(d_end));
            assert!(!a.lost && !b.lost);
        }
    }
    println!(
        "halving the step: rectangle within {:.1e}, 24-gon within {:.1e}",
        worst[0], worst[1]
    );
    assert!(worst[0] < 1e-3, "{worst:?}");
    assert!(worst[1] < 3e-3, "{worst:?}");
}

#[test]
fn a_lost_edge_has_no_exit_and_a_foot_outside_no_tail() {
    let tol = Tolerances::default();
    let p = gon24();
    let shape = design_tail(&p, &[0], Side::Left, &spec(40.0, exact(), 0.0), &tol).unwrap();
    let s = &disk_supports(&p, 0, false)[0];
    let short = shape.scaled(0.5);
    let sim = simulate_tail(p.hull(), s, 0, &short, STEP, &tol).unwrap();
    assert!(sim.lost && sim.max_lever_ratio == 1.0);
    assert!((sim.exit_start - 1.0).abs() < 1e-12);
    assert!(exit_after_tail(p.hull(), s, 0, &short, &sim, STEP, &tol).is_err());
    // An obtuse triangle: some edge has the CM's foot outside it.
    let t = test_part("t", &[(0.0, 0.0), (10.0, 0.0), (30.0, 5.0)], &tol);
    let one = Support::new(vec![Vec2::zeros()], vec![1.0], &tol).unwrap();
    assert!((0..3).any(|e| simulate_tail(t.hull(), &one, e, &shape, STEP, &tol).is_err()));
}

/// A tail ended early ([`TailShape::truncate`]) keeps the part flush down to its end, and
/// the part leaves it turning by less than that end angle: the window an early end hands on.
#[test]
fn a_tail_ended_early_keeps_the_edge_and_bounds_the_exit_turn() {
    let tol = Tolerances::default();
    let mut worst: f64 = 0.0;
    for (p, edge) in [(rect(), 0), (rect(), 1), (triangle(), 0)] {
        let mut sup = part_supports(&p, edge, 3, 2);
        sup.extend(disk_supports(&p, edge, false));
        for side in SIDES {
            let full = design_tail(&p, &[edge], side, &spec(40.0, exact(), 0.0), &tol).unwrap();
            for end_deg in [8.0, 15.0, 25.0] {
                let shape = full.truncate(f64::to_radians(end_deg)).unwrap();
                assert!((shape.end_angle().to_degrees() - end_deg).abs() < 1e-9);
                assert!(shape.length() < full.length());
                for s in &sup {
                    let sim = simulate_tail(p.hull(), s, edge, &shape, STEP, &tol).unwrap();
                    assert!(!sim.lost, "{} edge {edge} to {end_deg}°", p.name());
                    let ex = exit_after_tail(p.hull(), s, edge, &shape, &sim, STEP, &tol).unwrap();
                    assert!(ex.turn >= 0.0 && ex.turn < shape.end_angle(), "{}", ex.turn);
                    worst = worst.max(ex.turn / shape.end_angle());
                }
            }
        }
    }
    // The bound is reached, not just held: some support turns the part most of the way.
    assert!(worst > 0.9, "{worst}");
    println!("residual exit turn after an early end at most {worst:.4} of it");
}
