//! Synthetic catalogs for tests, benchmarks and the `catalog` example: random star-shaped
//! parts ([`synthetic_part`]) and folders of them ([`write_synthetic_catalog`]).
//!
//! `benches/batch.rs` and `examples/catalog.rs` include this file by path.

use std::path::{Path, PathBuf};

/// A synthetic part for benchmarks, tests and demonstrations: a star-shaped polygon of
/// `vertices` vertices (at least 3) about the origin, at evenly spaced angles jittered by up
/// to 0.3 of their spacing, at random radii from 20 to 40 mm, drawn from `seed`. Always a
/// simple polygon (star-shaped about the origin, angles strictly increasing).
pub fn synthetic_part(name: &str, seed: u64, vertices: usize) -> pushplan::io::PartFile {
    use rand::{Rng, SeedableRng};
    let n = vertices.max(3);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let gap = std::f64::consts::TAU / n as f64;
    let vertices = (0..n)
        .map(|i| {
            let t = gap * (i as f64 + rng.random_range(-0.3..0.3));
            let r = rng.random_range(20.0..40.0);
            let round = |x: f64| (x * 1e6).round() / 1e6;
            (round(r * t.cos()), round(r * t.sin()))
        })
        .collect();
    pushplan::io::PartFile {
        name: name.to_string(),
        units: "mm".into(),
        vertices,
        center_of_mass: None,
    }
}

/// Writes `count` synthetic parts ([`synthetic_part`]) `part-00000.ron`, ... into `dir`
/// (created if missing), part `i` with seed `seed + i` and a vertex count from `vertices`
/// (drawn from the same stream). Returns the paths.
///
/// # Errors
///
/// The I/O error of creating the folder or writing a file.
pub fn write_synthetic_catalog(
    dir: &Path,
    count: usize,
    seed: u64,
    vertices: std::ops::RangeInclusive<usize>,
) -> std::io::Result<Vec<PathBuf>> {
    use rand::{Rng, SeedableRng};
    std::fs::create_dir_all(dir)?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let width = count.saturating_sub(1).to_string().len().max(5);
    (0..count)
        .map(|i| {
            let name = format!("part-{i:0width$}");
            let n = rng.random_range(vertices.clone());
            let f = synthetic_part(&name, seed.wrapping_add(i as u64), n);
            let path = dir.join(format!("{name}.ron"));
            pushplan::fsutil::write_atomically(&path, f.to_ron_string().as_bytes())?;
            Ok(path)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_synthetic_part_is_a_valid_part_file() {
        let f = super::synthetic_part("p0", 7, 12);
        assert_eq!(f.vertices.len(), 12);
        let text = f.to_ron_string();
        assert!(pushplan::io::parse_part(&text, "p0.ron").is_ok());
    }
}
