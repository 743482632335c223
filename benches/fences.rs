//! Fence design: planning with exact verification (replay with windows, no simulation), and
//! the belt simulation's evidence: 1,000 passes (the CLI's 10,000 scale linearly) of the
//! rectangle's design (the catalog's 780 mm belt, lane clear of the left rail) and of the
//! 24-tooth gear's (96 vertices, 48 on the hull; a 5000 mm belt, fence angles 2°..10°:
//! limits that give it a design).

use criterion::{criterion_group, criterion_main, Criterion};
use pushplan::fences::sim::simulate_design;
use pushplan::fences::{design, Belt, DesignOptions};
use pushplan::geometry::Part;
use pushplan::Tolerances;

fn load(name: &str) -> Part {
    let path = format!("{}/parts/{name}", env!("CARGO_MANIFEST_DIR"));
    pushplan::io::load_part_with(path, &Tolerances::default()).expect("part")
}

fn bench(c: &mut Criterion) {
    let tol = Tolerances::default();
    let exact = DesignOptions {
        sim_passes: 0,
        ..DesignOptions::default()
    };
    let rect = load("rectangle.ron");
    c.bench_function("fences/design+replay/rectangle", |b| {
        b.iter(|| design(&rect, &Belt::new(800.0), &exact).expect("design"))
    });
    let gear = load("gear-24.ron");
    c.bench_function("fences/refusal/gear-24 (24 vertices)", |b| {
        b.iter(|| design(&gear, &Belt::new(600.0), &exact).expect_err("no design"))
    });
    let mut belt = Belt::new(780.0);
    belt.entry.0 = 65.0;
    let d = design(&rect, &belt, &exact).expect("design");
    let mut gear_belt = Belt::new(5000.0);
    gear_belt.min_angle = 2f64.to_radians();
    gear_belt.max_angle = 10f64.to_radians();
    gear_belt.entry.0 = 2.0 * pushplan::fences::diameter(&gear);
    let dg = design(&gear, &gear_belt, &exact).expect("gear design");
    let mut g = c.benchmark_group("fences/simulation");
    g.sample_size(10);
    g.bench_function("rectangle, 1000 passes", |b| {
        b.iter(|| simulate_design(&rect, &d, 1, 1000, &tol).expect("simulation"))
    });
    g.bench_function("gear-24, 1000 passes", |b| {
        b.iter(|| simulate_design(&gear, &dg, 1, 1000, &tol).expect("simulation"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
