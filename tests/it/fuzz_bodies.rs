//! The fuzz targets' bodies ([`pushplan::fuzzing`]) on stable: every example part, hostile
//! file, DXF drawing and strategy file of the repository, and a fixed number of mutations
//! of each (bytes flipped, inserted, deleted, duplicated; truncations), drawn from a fixed
//! seed so that a failure reproduces. A body must never panic. Findings of the cargo-fuzz
//! runs go in as regression tests below.

use std::path::{Path, PathBuf};

use rand::{Rng, SeedableRng};

use crate::cli_support::root;

fn files(dir: &Path, ext: &str, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            files(&p, ext, out);
        } else if p.extension().is_some_and(|x| x == ext) {
            out.push(p);
        }
    }
}

fn mutate(seed: &[u8], rng: &mut rand_chacha::ChaCha8Rng) -> Vec<u8> {
    let mut v = seed.to_vec();
    for _ in 0..rng.random_range(1..=4) {
        let n = v.len().max(1);
        let i = rng.random_range(0..n);
        match rng.random_range(0..6) {
            0 if !v.is_empty() => {
                let j = i.min(v.len() - 1);
                v[j] ^= 1 << rng.random_range(0..8);
            }
            1 => v.insert(i.min(v.len()), rng.random()),
            2 if !v.is_empty() => {
                v.remove(i.min(v.len() - 1));
            }
            3 => v.truncate(i),
            4 if !v.is_empty() => {
                // Replace a digit run's digit by another (numbers that change meaning).
                let j = i.min(v.len() - 1);
                if v[j].is_ascii_digit() {
                    v[j] = b"0123456789-.eE"[rng.random_range(0..14)];
                }
            }
            _ => {
                let j = i.min(v.len());
                let k = rng.random_range(j..=v.len().min(j + 16));
                let piece = v[j..k].to_vec();
                v.splice(j..j, piece);
            }
        }
    }
    v
}

fn run(body: fn(&[u8]), seeds: &[PathBuf], mutations: usize) -> usize {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let mut n = 0;
    for s in seeds {
        let bytes = std::fs::read(s).unwrap();
        body(&bytes);
        n += 1;
        for _ in 0..mutations {
            body(&mutate(&bytes, &mut rng));
            n += 1;
        }
    }
    n
}

#[test]
fn the_ron_part_body_takes_any_bytes() {
    let mut seeds = Vec::new();
    files(&root().join("parts"), "ron", &mut seeds);
    files(&root().join("tests/parts"), "ron", &mut seeds);
    assert!(seeds.len() > 20);
    let n = run(pushplan::fuzzing::ron_part, &seeds, 60);
    assert!(n > 1000);
}

#[test]
fn the_dxf_part_body_takes_any_bytes() {
    let mut seeds = Vec::new();
    files(&root().join("tests/parts"), "dxf", &mut seeds);
    assert!(seeds.len() >= 10);
    let n = run(pushplan::fuzzing::dxf_part, &seeds, 150);
    assert!(n > 1000);
}

#[test]
fn the_verify_strategy_body_takes_any_bytes() {
    let mut seeds = Vec::new();
    files(&root().join("strategies"), "ron", &mut seeds);
    assert!(seeds.len() > 10);
    let n = run(pushplan::fuzzing::verify_strategy, &seeds, 40);
    assert!(n > 500);
}

#[test]
fn a_strategy_file_asking_for_endless_evidence_is_refused() {
    // A file may state any number of runs; verify refuses more than it will recompute.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(root().join("strategies/rectangle.push.ron")).unwrap();
    let text = text.replacen("runs: 16", "runs: 1000000000000", 1);
    assert!(text.contains("runs: 1000000000000"));
    let plan = dir.path().join("rectangle.push.ron");
    std::fs::write(&plan, text).unwrap();
    let part = root().join("parts/rectangle.ron");
    let o = crate::cli_support::run(
        dir.path(),
        &[
            "verify",
            "rectangle.push.ron",
            "--part",
            &part.display().to_string(),
        ],
    );
    assert_eq!(
        o.status.code(),
        Some(1),
        "refused: a verdict on what the file states"
    );
    assert!(crate::cli_support::text(&o.stderr).contains("evidence.runs"));
}
