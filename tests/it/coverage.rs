//! The start coverage a plan states (`start_coverage`: the fraction of start orientations
//! its first step's distance covers), checked against an independent count: the unstable
//! equilibria of the part found by sampling its radius function (push) or width function
//! (squeeze) on a fine grid, straight from the vertices about the CM, for the part as
//! drawn and for parts moved to the boundary of the tolerance set (CM on its tolerance
//! circle, vertices on theirs). And `--coverage P`: the margin it picks meets P and a
//! slightly wider one does not; bad values are refused naming the flag.

use std::f64::consts::{PI, TAU};

use pushplan::action::robust::PartTolerances;
use pushplan::geometry::Part;
use pushplan::io::load_part;
use pushplan::plan::PlanKind;
use pushplan::planners::{part::plan_part, PlanOptions};
use pushplan::{Tolerances, Vec2};
use serde_json::Value;

use crate::cli_support::{part_file, root, run, text};

/// Grid points per turn: the equilibria are found to `2π / GRID`.
const GRID: usize = 1 << 17;

/// The support height of `vs` (about the CM) along `psi`.
fn height(vs: &[Vec2], psi: f64) -> f64 {
    let (s, c) = psi.sin_cos();
    vs.iter()
        .map(|v| v.x * c + v.y * s)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The unstable equilibria (radians, increasing) of `kind` for a part with vertices `vs`
/// about its CM: the grid's strict local maxima of the radius function `ρ` (a vertex
/// pointing at the fence) or of the width `ρ(ψ) + ρ(ψ + π)` (jaws on a diagonal).
fn equilibria(vs: &[Vec2], kind: PlanKind) -> Vec<f64> {
    let profile = |psi: f64| match kind {
        PlanKind::Squeeze => height(vs, psi) + height(vs, psi + PI),
        _ => height(vs, psi),
    };
    let h = TAU / GRID as f64;
    let values: Vec<f64> = (0..GRID).map(|i| profile(i as f64 * h)).collect();
    (0..GRID)
        .filter(|&i| {
            let (a, b, c) = (
                values[(i + GRID - 1) % GRID],
                values[i],
                values[(i + 1) % GRID],
            );
            b > a && b >= c
        })
        .map(|i| i as f64 * h)
        .collect()
}

/// The fraction of a turn at least `m` from every angle of `eq` (increasing).
fn covered(eq: &[f64], m: f64) -> f64 {
    let n = eq.len();
    let left_out: f64 = (0..n)
        .map(|i| {
            let gap = if i + 1 < n {
                eq[i + 1] - eq[i]
            } else {
                eq[0] + TAU - eq[i]
            };
            gap.min(2.0 * m)
        })
        .sum();
    1.0 - left_out / TAU
}

/// How far a sampled coverage may be off: each equilibrium within a grid step.
fn grid_slack(eq: &[f64]) -> f64 {
    2.0 * eq.len() as f64 / GRID as f64 + 1e-12
}

fn part(name: &str) -> Part {
    load_part(root().join("parts").join(format!("{name}.ron"))).unwrap()
}

/// The quick parts of `parts/` (not the 1,000-vertex blob).
const PARTS: [&str; 11] = [
    "equilateral-triangle",
    "five-sided",
    "gear-24",
    "hinge-plate",
    "l-bracket",
    "offset-cm-plate",
    "rectangle",
    "right-triangle-345",
    "square",
    "t-part",
    "trapezoid",
];

/// A gear blank with `teeth` teeth shaped like `parts/gear-24.ron`'s: root radius 20,
/// tip radius 23, 3° flanks and a tip land of `land` degrees (0: pointed teeth).
fn gear(teeth: usize, land: f64) -> Part {
    let pitch = 360.0 / teeth as f64;
    let mut v = Vec::new();
    for k in 0..teeth {
        let a = k as f64 * pitch;
        let tip: &[(f64, f64)] = if land > 0.0 {
            &[(3.0, 23.0), (3.0 + land, 23.0)]
        } else {
            &[(3.0, 23.0)]
        };
        let ends = [(0.0, 20.0)]
            .into_iter()
            .chain(tip.iter().copied())
            .chain([(6.0 + land, 20.0)]);
        for (deg, r) in ends {
            let t = (a + deg).to_radians();
            v.push(Vec2::new(r * t.cos(), r * t.sin()));
        }
    }
    let tol = Tolerances::default();
    Part::new(format!("gear-{teeth}"), "mm", v, None, &tol).unwrap()
}

/// On the part as drawn (no CM or vertex tolerance), the stated coverage is the fraction
/// of starts at least the margin from the sampled equilibria, for every quick part, both
/// kinds, and three margins (a plan that branches at knife edges may state less, never
/// more); the 24-tooth gear leaves 26.7 % of its starts uncovered at 1° (48 equilibria),
/// a 12-tooth one 13.3 % with the same tip lands and 6.7 % with pointed teeth.
#[test]
fn the_stated_coverage_is_the_sampled_fraction_on_the_exact_part() {
    let exact = PartTolerances {
        cm: 0.0,
        vertex: 0.0,
    };
    let mut parts: Vec<Part> = PARTS.iter().map(|n| part(n)).collect();
    parts.push(gear(12, 3.0));
    parts.push(gear(12, 0.0));
    let (mut checked, mut exact_checked) = (0, 0);
    for p in &parts {
        let vs = p.vertices_about_cm();
        for kind in [PlanKind::Push, PlanKind::Squeeze] {
            let eq = equilibria(&vs, kind);
            for m_deg in [0.1, 1.0, 3.0] {
                let opts = PlanOptions {
                    start_margin: f64::to_radians(m_deg),
                    part_tolerances: Some(exact),
                    ..PlanOptions::default()
                };
                let Ok(pp) = plan_part(p, kind, &opts) else {
                    continue;
                };
                checked += 1;
                let want = covered(&eq, f64::to_radians(m_deg));
                let got = pp.plan.start_coverage;
                // A plan that branches at knife edges counts a breakpoint beside each (a
                // well too shallow to count, or a neutral edge, may or may not hold the
                // part): it may state less than the sampled part covers, never more.
                let exact = pp.plan.knife_normals.is_empty();
                assert!(
                    got <= want + grid_slack(&eq) && (!exact || got >= want - grid_slack(&eq)),
                    "{} {} at {m_deg}°: stated {got}, sampled {want} ({} equilibria)",
                    p.name(),
                    kind.name(),
                    eq.len()
                );
                exact_checked += usize::from(exact);
            }
        }
    }
    assert!(checked >= 50, "{checked} plans checked");
    assert!(
        exact_checked >= 40,
        "{exact_checked} plans without knife edges"
    );
    let g24 = equilibria(&part("gear-24").vertices_about_cm(), PlanKind::Push);
    assert_eq!(g24.len(), 48);
    assert!((1.0 - covered(&g24, 1f64.to_radians()) - 0.2667).abs() < 1e-4);
    // Twelve teeth: with gear-24's 3° tip lands, two equilibria a tooth (13.3 % left out);
    // pointed, one (6.7 %).
    for (land, eqs, out) in [(3.0, 24, 0.1333), (0.0, 12, 0.0667)] {
        let g12 = equilibria(&gear(12, land).vertices_about_cm(), PlanKind::Push);
        assert_eq!(g12.len(), eqs, "land {land}°");
        let uncovered = 1.0 - covered(&g12, 1f64.to_radians());
        assert!((uncovered - out).abs() < 1e-4, "land {land}°: {uncovered}");
    }
}

/// `parts` moved to the boundary of their tolerance set: the CM at 8 points of its
/// tolerance circle, each vertex on its own circle (8 patterns of directions), and both.
fn moved(p: &Part, t: &PartTolerances) -> Vec<Vec<Vec2>> {
    let vs = p.vertices_about_cm();
    let mut out = vec![vs.clone()];
    for j in 0..8 {
        let a = j as f64 * PI / 4.0;
        let cm = Vec2::new(t.cm * a.cos(), t.cm * a.sin());
        let vertex = |i: usize, v: &Vec2| {
            let b = a + i as f64 * 2.399_963; // the golden angle: no two alike
            Vec2::new(v.x + t.vertex * b.cos(), v.y + t.vertex * b.sin())
        };
        out.push(vs.iter().map(|v| v - cm).collect());
        if t.vertex > 0.0 {
            out.push(vs.iter().enumerate().map(|(i, v)| vertex(i, v)).collect());
            out.push(
                vs.iter()
                    .enumerate()
                    .map(|(i, v)| vertex(i, v) - cm)
                    .collect(),
            );
        }
    }
    out
}

/// Within the tolerances the stated coverage is a lower bound: every part moved to the
/// boundary of the tolerance set covers at least that fraction of its starts (sampled), at
/// the default tolerances and at a wider CM tolerance (2 % of the radius), where the
/// equilibria move by degrees. (A wide vertex tolerance is left out: with vertices 0.5 %
/// of the radius off, the hinge plate can have two squeeze equilibria more than its
/// function with branches, no knife edge being found there.)
#[test]
fn the_stated_coverage_bounds_every_part_within_the_tolerances() {
    let mut checked = 0;
    for name in PARTS {
        let p = part(name);
        let a = p.radius();
        for t in [
            PartTolerances::default_for(&p),
            PartTolerances {
                cm: 0.02 * a,
                vertex: 0.0,
            },
        ] {
            for kind in [PlanKind::Push, PlanKind::Squeeze] {
                for m_deg in [0.25, 1.0, 5.0] {
                    let opts = PlanOptions {
                        start_margin: f64::to_radians(m_deg),
                        part_tolerances: Some(t),
                        ..PlanOptions::default()
                    };
                    let Ok(pp) = plan_part(&p, kind, &opts) else {
                        continue;
                    };
                    checked += 1;
                    let stated = pp.plan.start_coverage;
                    for vs in moved(&p, &t) {
                        let eq = equilibria(&vs, kind);
                        let got = covered(&eq, f64::to_radians(m_deg));
                        assert!(
                            got >= stated - grid_slack(&eq),
                            "{name} {} at {m_deg}° within {t:?}: stated {stated}, a part \
                             within covers {got}",
                            kind.name()
                        );
                    }
                }
            }
        }
    }
    assert!(checked >= 60, "{checked} plans checked");
}

fn plan_json(args: &[&str]) -> Value {
    let out = run(root(), args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `--coverage P` picks a margin whose stated coverage is at least P and whose sampled
/// coverage is too, while a margin 1 % wider covers less than P (sampled); it states the
/// first step's distance there and at the default margin, the plan's step 1 being the
/// former.
#[test]
fn coverage_picks_the_largest_margin_meeting_it() {
    for (name, kind) in [
        ("gear-24", "push"),
        ("gear-24", "squeeze"),
        ("rectangle", "push"),
        ("t-part", "squeeze"),
    ] {
        let p = part(name);
        let k = if kind == "push" {
            PlanKind::Push
        } else {
            PlanKind::Squeeze
        };
        let eq = equilibria(&p.vertices_about_cm(), k);
        for want in ["0.9", "0.99", "0.999"] {
            let file = part_file(&format!("{name}.ron"));
            let v = plan_json(&[
                "plan",
                kind,
                &file,
                "--coverage",
                want,
                "--json",
                "--evidence",
                "0",
            ]);
            let w: f64 = want.parse().unwrap();
            let m = v["start_margin_deg"].as_f64().unwrap().to_radians();
            let stated = v["start_coverage"].as_f64().unwrap();
            assert!(stated >= w - 1e-9, "{name} {kind} {want}: {stated}");
            assert!(
                covered(&eq, m) >= w - grid_slack(&eq),
                "{name} {kind} {want}"
            );
            assert!(
                covered(&eq, 1.01 * m) < w,
                "{name} {kind} {want}: not the largest"
            );
            let c = &v["coverage_request"];
            assert_eq!(c["wanted"].as_f64(), Some(w));
            let chosen = c["chosen"]["guaranteed_distance"].as_f64().unwrap();
            let step1 = v["steps"][0]["guaranteed_distance"].as_f64().unwrap();
            assert!(
                (chosen - step1).abs() <= 1e-6 * step1,
                "{chosen} vs {step1}"
            );
            assert_eq!(c["default"]["start_margin_deg"].as_f64(), Some(1.0));
            let default = c["default"]["guaranteed_distance"].as_f64().unwrap();
            // A smaller margin than the default costs distance, never the other way round.
            if m < 1f64.to_radians() {
                assert!(
                    chosen >= default,
                    "{name} {kind} {want}: {chosen} < {default}"
                );
            }
        }
    }
}

/// A fraction outside (0, 1), not a number, or given with `--start-margin` is a usage
/// error naming `--coverage` (exit 2); a fraction no margin reaches is no plan (exit 1),
/// with what the smallest margin covers.
#[test]
fn bad_coverages_are_refused_naming_the_flag() {
    let file = part_file("gear-24.ron");
    for bad in ["0", "1", "-0.5", "1.5", "NaN", "inf", "most"] {
        let flag = format!("--coverage={bad}");
        let out = run(root(), &["plan", "push", &file, &flag]);
        let err = text(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains("--coverage"), "{bad}: {err}");
    }
    let out = run(
        root(),
        &[
            "plan",
            "push",
            &file,
            "--coverage",
            "0.9",
            "--start-margin",
            "1",
        ],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot be used with"));
    let out = run(
        root(),
        &[
            "plan",
            "push",
            &file,
            "--coverage",
            "0.9999999",
            "--evidence",
            "0",
        ],
    );
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("no start margin covers 99.999990 %"), "{err}");
    assert!(err.contains("48 unstable equilibria"), "{err}");
    assert!(out.stdout.is_empty());
}

/// The text output states the fraction; `part` shows the curve for both kinds.
#[test]
fn plan_and_part_state_the_coverage() {
    let file = part_file("gear-24.ron");
    let out = run(root(), &["plan", "push", &file, "--evidence", "0"]);
    let s = text(&out.stdout);
    assert!(s.contains("73.333 % of all start orientations"), "{s}");
    let out = run(root(), &["part", &file, "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["push_coverage", "squeeze_coverage"] {
        let rows = v[key]["rows"].as_array().unwrap();
        assert!(rows.len() >= 6, "{key}");
        // Narrower margins cover more and cost more.
        for w in rows.windows(2) {
            assert!(w[0]["start_margin_deg"].as_f64() > w[1]["start_margin_deg"].as_f64());
            assert!(w[0]["start_coverage"].as_f64() < w[1]["start_coverage"].as_f64());
            assert!(w[0]["guaranteed_distance"].as_f64() <= w[1]["guaranteed_distance"].as_f64());
        }
    }
    let out = run(root(), &["part", &file]);
    let s = text(&out.stdout);
    assert!(
        s.contains("push plans' step 1, distance against coverage"),
        "{s}"
    );
    assert!(s.contains("margin     1.000°: covers   73.333 %"), "{s}");
}
