//! Fence design: planning with exact verification (replay with windows, no simulation), the
//! curved tail of one fence, and the belt simulation's evidence: 1,000 and 10,000 passes
//! (the CLI's default) of the rectangle's design (the catalog's 780 mm belt, lane clear of
//! the left rail) and 1,000 of the 24-tooth gear's (96 vertices, 48 on the hull; a 5000 mm
//! belt, fence angles 2°..10°, lane from 2 D to 2500 mm).
//!
//! Every fence now ends in a curved tail (`pushplan::fences::tail`), may stand on either
//! rail, and the search is exact over the critical fence angles: the designs measured under
//! the ids kept from the straight-fence code (baseline `straight`) are not the designs of
//! then, and the simulation follows each tail. The 24-tooth gear on a 600 mm belt at the
//! default limits, the old refusal, now has a design (two fences); the refusals measured are
//! the T-part's (the search runs to its fixed point, then tries the wider limits) and the
//! 1000-vertex blob's (no first fence: its tail's end would catch the part).
//!
//! Targets: a 20-vertex design with exact verification under 10 ms, one fence's tail under
//! 1 ms, 10,000 simulated passes under 2 s on two cores.

use criterion::{criterion_group, criterion_main, Criterion};
use pushplan::action::robust::PartTolerances;
use pushplan::fences::catalog::catalog_belt;
use pushplan::fences::sim::simulate_design;
use pushplan::fences::tail::{design_tail, TailSpec, TAIL_PIECES};
use pushplan::fences::{design, diameter, Belt, DesignOptions, Side};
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
    // The T-part at the defaults: refused after the whole search (later fences reach no new
    // state), with the wider limits that would give a design named.
    let t_part = load("t-part.ron");
    c.bench_function("fences/refusal/t-part (defaults, 600 mm)", |b| {
        b.iter(|| design(&t_part, &Belt::new(600.0), &exact).expect_err("no design"))
    });
    // The blob at the defaults: refused before the search (no first fence on either rail).
    let blob = load("blob-1000.ron");
    c.bench_function("fences/refusal/blob-1000 (defaults, 600 mm)", |b| {
        b.iter(|| design(&blob, &Belt::new(600.0), &exact).expect_err("no design"))
    });
    // A 20-vertex part with a design: the regular 20-gon (now one tailed fence at 60°).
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
    let gear = load("gear-24.ron");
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

    // One fence's tail: the rectangle's long edge (hull edge 0) and short edge (1) on the
    // left rail, from the fence's 60° to the default end, 1°.
    let hull = rect.hull();
    let len = |e: usize| (hull[(e + 1) % hull.len()] - hull[e]).norm();
    assert_eq!((len(0), len(1)), (60.0, 25.0), "the rectangle's edges");
    let spec = TailSpec {
        beta: 60f64.to_radians(),
        end: 1f64.to_radians(),
        angle_tolerance: 0.5f64.to_radians(),
        part_tolerances: PartTolerances::default_for(&rect),
        pieces: TAIL_PIECES,
    };
    c.bench_function("fences/tail/rectangle (2 edges, 60°→1°)", |b| {
        b.iter(|| design_tail(&rect, &[0, 1], Side::Left, &spec, &tol).expect("tail"))
    });
    c.bench_function("fences/tail/rectangle (1 edge, 60°→1°)", |b| {
        b.iter(|| design_tail(&rect, &[0], Side::Left, &spec, &tol).expect("tail"))
    });

    // The rectangle's design on the catalog's belt (12 D = 780 mm; the same design as
    // `strategies/rectangle.fences.ron`).
    let belt = catalog_belt(diameter(&rect));
    assert_eq!(belt.width, 780.0, "the catalog's belt");
    let d = design(&rect, &belt, &exact).expect("design");
    // The gear's design with the old limits still exists, so it is designed here rather
    // than read from the catalog's (552 mm, 5°..60°) `strategies/gear-24.fences.ron`.
    let mut gear_belt = Belt::new(5000.0);
    gear_belt.min_angle = 2f64.to_radians();
    gear_belt.max_angle = 10f64.to_radians();
    gear_belt.entry = Some((2.0 * diameter(&gear), 2500.0));
    let dg = design(&gear, &gear_belt, &exact).expect("gear design");
    let mut g = c.benchmark_group("fences/simulation");
    g.sample_size(10);
    g.bench_function("rectangle, 1000 passes", |b| {
        b.iter(|| simulate_design(&rect, &d, 1, 1000, &tol).expect("simulation"))
    });
    g.bench_function("rectangle, 10000 passes", |b| {
        b.iter(|| simulate_design(&rect, &d, 1, 10_000, &tol).expect("simulation"))
    });
    g.bench_function("gear-24, 1000 passes", |b| {
        b.iter(|| simulate_design(&gear, &dg, 1, 1000, &tol).expect("simulation"))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
