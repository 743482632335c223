//! Grasp speed: the guaranteed ranges of a 20-vertex part (target < 10 ms; model built
//! once, and with the model built inside the loop) and a push-grasp plan for the
//! 1,000-vertex blob in `parts/` (target < 50 ms, `planners::part::plan_part` end to end
//! with the default options).

use std::f64::consts::{PI, TAU};
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use pushplan::geometry::Part;
use pushplan::grasp::GraspModel;
use pushplan::plan::PlanKind;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::{Tolerances, Vec2};
use rand::{Rng, SeedableRng};

/// A 20-vertex star polygon (radii 20 to 40 mm at sorted random angles).
fn star20() -> Part {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(20);
    let mut a: Vec<f64> = (0..20).map(|_| rng.random_range(0.0..TAU)).collect();
    a.sort_by(f64::total_cmp);
    let v = a
        .iter()
        .map(|&t| {
            let r = rng.random_range(20.0..40.0);
            Vec2::new(r * t.cos(), r * t.sin())
        })
        .collect();
    Part::new("star-20", "mm", v, None, &Tolerances::default()).expect("a valid star polygon")
}

fn ranges(c: &mut Criterion) {
    let tol = Tolerances::default();
    let p = star20();
    let opening = 2.1 * p.radius();
    let m = GraspModel::new(&p, PI / 2.0, &tol).unwrap();
    assert!(!m.ranges(opening, 1.0).is_empty());
    c.bench_function("grasp/ranges/star-20", |b| {
        b.iter(|| black_box(m.ranges(black_box(opening), 1.0)))
    });
    c.bench_function("grasp/model+ranges/star-20", |b| {
        b.iter(|| {
            let m = GraspModel::new(&p, PI / 2.0, &tol).unwrap();
            black_box(m.ranges(black_box(opening), 1.0))
        })
    });
}

fn push_grasp_plan(c: &mut Criterion) {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/parts/blob-1000.ron");
    let p = pushplan::io::load_part(path).expect("blob-1000 loads");
    let opts = PlanOptions::default();
    c.bench_function("grasp/push-grasp-plan/blob-1000", |b| {
        b.iter(|| black_box(plan_part(&p, PlanKind::PushGrasp, &opts).unwrap()))
    });
}

criterion_group!(benches, ranges, push_grasp_plan);
criterion_main!(benches);
