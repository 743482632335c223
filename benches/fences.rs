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
    // A 20-vertex part with a design: the regular 20-gon (fences at 15°..17.4°, the
    // steepest that release its 162° corners).
    let ngon = Part::new(
        "ngon-20",
        "mm",
        (0..20)
            .map(|k| {
                let t = k as f64 * std::f64::consts::TAU / 20.0;
                pushplan::Vec2::new(25.0 * t.cos(), 25.0 * t.sin())
            })
            .collect(),
        None,
        &tol,
    )
    .expect("part");
    c.bench_function("fences/design+replay/ngon-20 (20 vertices)", |b| {
        b.iter(|| design(&ngon, &Belt::new(1000.0), &exact).expect("design"))
    });
    let gear_design_belt = {
        let mut b = Belt::new(600.0);
        b.min_angle = 2f64.to_radians();
        b.max_angle = 14f64.to_radians();
        b
    };
    c.bench_function(
        "fences/design+replay/gear-24 (48 hull vertices, 2°..14°)",
        |b| b.iter(|| design(&gear, &gear_design_belt, &exact).expect("design")),
    );
    let belt = Belt::new(780.0);
    let d = design(&rect, &belt, &exact).expect("design");
    let mut gear_belt = Belt::new(5000.0);
    gear_belt.min_angle = 2f64.to_radians();
    gear_belt.max_angle = 10f64.to_radians();
    gear_belt.entry = Some((2.0 * pushplan::fences::diameter(&gear), 2500.0));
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
