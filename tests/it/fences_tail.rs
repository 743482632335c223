//! Curved fence tails on the library's parts (`parts/`), simulated
//! ([`pushplan::fences::sim::tail`]): a tail designed with exact tolerances keeps every
//! resting edge, on both rails, for supports inside the part and for the slowest supports
//! of the disk the design bounds (diametral dipods of the circumscribed circle along the
//! edge's normal); scaled down, it loses the edge (how far is the design's tightness).

use pushplan::action::robust::PartTolerances;
use pushplan::fences::sim::tail::simulate_tail;
use pushplan::fences::tail::{design_tail, edge_lever, TailShape, TailSpec, TAIL_PIECES};
use pushplan::fences::Side;
use pushplan::geometry::hull::edge_normal;
use pushplan::mechanics::families::adversarial_supports;
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::support::{diametral_dipod, Support, SupportSampler};
use pushplan::{angle, Part, Tolerances, Vec2};

use crate::cli_support::part_file;

const STEP: f64 = 1.0 / 800.0;

fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

fn load(name: &str) -> Part {
    pushplan::io::load_part_with(part_file(name), &Tolerances::default()).unwrap()
}

fn spec(beta_deg: f64) -> TailSpec {
    TailSpec {
        beta: beta_deg.to_radians(),
        end: 1f64.to_radians(),
        angle_tolerance: 0.0,
        part_tolerances: PartTolerances {
            cm: 0.0,
            vertex: 0.0,
        },
        pieces: TAIL_PIECES,
    }
}

/// The first point of the polygon's boundary on the ray from the CM at angle `w`, moved in
/// by a thousandth.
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

/// All the weight at `q`, balanced about the CM by `c1` and `c2`.
fn balanced(q: Vec2, c1: Vec2, c2: Vec2) -> Option<Support> {
    let det = cross(c1, c2);
    let (w1, w2) = (cross(-q, c2) / det, cross(c1, -q) / det);
    (w1 > 0.0 && w2 > 0.0)
        .then(|| Support::new(vec![q, c1, c2], vec![1.0, w1, w2], &Tolerances::default()).ok())
        .flatten()
}

/// A near-dipod on the part's rim along `w`, balanced 2° either side of the opposite
/// direction.
fn near_dipod(p: &Part, w: f64) -> Option<Support> {
    let poly = p.vertices_about_cm();
    let (pi, sp) = (std::f64::consts::PI, 2f64.to_radians());
    balanced(
        rim(&poly, w)?,
        rim(&poly, w + pi + sp)?,
        rim(&poly, w + pi - sp)?,
    )
}

/// Supports inside the part: a uniform tripod, `corners` corner supports on up to 12 hull
/// vertices and as many corner tripods, a few adversarial rim supports, near-dipods on the
/// rim along `directions` angles (the edge's normal first) and vertex dipods.
fn part_supports(
    p: &Part,
    edge: usize,
    seed: usize,
    corners: usize,
    directions: usize,
) -> Vec<Support> {
    let tol = Tolerances::default();
    let poly = p.vertices_about_cm();
    let sampler = SupportSampler::polygon(&poly, &tol).unwrap();
    let mut rng = chunk_rng(41, seed);
    let m = p.hull().len();
    let mut out = vec![sampler.tripod(&mut rng).unwrap()];
    for _ in 0..corners {
        out.extend(sampler.corner_k_point(&mut rng, m.clamp(4, 12)).ok());
        out.extend(sampler.corner_tripod(&mut rng).ok());
    }
    let adv = adversarial_supports(&poly, p.hull(), &tol);
    out.extend(adv.into_iter().step_by(7).take(3));
    let nu = edge_normal(p.hull(), edge);
    for j in 0..directions {
        let w = nu + std::f64::consts::TAU * j as f64 / directions as f64;
        out.extend(near_dipod(p, w));
    }
    out.extend(vertex_dipods(p, edge, 2));
    out
}

/// The disk's slowest supports: diametral dipods of radius `a` along the edge's normal and
/// up to 1° off it (`all: false`: along it and 0.75° off).
fn disk_supports(p: &Part, edge: usize, all: bool) -> Vec<Support> {
    let nu = edge_normal(p.hull(), edge);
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

/// Dipods inside the part: the hull vertices (moved in by a thousandth) nearest the line of
/// the edge's normal, each balanced by the rim opposite (the gear's tooth tips).
fn vertex_dipods(p: &Part, edge: usize, count: usize) -> Vec<Support> {
    let poly = p.vertices_about_cm();
    let nu = angle::unit(edge_normal(p.hull(), edge));
    let off = |v: &Vec2| cross(v / v.norm(), nu).abs();
    let mut hull = p.hull().to_vec();
    hull.sort_by(|a, b| off(a).total_cmp(&off(b)));
    hull.iter()
        .filter_map(|v| {
            let (q, c) = (
                v * 0.999,
                rim(&poly, v.y.atan2(v.x) + std::f64::consts::PI)?,
            );
            Support::new(vec![q, c], vec![c.norm(), q.norm()], &Tolerances::default()).ok()
        })
        .take(count)
        .collect()
}

/// The resting edges: the CM's foot strictly inside (both rails agree).
fn resting(p: &Part) -> Vec<usize> {
    (0..p.hull().len())
        .filter(|&e| edge_lever(p, e, Side::Left).is_ok())
        .collect()
}

#[test]
fn designed_tails_keep_every_resting_edge_of_the_library_parts() {
    let tol = Tolerances::default();
    let mut report = Vec::new();
    let mut sims = 0;
    for name in [
        "rectangle.ron",
        "square.ron",
        "equilateral-triangle.ron",
        "trapezoid.ron",
        "t-part.ron",
        "l-bracket.ron",
        "five-sided.ron",
        "right-triangle-345.ron",
        "offset-cm-plate.ron",
        "hinge-plate.ron",
        "gear-24.ron",
    ] {
        let p = load(name);
        let mut edges = resting(&p);
        assert!(!edges.is_empty(), "{name}");
        // The gear's 48 hull edges are two kinds (tooth tops and gaps), 24 of each.
        edges.truncate(if name == "gear-24.ron" { 2 } else { 12 });
        let (mut in_part, mut disk) = (0.0f64, 0.0f64);
        for (k, &edge) in edges.iter().enumerate() {
            let beta = [20.0, 40.0, 60.0][k % 3];
            let mut sup = part_supports(&p, edge, k, 1, 2);
            let n_part = sup.len();
            sup.extend(disk_supports(&p, edge, false));
            for side in [Side::Left, Side::Right] {
                let shape = design_tail(&p, &[edge], side, &spec(beta), &tol).unwrap();
                for (i, s) in sup.iter().enumerate() {
                    let r = simulate_tail(p.hull(), s, edge, &shape, STEP, &tol).unwrap();
                    assert!(
                        !r.lost && r.max_lever_ratio < 1.0,
                        "{name} edge {edge} {side:?} {beta}°: support {i} lost the edge ({})",
                        r.max_lever_ratio
                    );
                    let worst = if i < n_part { &mut in_part } else { &mut disk };
                    *worst = worst.max(r.max_lever_ratio);
                    sims += 1;
                }
            }
        }
        report.push(format!("{name}: {in_part:.4} in the part, {disk:.4} disk"));
    }
    println!(
        "largest lever ratios ({sims} simulations):\n{}",
        report.join("\n")
    );
}

/// The smallest scale (to 2⁻⁹) of `shape` at which `s` keeps the edge.
fn loss_scale(p: &Part, s: &Support, edge: usize, shape: &TailShape) -> f64 {
    let tol = Tolerances::default();
    let (mut lo, mut hi) = (0.4, 1.0);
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

/// The design's tightness on four library parts (left rail, 40°, the first resting edge):
/// the scale below which the worst support found loses the edge, among the part's own
/// supports (the two worst at full length, by their largest lever ratio, bisected) and for
/// the disk's near-dipod along the edge's normal.
#[test]
fn scaled_down_tails_lose_the_edge_of_the_library_parts() {
    let tol = Tolerances::default();
    // (part, whether its own supports lose the edge at 0.8 (`None`: too near to call), the
    // range of their loss scale, of the disk's)
    let cases = [
        ("t-part.ron", None, (0.78, 0.82), (0.97, 0.99)),
        ("l-bracket.ron", Some(false), (0.66, 0.70), (0.945, 0.97)),
        ("trapezoid.ron", Some(false), (0.61, 0.66), (0.945, 0.97)),
        ("gear-24.ron", Some(true), (0.98, 1.0), (0.99, 1.0)),
    ];
    for (name, loses, part_range, disk_range) in cases {
        let p = load(name);
        let edge = resting(&p)[0];
        let shape = design_tail(&p, &[edge], Side::Left, &spec(40.0), &tol).unwrap();
        let sup = part_supports(&p, edge, 0, 6, 12);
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
            "{name} edge {edge} (e {:.2}, a {:.2}): worst ratio {:.4}, lost below {part:.4} (in the part), {disk:.4} (disk)",
            edge_lever(&p, edge, Side::Left).unwrap().e,
            p.radius(),
            ranked[0].0,
        );
        if let Some(loses) = loses {
            assert_eq!(part > 0.8, loses, "{name}: {part}");
        }
        assert!(part > part_range.0 && part < part_range.1, "{name}: {part}");
        assert!(disk > disk_range.0 && disk < disk_range.1, "{name}: {disk}");
    }
}
