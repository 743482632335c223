//! Planner speed: a 20-vertex part's functions (target < 1 ms), a 1,000-vertex part's
//! functions (target < 50 ms), and synthetic step functions with many steps.
//!
//! Functions come from the test-only sampling helper in `tests/it/common` (not timed);
//! `part/*` runs `planners::part::plan_part` end to end on real parts.

// Shared with the integration tests, which use all of it; the benches use a part.
#[allow(dead_code)]
#[path = "../tests/it/common/mod.rs"]
mod common;

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use pushplan::action::FunctionModel;
use pushplan::mechanics::{Step, StepFunction};
use pushplan::plan::PlanKind;
use pushplan::planners::{self, PlanOptions};
use rand::{Rng, SeedableRng};

/// `n` vertices at random angles on an ellipse with axes 2 and 1: a convex `n`-gon.
fn ellipse_polygon(n: usize, seed: u64) -> Vec<(f64, f64)> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut a: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..TAU)).collect();
    a.sort_by(f64::total_cmp);
    a.iter().map(|&t| (2.0 * t.cos(), t.sin())).collect()
}

/// A synthetic function with `n` steps of random widths over a turn (period 2π).
fn synthetic(n: usize, seed: u64) -> StepFunction {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let w: Vec<f64> = (0..n).map(|_| rng.random_range(0.2..1.0)).collect();
    let total: f64 = w.iter().sum();
    let mut from = 0.1;
    let steps = w
        .iter()
        .map(|&wi| {
            let width = wi / total * TAU;
            let s = Step {
                from,
                to: from + width,
                result: from + width * rng.random_range(0.1..0.9),
            };
            from += width;
            s
        })
        .collect::<Vec<_>>();
    let mut steps = steps;
    let last = steps.len() - 1;
    steps[last].to = steps[0].from + TAU;
    StepFunction { steps, period: TAU }
}

/// Planning options of the benches: [`PlanOptions::exact`], so that the figures compare with
/// those from before tolerances were planned for (the same plans; `tolerant` benches the
/// defaults).
fn exact() -> PlanOptions {
    PlanOptions::exact()
}

fn bench(c: &mut Criterion) {
    let opts = exact();
    let d = common::stand_in_distance;
    let mut cases: Vec<(String, PlanKind, StepFunction)> = Vec::new();
    for n in [20usize, 1000] {
        let v = ellipse_polygon(n, 1);
        let cm = common::centroid(&v);
        if let Some(f) = common::push_function(&v, cm) {
            cases.push((format!("push_{n}_vertices"), PlanKind::Push, f));
        }
        if let Some(f) = common::squeeze_function(&v) {
            cases.push((format!("squeeze_{n}_vertices"), PlanKind::Squeeze, f));
        }
    }
    for n in [20usize, 100] {
        cases.push((
            format!("synthetic_{n}_steps"),
            PlanKind::Push,
            synthetic(n, 2),
        ));
    }
    for (name, kind, f) in &cases {
        let model = FunctionModel::new(*kind, f.clone(), d);
        let p = planners::plan(&model, &opts).expect("plan");
        eprintln!(
            "{name}: {} steps per turn, period {:.1}°, plan of {} actions",
            f.steps.len(),
            f.period.to_degrees(),
            p.steps.len()
        );
        c.bench_function(&format!("search/{name}"), |b| {
            b.iter(|| planners::plan(black_box(&model), &opts).expect("plan"))
        });
        c.bench_function(&format!("goldberg/{name}"), |b| {
            b.iter(|| planners::plan_goldberg(black_box(&model), &opts).expect("plan"))
        });
    }
}

/// End to end on real parts (function building with the part model, guaranteed
/// distances, search + Goldberg cross-check, exact replay): a near-regular 20-gon (the
/// hard case: many stable edges of nearly equal width, long plans) and a random convex
/// 20-gon (target < 1 ms), and parts/blob-1000.ron (target < 50 ms).
fn bench_parts(c: &mut Criterion) {
    use pushplan::geometry::Part;
    use pushplan::planners::part::plan_part;
    use pushplan::{Tolerances, Vec2};
    let tol = Tolerances::default();
    // A 20-gon with one vertex pulled in, so the push function has period 360°.
    let mut v: Vec<Vec2> = (0..20)
        .map(|i| {
            let t = TAU * i as f64 / 20.0;
            let r = if i == 0 {
                0.9
            } else {
                1.0 + 0.05 * (3.0 * t).sin()
            };
            Vec2::new(30.0 * r * t.cos(), 30.0 * r * t.sin())
        })
        .collect();
    v.rotate_left(3);
    let gon = Part::new("20-gon", "mm", v, None, &tol).expect("20-gon");
    // A convex 20-gon with vertices at random angles on an ellipse (as in `bench`).
    let random: Vec<Vec2> = ellipse_polygon(20, 1)
        .iter()
        .map(|&(x, y)| Vec2::new(30.0 * x, 30.0 * y))
        .collect();
    let random = Part::new("20-random", "mm", random, None, &tol).expect("20-random");
    let blob_path = concat!(env!("CARGO_MANIFEST_DIR"), "/parts/blob-1000.ron");
    let blob = pushplan::io::load_part(blob_path).expect("blob-1000");
    let opts = exact();
    let tolerant = PlanOptions::default();
    for (name, part) in [
        ("20_gon", &gon),
        ("20_random", &random),
        ("blob_1000", &blob),
    ] {
        for kind in [PlanKind::Push, PlanKind::Squeeze] {
            let pp = plan_part(part, kind, &opts).expect("plan");
            eprintln!(
                "{name} {kind:?}: {} steps per turn, plan of {} actions",
                pp.function.steps.len(),
                pp.plan.steps.len()
            );
            c.bench_function(&format!("part/{name}/{kind:?}"), |b| {
                b.iter(|| plan_part(black_box(part), kind, &opts).expect("plan"))
            });
            // With the default angle and part tolerances (a plan, or the refusal with its
            // reason: the bisection for the largest workable tolerance included).
            c.bench_function(&format!("tolerant/{name}/{kind:?}"), |b| {
                b.iter(|| plan_part(black_box(part), kind, &tolerant).is_ok())
            });
        }
    }
}

/// Parts with a knife edge, planned on every branch (`planners::branching`): the
/// L-bracket's push (CM exactly over a hull vertex) and blob-1000 with its CM moved (by
/// 0.06 mm) to lie exactly over the end of one of its 173 hull edges.
fn bench_branches(c: &mut Criterion) {
    use pushplan::geometry::Part;
    use pushplan::planners::part::{plan_part, PlannerUsed};
    use pushplan::{Tolerances, Vec2};
    let tol = Tolerances::default();
    let load = |name: &str| {
        let path = format!("{}/parts/{name}.ron", env!("CARGO_MANIFEST_DIR"));
        pushplan::io::load_part(path).expect("an example part")
    };
    let l = load("l-bracket");
    let blob = load("blob-1000");
    // The foot of the new CM on hull edge A → B at B, as near the old CM as possible.
    let h = blob.hull();
    let moved = (0..h.len())
        .map(|i| {
            let (a, b) = (h[i], h[(i + 1) % h.len()]);
            let e = (b - a).normalize();
            let inward = Vec2::new(-e.y, e.x);
            b - b.dot(&inward) * inward
        })
        .min_by(|p, q| p.norm().total_cmp(&q.norm()))
        .expect("a hull");
    let knife = Part::new(
        "blob-knife",
        "mm",
        blob.vertices().to_vec(),
        Some(blob.center_of_mass() + moved),
        &tol,
    )
    .expect("blob with its CM over a hull vertex");
    let opts = PlanOptions::default();
    for (name, part) in [("l_bracket", &l), ("blob_1000_knife", &knife)] {
        let pp = plan_part(part, PlanKind::Push, &opts).expect("plan");
        assert_eq!(pp.planner, PlannerUsed::Branching);
        eprintln!(
            "{name}: push plan of {} actions on every branch",
            pp.plan.steps.len()
        );
        c.bench_function(&format!("branches/{name}/Push"), |b| {
            b.iter(|| plan_part(black_box(part), PlanKind::Push, &opts).expect("plan"))
        });
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench, bench_parts, bench_branches
}
criterion_main!(benches);
