//! Alignment: one exact bound (target < 20 µs) and one simulated push of 1,000 steps
//! (target < 1 ms).
//!
//! Run: `cargo bench --bench align -- --warm-up-time 1 --measurement-time 3`.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use pushplan::geometry::Part;
use pushplan::io::PartFile;
use pushplan::mechanics::align::{align, guaranteed_advance};
use pushplan::mechanics::sample::chunk_rng;
use pushplan::mechanics::simulate::{simulate_part, SimOptions};
use pushplan::mechanics::support::SupportSampler;
use pushplan::{Tolerances, Vec2};

fn load(name: &str, tol: &Tolerances) -> Part {
    let path = format!("{}/parts/{name}", env!("CARGO_MANIFEST_DIR"));
    let f: PartFile = ron::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let v = f.vertices.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    Part::new(
        &f.name,
        "mm",
        v,
        f.center_of_mass.map(|(x, y)| Vec2::new(x, y)),
        tol,
    )
    .unwrap()
}

fn bench(c: &mut Criterion) {
    let tol = Tolerances::default();
    let alpha = 70f64.to_radians();
    for name in ["l-bracket.ron", "blob-1000.ron"] {
        let p = load(name, &tol);
        c.bench_function(&format!("guaranteed_advance {name} (α = 70°)"), |b| {
            b.iter(|| guaranteed_advance(black_box(&p), black_box(1.3), alpha, &tol).unwrap())
        });
    }
    let p = load("l-bracket.ron", &tol);
    // The L-bracket at ψ = 1.3 with α = 70°; 1,000 steps over its rotation.
    let rot = align(&p, 1.3, alpha, &tol).unwrap().rotation.abs();
    let sampler = SupportSampler::polygon(p.hull(), &tol).unwrap();
    let s = sampler.tripod(&mut chunk_rng(3, 0)).unwrap();
    let opts = SimOptions {
        max_step: rot / 1000.0,
        record: false,
    };
    let steps = simulate_part(p.hull(), &s, 1.3, alpha, &opts, &tol)
        .unwrap()
        .steps;
    c.bench_function(
        &format!("simulate_part l-bracket, tripod, {steps} steps"),
        |b| b.iter(|| simulate_part(p.hull(), black_box(&s), 1.3, alpha, &opts, &tol).unwrap()),
    );
}

/// The planners' step distances: 1,000 starts spread over the circle per iteration, looked
/// up in the precomputed tables and, for comparison, by walking the hull.
fn bench_step_distances(c: &mut Criterion) {
    use pushplan::action::distance::{
        push_step_distance, squeeze_step_distance, PushStepDistances, SqueezeStepDistances,
    };
    let tol = Tolerances::default();
    let starts: Vec<f64> = (0..1000).map(|i| 0.001 + i as f64 * 0.006_281).collect();
    for name in ["gear-24.ron", "blob-1000.ron"] {
        let p = load(name, &tol);
        let pushes = PushStepDistances::new(&p, &tol);
        let squeezes = SqueezeStepDistances::new(&p);
        c.bench_function(&format!("step_distances/{name}/push_table_x1000"), |b| {
            b.iter(|| {
                let mut total = 0.0;
                for &s in &starts {
                    total += pushes.get(black_box(s), 0.0).unwrap_or(0.0);
                }
                total
            })
        });
        c.bench_function(&format!("step_distances/{name}/push_walk_x1000"), |b| {
            b.iter(|| {
                let mut total = 0.0;
                for &s in &starts {
                    total += push_step_distance(&p, black_box(s), 0.0, &tol).unwrap_or(0.0);
                }
                total
            })
        });
        c.bench_function(&format!("step_distances/{name}/squeeze_table_x1000"), |b| {
            b.iter(|| {
                starts
                    .iter()
                    .map(|&s| squeezes.get(black_box(s), 0.3))
                    .sum::<f64>()
            })
        });
        c.bench_function(&format!("step_distances/{name}/squeeze_hull_x1000"), |b| {
            b.iter(|| {
                starts
                    .iter()
                    .map(|&s| squeeze_step_distance(&p, black_box(s), 0.3))
                    .sum::<f64>()
            })
        });
    }
}

criterion_group!(benches, bench, bench_step_distances);
criterion_main!(benches);
