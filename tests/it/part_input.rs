//! Part input: validation at any scale, robust self-intersection on large outlines, and
//! part-file errors that name the file and the field (library and CLI). The small bad
//! files are in `tests/parts/`; the large outlines are generated here.

use std::time::Instant;

use pushplan::geometry::{validate::validate, GeometryError};
use pushplan::{Tolerances, Vec2};

/// A circle of radius 50 with `n` vertices in order, each radius jittered by up to
/// `jitter` (relative), deterministic.
fn jittered_circle(n: usize, jitter: f64) -> Vec<Vec2> {
    let mut state: u64 = 0x9e37_79b9_7f4a_7c15;
    (0..n)
        .map(|i| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let u = (state >> 11) as f64 / (1u64 << 53) as f64; // [0, 1)
            let r = 50.0 * (1.0 + jitter * (2.0 * u - 1.0));
            let t = std::f64::consts::TAU * i as f64 / n as f64;
            Vec2::new(r * t.cos(), r * t.sin())
        })
        .collect()
}

fn intersections(problems: &[GeometryError]) -> Vec<(usize, usize)> {
    problems
        .iter()
        .filter_map(|p| match *p {
            GeometryError::SelfIntersection { edge_a, edge_b } => Some((edge_a, edge_b)),
            _ => None,
        })
        .collect()
}

#[test]
fn jittered_30000_vertex_circle_is_simple() {
    let v = jittered_circle(30_000, 1e-6);
    let problems = validate(&v, None, &Tolerances::default());
    assert!(
        problems.is_empty(),
        "{:?}",
        &problems[..problems.len().min(5)]
    );
}

#[test]
fn jittered_circle_with_two_vertices_swapped_self_intersects() {
    // Swapping vertices 100 and 15100, on opposite sides, turns edges 99, 100, 15099 and
    // 15100 into chords through the middle that cross each other.
    let mut v = jittered_circle(30_000, 1e-6);
    v.swap(100, 15_100);
    let found = intersections(&validate(&v, None, &Tolerances::default()));
    let chords = [99, 100, 15_099, 15_100];
    assert!(found.contains(&(99, 15_100)), "{found:?}");
    assert!(
        found
            .iter()
            .all(|(a, b)| chords.contains(a) && chords.contains(b)),
        "{found:?}"
    );
}

#[test]
fn bow_tie_self_intersects() {
    let v: Vec<Vec2> = [(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)]
        .iter()
        .map(|&(x, y)| Vec2::new(x, y))
        .collect();
    let found = intersections(&validate(&v, None, &Tolerances::default()));
    assert_eq!(found, vec![(0, 2)]);
}

#[test]
fn validation_of_100000_vertices_completes() {
    let v = jittered_circle(100_000, 1e-6);
    let start = Instant::now();
    let problems = validate(&v, None, &Tolerances::default());
    eprintln!("validated 100000 vertices in {:?}", start.elapsed());
    assert!(
        problems.is_empty(),
        "{:?}",
        &problems[..problems.len().min(5)]
    );
}

/// `tests/parts/<name>`.
fn fixture(name: &str) -> std::path::PathBuf {
    crate::cli_support::root().join("tests/parts").join(name)
}

/// The error of loading a fixture, which must fail, and the same through
/// `pushplan part`: exit code 2, the message on stderr, no panic.
fn error_of(name: &str) -> String {
    let path = fixture(name);
    let e = pushplan::io::load_part(&path)
        .expect_err("a bad fixture")
        .to_string();
    let out = crate::cli_support::run(
        crate::cli_support::root(),
        &["part", path.to_str().expect("a UTF-8 path")],
    );
    let stderr = crate::cli_support::text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains(&e), "{stderr}\nlacks\n{e}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    e
}

#[test]
fn bad_part_files_name_the_file_and_the_field() {
    let cases: [(&str, &[&str]); 8] = [
        (
            "vertex-not-a-pair.ron",
            &["vertex-not-a-pair.ron:4:40: vertices[3]: expected a (x, y) pair of numbers"],
        ),
        (
            "cm-without-some.ron",
            &["cm-without-some.ron:1:95: center_of_mass: expected None or Some((x, y))"],
        ),
        (
            "name-not-a-string.ron",
            &["name-not-a-string.ron:1:12: name: expected a string"],
        ),
        (
            "no-fields.ron",
            &["no-fields.ron: missing fields: name, units, vertices"],
        ),
        ("bare-tuple.ron", &["bare-tuple.ron:1:1", "expected `Part(...)`"]),
        (
            "non-finite-and-unknown.ron",
            &[
                "(3 problems)",
                "vertices[2].x: not finite (NaN)",
                "vertices[3].y: not finite (inf)",
                "colour: unknown field",
            ],
        ),
        ("not-utf8.ron", &["not-utf8.ron:1:15: not UTF-8 text (byte 0xff)"]),
        (
            "square-1e300.ron",
            &["square-1e300.ron:1:45: vertices: coordinates span 1.4142135623730952e300 mm: outside"],
        ),
    ];
    for (name, wants) in cases {
        let e = error_of(name);
        for want in wants {
            assert!(e.contains(want), "{name}: {e}\nlacks {want}");
        }
    }
    let tiny = error_of("square-1e-300.ron");
    assert!(
        tiny.contains("vertices: coordinates span 1.414213562373095e-300 mm"),
        "{tiny}"
    );
    assert!(
        !tiny.contains("coincide") && !tiny.contains("area"),
        "{tiny}"
    );
}

#[test]
fn a_byte_order_mark_is_accepted() {
    let part = pushplan::io::load_part(fixture("bom.ron")).expect("a valid part");
    assert_eq!(part.area(), 1.0);
}
