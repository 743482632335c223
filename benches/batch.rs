//! Catalog planning costs: `pushplan::batch::run_batch` over synthetic catalogs (push and
//! squeeze, each plan exactly verified), the simulated evidence of one plan at the
//! default number of runs, and the fence designs of `parts/` in a batch.
//!
//! ```text
//! cargo bench --bench batch -- --warm-up-time 1 --measurement-time 3 --noplot
//! ```
//!
//! The 10,000-part run and its peak memory against 1,000 parts are measured with the
//! command line (`docs/batch.md`, "Batch planning"), where the process's peak memory is its own.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use pushplan::batch::{run_batch, BatchOptions, Shard};
use pushplan::catalog::CatalogOptions;
use pushplan::evidence::{compute, default_seed, DEFAULT_RUNS};
use pushplan::plan::PlanKind;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;

#[path = "../tests/it/synthetic.rs"]
mod synthetic;
use synthetic::write_synthetic_catalog;

fn batch(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let parts = dir.path().join("parts");
    write_synthetic_catalog(&parts, 200, 1, 8..=64).unwrap();
    let mut g = c.benchmark_group("batch");
    g.sample_size(10);
    for runs in [0, DEFAULT_RUNS] {
        let mut catalog = CatalogOptions::new("bench");
        catalog.evidence_runs = runs;
        g.bench_function(
            format!("200 parts 8-64 vertices, push+squeeze, evidence {runs}"),
            |b| {
                b.iter(|| {
                    // A fresh output folder each time, so that nothing is skipped as current.
                    let out = tempfile::tempdir_in(dir.path()).unwrap();
                    let opts = BatchOptions {
                        catalog: catalog.clone(),
                        out_dir: out.path().to_path_buf(),
                        shard: Shard::ALL,
                        write_report: true,
                        fences: None,
                    };
                    black_box(run_batch(std::slice::from_ref(&parts), &opts, &|_| {}).unwrap())
                })
            },
        );
    }
    g.finish();
}

fn evidence(c: &mut Criterion) {
    let tol = pushplan::Tolerances::default();
    let part = pushplan::io::parse_part(
        &synthetic::synthetic_part("p", 3, 32).to_ron_string(),
        "p.ron",
    )
    .unwrap();
    let mut g = c.benchmark_group("evidence");
    g.sample_size(20);
    for kind in [PlanKind::Push, PlanKind::Squeeze] {
        let pp = plan_part(&part, kind, &PlanOptions::default()).unwrap();
        let seed = default_seed(&part, kind);
        g.bench_function(
            format!(
                "{} plan of {} steps, 32 vertices, {DEFAULT_RUNS} runs",
                kind.name(),
                pp.plan.steps.len()
            ),
            |b| b.iter(|| black_box(compute(&part, &pp.plan, DEFAULT_RUNS, seed, &tol))),
        );
    }
    g.finish();
}

/// Fence designs only (no plan kind) for the repository's `parts/` on a belt 960 wide, the
/// designer's defaults (400 simulated passes a design): three parts get a design, nine are
/// refused with the reason.
fn fences(c: &mut Criterion) {
    let dir = tempfile::tempdir().unwrap();
    let parts = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("parts");
    let mut catalog = CatalogOptions::new("bench");
    catalog.kinds = Vec::new();
    let job = pushplan::batch::fences::FenceJob::new(pushplan::fences::Belt::new(960.0));
    let mut g = c.benchmark_group("batch");
    g.sample_size(10);
    g.bench_function("parts/ (12 parts), fences only, belt 960", |b| {
        b.iter(|| {
            let out = tempfile::tempdir_in(dir.path()).unwrap();
            let opts = BatchOptions {
                catalog: catalog.clone(),
                out_dir: out.path().to_path_buf(),
                shard: Shard::ALL,
                write_report: true,
                fences: Some(job.clone()),
            };
            black_box(run_batch(std::slice::from_ref(&parts), &opts, &|_| {}).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, batch, evidence, fences);
criterion_main!(benches);
