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

criterion_group!(benches, bench);
criterion_main!(benches);
