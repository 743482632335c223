//! The bodies of the fuzz targets (`fuzz/`, cargo-fuzz), shared with the stable test that
//! runs them on mutated inputs (`tests/it/fuzz_bodies.rs`). Each takes arbitrary bytes and
//! must return without a panic, whatever they are; an error is the expected answer to most
//! inputs.
//!
//! Behind the `testing` feature: not part of the library's API. `fuzz/Cargo.toml` enables
//! it, and so does the crate's dev-dependency on itself for the integration tests.
//!
//! Run the targets for a bounded time with a nightly toolchain and cargo-fuzz:
//!
//! ```text
//! cd fuzz && cargo +nightly fuzz run ron_part -- -max_total_time=60
//! cd fuzz && cargo +nightly fuzz run dxf_part -- -max_total_time=60
//! cd fuzz && cargo +nightly fuzz run verify_strategy -- -max_total_time=60
//! ```

use std::path::Path;

use crate::tol::Tolerances;

/// A RON part file's text ([`crate::io::parse_part`]); the bytes need not be UTF-8.
pub fn ron_part(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(part) = crate::io::parse_part(text, "fuzz.ron") {
            let _ = part.geometry_hash();
        }
    }
}

/// A DXF file's bytes ([`crate::io::dxf::parse_dxf`]).
pub fn dxf_part(data: &[u8]) {
    let tol = Tolerances::default();
    let opts = crate::io::dxf::DxfOptions::default();
    let _ = crate::io::dxf::parse_dxf(data, Path::new("fuzz.dxf"), &opts, &tol);
}

/// A strategy file's text, verified against a fixed part (a 40 × 20 rectangle) as
/// `pushplan verify` does: parsed, converted to a plan, replayed and recomputed, and its
/// evidence recomputed when it asks for at most 4 runs.
pub fn verify_strategy(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = ron::from_str::<crate::plan::StrategyFile>(text) else {
        return;
    };
    let tol = Tolerances::default();
    let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
    let part = crate::geometry::polygon::Part::new(
        file.part.clone(),
        "mm",
        v.iter()
            .map(|&(x, y)| crate::math::Vec2::new(x, y))
            .collect(),
        None,
        &tol,
    );
    let Ok(part) = part else { return };
    let mut file = file;
    // Verify against this part whatever hash the file states.
    file.geometry_hash = part.geometry_hash();
    let _ = crate::verify::verify_strategy(&file, &part, &tol);
    if let (Some(ev), Ok(plan)) = (&file.evidence, file.to_plan()) {
        if ev.runs <= 4 {
            let _ = crate::evidence::check(ev, &part, &plan, &tol);
        }
    }
}
