//! Issue 9, cases 1 and 2: parts whose plan would hinge on a knife edge (a stable edge too
//! shallow to count, a CM over a hull vertex, a finely tessellated round part) are never
//! planned as if the edge were not there: planned on both branches (`branches.rs`), or,
//! when no plan orients every branch or the part is nearly round, refused with the reason. The claims are checked by
//! an independent descent on the part's vertices (not the crate's push function).

use std::f64::consts::TAU;

use pushplan::action::robust::PartTolerances;
use pushplan::action::PlanKind;
use pushplan::geometry::Part;
use pushplan::planners::part::plan_part;
use pushplan::planners::PlanOptions;
use pushplan::{PlanError, Tolerances, Vec2};

use crate::cli_support::{part_file, root, run, text};

fn part(v: &[(f64, f64)], cm: Option<(f64, f64)>) -> Part {
    let v = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    let cm = cm.map(|(x, y)| Vec2::new(x, y));
    Part::new("p", "mm", v, cm, &Tolerances::default()).expect("valid part")
}

fn refusal(p: &Part, kind: PlanKind, opts: &PlanOptions) -> String {
    match plan_part(p, kind, opts) {
        Err(e @ PlanError::Unorientable { .. }) => e.to_string(),
        Ok(pp) => panic!("planned: {:?}", pp.plan),
        Err(e) => panic!("{e}"),
    }
}

/// The radius function `ρ(ψ) = max_v v·u(ψ)` of `p` about its CM, from the vertices.
fn rho(p: &Part, psi: f64) -> f64 {
    let (s, c) = psi.sin_cos();
    let cm = p.center_of_mass();
    p.vertices()
        .iter()
        .map(|v| (v.x - cm.x) * c + (v.y - cm.y) * s)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Whether `ρ` has a strict local minimum at `psi` (within `h`).
fn is_local_min(p: &Part, psi: f64, h: f64) -> bool {
    let r = rho(p, psi);
    rho(p, psi - h) > r && rho(p, psi + h) > r
}

const RECT: [(f64, f64); 4] = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];

#[test]
fn issue_9_a_cm_a_micron_inside_an_edge_end_is_refused_naming_the_edge() {
    // The CM 0.001 mm inside the end x = 60 of the bottom edge: that edge is stable (the
    // descent on the vertices finds a minimum at its normal, 270°), but only just.
    let p = part(&RECT, Some((59.999, 12.5)));
    assert!(is_local_min(&p, 1.5 * std::f64::consts::PI, 1e-7));
    let msg = refusal(&p, PlanKind::Push, &PlanOptions::default());
    assert!(msg.contains("normal 270.000°"), "{msg}");
    assert!(msg.contains("1.00e-3 mm inside"), "{msg}");
    // Even with an exact CM: a well of 2·10⁻⁸ mm is too shallow to count.
    let exact = PlanOptions {
        part_tolerances: Some(PartTolerances {
            cm: 0.0,
            vertex: 0.0,
        }),
        ..PlanOptions::default()
    };
    let msg = refusal(&p, PlanKind::Push, &exact);
    assert!(msg.contains("too shallow to count"), "{msg}");
}

#[test]
fn issue_9_a_cm_over_a_hull_vertex_is_a_neutral_equilibrium_planned_with_branches() {
    // parts/l-bracket.ron: the CM's foot on the hull edge with normal 0° falls exactly on
    // the edge's end vertex, so the part can reach that edge flush and translate without
    // turning, or go on. The plan says so and orients both branches (`branches.rs` checks
    // them by simulation).
    let out = run(root(), &["plan", "push", &part_file("l-bracket.ron")]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    assert!(
        stdout.contains("branches at knife edges (normals 0.000°)"),
        "{stdout}"
    );
    let out = run(root(), &["plan", "squeeze", &part_file("l-bracket.ron")]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

#[test]
fn issue_9_a_finely_tessellated_circle_is_refused_as_nearly_round() {
    for n in [3600usize, 5000] {
        let v: Vec<(f64, f64)> = (0..n)
            .map(|i| {
                let t = TAU * i as f64 / n as f64;
                (30.0 * t.cos(), 30.0 * t.sin())
            })
            .collect();
        let p = part(&v, None);
        for kind in PlanKind::ALL {
            let msg = refusal(&p, kind, &PlanOptions::default());
            assert!(msg.contains("nearly round"), "{n} {kind}: {msg}");
            assert!(msg.contains("deepest well is"), "{n} {kind}: {msg}");
        }
    }
}

#[test]
fn an_edge_whose_stability_the_cm_tolerance_cannot_flip_plans() {
    // The CM 1 mm inside the bottom edge's end: refused with a 1.5 mm CM tolerance, which
    // the message says would need to be below 1 mm; planned with 0.5 mm.
    let p = part(&RECT, Some((59.0, 12.5)));
    let with = |cm: f64| PlanOptions {
        part_tolerances: Some(PartTolerances { cm, vertex: 0.0 }),
        ..PlanOptions::default()
    };
    let msg = refusal(&p, PlanKind::Push, &with(1.5));
    assert!(msg.contains("below 1.0000 mm"), "{msg}");
    let pp = plan_part(&p, PlanKind::Push, &with(0.5)).expect("plan");
    assert!(pp.report.is_verified());
}

#[test]
fn the_part_command_lists_knife_edges() {
    let dir = tempfile::tempdir().unwrap();
    let n = 5000;
    let v: Vec<String> = (0..n)
        .map(|i| {
            let t = TAU * i as f64 / n as f64;
            format!("({:.9}, {:.9})", 30.0 * t.cos(), 30.0 * t.sin())
        })
        .collect();
    let f = dir.path().join("circle.ron");
    std::fs::write(
        &f,
        format!(
            "Part(name: \"circle\", units: \"mm\", vertices: [{}], center_of_mass: None)",
            v.join(", ")
        ),
    )
    .unwrap();
    let out = run(dir.path(), &["part", f.to_str().unwrap(), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["push_knife_edges"].as_array().unwrap().len(), n);
    assert_eq!(j["squeeze_knife_edges"].as_array().unwrap().len(), n);
    let out = run(root(), &["part", &part_file("rectangle.ron"), "--json"]);
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(j["push_knife_edges"].as_array().unwrap().is_empty());
}
