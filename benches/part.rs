//! Analysis of a part: validation, hull, radius and width functions, stable edges, push and
//! squeeze functions, symmetry. The file is read and parsed outside the timed loop.
//!
//! Run: `cargo bench --bench part -- --warm-up-time 1 --measurement-time 3`.

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use pushplan::analysis::PartAnalysis;
use pushplan::geometry::Part;
use pushplan::io::PartFile;
use pushplan::{Tolerances, Vec2};

fn load(name: &str) -> (String, Vec<Vec2>, Option<Vec2>) {
    let path = format!("{}/parts/{name}", env!("CARGO_MANIFEST_DIR"));
    let f: PartFile = ron::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let v = f.vertices.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    (f.name, v, f.center_of_mass.map(|(x, y)| Vec2::new(x, y)))
}

fn analyse(name: &str, v: &[Vec2], cm: Option<Vec2>, tol: &Tolerances) -> PartAnalysis {
    let p = Part::new(name, "mm", v.to_vec(), cm, tol).unwrap();
    PartAnalysis::new(&p, tol)
}

fn bench(c: &mut Criterion) {
    let tol = Tolerances::default();
    let (name, v, cm) = load("blob-1000.ron");
    c.bench_function("analyse blob-1000 (validate + hull + functions)", |b| {
        b.iter(|| analyse(&name, black_box(&v), cm, &tol))
    });
    // A convex 1,000-gon (every vertex on the hull): the worst case for the functions.
    let convex: Vec<Vec2> = (0..1000)
        .map(|i| {
            let t = TAU * i as f64 / 1000.0 + 0.001 * (i as f64 * 0.7).sin();
            Vec2::new(40.0 * t.cos(), 25.0 * t.sin())
        })
        .collect();
    c.bench_function("analyse convex 1000-gon", |b| {
        b.iter(|| analyse("ellipse", black_box(&convex), None, &tol))
    });
    let p = Part::new("blob", "mm", v.clone(), cm, &tol).unwrap();
    c.bench_function("functions only, blob-1000 (validated part)", |b| {
        b.iter(|| PartAnalysis::new(black_box(&p), &tol))
    });
    let (name, v, cm) = load("rectangle.ron");
    c.bench_function("analyse rectangle", |b| {
        b.iter(|| analyse(&name, black_box(&v), cm, &tol))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
