//! The integration tests: one binary (`cargo test --test it`), one module per concern, so
//! the crate links once. Run one module with `cargo test --test it <module>::`.
//!
//! Helpers: [`common`] (test-only push and squeeze functions by sampling, also used by
//! `benches/plan.rs`) and [`cli_support`] (runs the real `pushplan` binary).

use proptest::test_runner::{Config as ProptestConfig, FileFailurePersistence};

mod cli_support;
mod common;

mod align_sim;
mod architecture;
mod batch_cli;
mod batch_fences;
mod batch_hygiene;
mod branches;
mod cli_align;
mod cli_fences;
mod cli_grasp;
mod cli_hygiene;
mod cli_inputs;
mod cli_locus;
mod cli_part;
mod cli_plan;
mod coverage;
mod dxf_parts;
mod fences_designs;
mod fences_exit;
mod fences_optimal;
mod fences_sim;
mod fences_tail;
mod fences_tolerance;
mod final_orientations;
mod fuzz_bodies;
mod grasp_props;
mod grasp_sim;
mod grasp_tolerance;
mod knife_edges;
mod leaves;
mod locus_closed_forms;
mod locus_sampling;
mod part_input;
mod part_plans;
mod part_props;
mod parts_library;
mod perturbed;
mod plan_distances;
mod planners;
mod push_grasp_plans;
mod step_distance_tables;
mod strategies;
mod synthetic;
mod tolerance_set;
mod tolerances;
mod verify_fence_fields;
mod verify_fields;
mod verify_plan_leaves;

/// Proptest settings with `cases` cases whose failures are kept beside the test's source
/// file, in `tests/it/<module>.proptest-regressions`, and rerun first.
///
/// Proptest's default, `SourceParallel`, would look for them under
/// `tests/proptest-regressions/<module>.txt` now that the tests sit beside a `main.rs`;
/// `WithSource` keeps the committed files where they were (beside their test) and in use.
fn proptest_config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource(
            "proptest-regressions",
        ))),
        ..ProptestConfig::default()
    }
}
