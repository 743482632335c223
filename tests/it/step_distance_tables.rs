//! The planners' precomputed step distances against the direct computations, on every part
//! of the library and on random star-shaped parts, at random starts and right next to every
//! edge normal and every hull vertex direction:
//!
//! - the contact walks of `AdvanceTable` against the walk itself (`align::exact_advance`),
//!   for three fence angles: the same bound, the same end, the same starts refused;
//! - the widths of `SqueezeStepDistances` against the pass over the hull
//!   (`action::distance::width`): equal bit for bit.

use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::Path;

use proptest::prelude::*;
use pushplan::action::distance::{width, SqueezeStepDistances};
use pushplan::geometry::Part;
use pushplan::io::load_part;
use pushplan::mechanics::align::{exact_advance, AdvanceTable};
use pushplan::{Tolerances, Vec2};
use rand::{Rng, SeedableRng};

/// Starts worth checking: random ones, and a ladder of offsets (in angle tolerances) on
/// both sides of every edge normal and hull vertex direction.
fn starts(p: &Part, tol: &Tolerances, seed: u64) -> Vec<f64> {
    let h = p.hull();
    let m = h.len();
    let mut special = Vec::new();
    for i in 0..m {
        let d = h[(i + 1) % m] - h[i];
        special.push(d.y.atan2(d.x) - FRAC_PI_2);
        special.push(h[i].y.atan2(h[i].x));
    }
    let mut out = Vec::new();
    for s in special {
        for k in [0.0, 0.5, 1.0, 1.5, 7.5, 8.5, 20.0, 1e3, 1e5] {
            out.push(s + k * tol.angle);
            out.push(s - k * tol.angle);
        }
    }
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    out.extend((0..2000).map(|_| rng.random_range(-TAU..2.0 * TAU)));
    out
}

/// The angle from `psi` to the nearest hull vertex direction.
fn gap_to_vertex_direction(p: &Part, psi: f64) -> f64 {
    p.hull()
        .iter()
        .map(|v| pushplan::angle::diff(psi, v.y.atan2(v.x)).abs())
        .fold(f64::INFINITY, f64::min)
}

fn widths_agree(p: &Part, seed: u64) -> Result<(), String> {
    let tol = Tolerances::default();
    let d = SqueezeStepDistances::new(p);
    for psi in starts(p, &tol, seed) {
        let (fast, slow) = (d.width(psi), width(p, psi));
        if fast.to_bits() != slow.to_bits() {
            return Err(format!("{}: ψ {psi}: width {fast} vs {slow}", p.name()));
        }
    }
    Ok(())
}

fn agree(p: &Part, seed: u64) -> Result<usize, String> {
    let tol = Tolerances::default();
    let r_min = p
        .hull()
        .iter()
        .map(|v| v.norm())
        .fold(f64::INFINITY, f64::min);
    let mut checked = 0;
    for alpha in [FRAC_PI_2, 1.2, 2.0] {
        let t = AdvanceTable::new(p, alpha, &tol).map_err(|e| e.to_string())?;
        for psi in starts(p, &tol, seed) {
            match (t.exact_advance(psi), exact_advance(p, psi, alpha, &tol)) {
                (Ok((x, e)), Ok((y, f))) => {
                    // Round-off: both are sums of a few closed-form pieces of size ≤ a·|ln|,
                    // plus the conditioning near a vertex direction, where the bound's
                    // (a²/R) ln t term turns an error of a few ulps in t = ψ − γ (both
                    // compute t from ψ and γ, with different roundings) into (a²/R)·δt/t.
                    let scale = p.radius() * (1.0 + y.abs() / p.radius());
                    let near = gap_to_vertex_direction(p, psi);
                    let conditioning = 1e-14 * p.radius().powi(2) / r_min / near / alpha.sin();
                    if (x - y).abs() > 1e-12 * scale + conditioning || (e - f).abs() > 1e-12 {
                        return Err(format!(
                            "{}: α {alpha}, ψ {psi}: table ({x}, {e}), walk ({y}, {f})",
                            p.name()
                        ));
                    }
                    checked += 1;
                }
                (Err(_), Err(_)) => {}
                (x, y) => {
                    return Err(format!(
                        "{}: α {alpha}, ψ {psi}: table {x:?}, walk {y:?}",
                        p.name()
                    ))
                }
            }
        }
    }
    Ok(checked)
}

#[test]
fn table_agrees_with_the_walk_on_every_library_part() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("parts");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    assert!(files.len() >= 10, "{files:?}");
    for f in files {
        let p = load_part(&f).unwrap();
        let n = agree(&p, 7).unwrap_or_else(|e| panic!("{e}"));
        widths_agree(&p, 7).unwrap_or_else(|e| panic!("{e}"));
        assert!(n > 3 * 2000, "{}: only {n} starts with a bound", p.name());
    }
}

fn star() -> impl Strategy<Value = Vec<Vec2>> {
    (4usize..=14).prop_flat_map(|n| {
        (
            prop::collection::vec(0.3f64..1.0, n),
            prop::collection::vec(0.3f64..1.0, n),
        )
            .prop_map(|(g, r)| {
                let total: f64 = g.iter().sum();
                let mut t = 0.0;
                g.iter()
                    .zip(&r)
                    .map(|(w, r)| {
                        t += w / total * TAU;
                        Vec2::new(r * t.cos(), r * t.sin())
                    })
                    .collect()
            })
    })
}

proptest! {
    #![proptest_config(crate::proptest_config(64))]

    #[test]
    fn table_agrees_with_the_walk_on_random_parts(v in star(), seed in 0u64..1000) {
        let Ok(p) = Part::new("random", "mm", v, None, &Tolerances::default()) else {
            return Ok(());
        };
        agree(&p, seed).map_err(TestCaseError::fail)?;
        widths_agree(&p, seed).map_err(TestCaseError::fail)?;
    }
}
