//! Speed of the COR-locus engine: a 256-point boundary, one tripod COR, a million sampled
//! CORs on two threads.

use criterion::{criterion_group, criterion_main, Criterion};
use pushplan::mechanics::cor::cor;
use pushplan::mechanics::locus::PushGeometry;
use pushplan::mechanics::sample::{chunk_rng, sample_cors, SupportKind};
use pushplan::mechanics::support::SupportSampler;
use pushplan::{Tolerances, Vec2};
use std::hint::black_box;

fn geometry() -> PushGeometry {
    // The paper's fence example: α = 70°, |c| = 0.8125 a.
    let al = 70f64.to_radians();
    PushGeometry::new(1.0, Vec2::new(0.8125 * 0.3, 0.8125 * 0.954), al).unwrap()
}

fn bench(c: &mut Criterion) {
    let tol = Tolerances::default();
    let g = geometry();
    c.bench_function("boundary_256", |b| {
        b.iter(|| black_box(g.boundary(black_box(256), &tol).unwrap()))
    });
    let disk = SupportSampler::disk(1.0).unwrap();
    let mut rng = chunk_rng(1, 0);
    let tripods: Vec<_> = (0..1024).map(|_| disk.tripod(&mut rng).unwrap()).collect();
    let mut i = 0;
    c.bench_function("tripod_cor", |b| {
        b.iter(|| {
            i = (i + 1) % tripods.len();
            black_box(cor(&tripods[i], g.c(), g.alpha(), &tol).unwrap())
        })
    });
    let check = g.boundary(4096, &tol).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let mut group = c.benchmark_group("sampling");
    group.sample_size(10);
    group.bench_function("million_tripod_cors_2_threads", |b| {
        b.iter(|| {
            pool.install(|| {
                black_box(
                    sample_cors(&g, &check, &disk, SupportKind::Tripod, 1_000_000, 7, &tol)
                        .unwrap(),
                )
            })
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
