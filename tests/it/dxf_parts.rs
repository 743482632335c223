//! Parts from DXF files: files written by the tests with the `dxf` crate, and hand-made ones
//! in the R12 and 2018 formats (`tests/parts/dxf/`). Expected values come from the
//! geometry (areas, centroids of rectangles, semicircles and disks), not from the loader.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use dxf::entities::{Arc, Circle, Entity, EntityType, Line, LwPolyline};
use dxf::enums::Units;
use dxf::LwPolylineVertex;
use dxf::{Drawing, Point};
use pushplan::io::dxf::{load_dxf_with, DxfOptions};
use pushplan::io::load_part;
use pushplan::Tolerances;

use crate::cli_support::{root, run, text};

fn save(dir: &Path, name: &str, entities: Vec<EntityType>, units: Units) -> PathBuf {
    let mut d = Drawing::new();
    // LWPOLYLINE and $INSUNITS need R14 and R2000; the crate's default is R12.
    d.header.version = dxf::enums::AcadVersion::R2018;
    d.header.default_drawing_units = units;
    for e in entities {
        d.add_entity(Entity::new(e));
    }
    let path = dir.join(name);
    d.save_file(&path).expect("save the drawing");
    path
}

fn lw(points: &[(f64, f64, f64)], closed: bool) -> EntityType {
    let mut p = LwPolyline::default();
    p.set_is_closed(closed);
    for &(x, y, bulge) in points {
        p.vertices.push(LwPolylineVertex {
            x,
            y,
            bulge,
            ..Default::default()
        });
    }
    EntityType::LwPolyline(p)
}

fn line(a: (f64, f64), b: (f64, f64)) -> EntityType {
    EntityType::Line(Line::new(
        Point::new(a.0, a.1, 0.0),
        Point::new(b.0, b.1, 0.0),
    ))
}

fn message(path: &Path) -> String {
    load_part(path).unwrap_err().to_string()
}

#[test]
fn a_closed_lwpolyline_is_the_part_with_units_from_insunits() {
    let dir = tempfile::tempdir().unwrap();
    let sq = [
        (0.0, 0.0, 0.0),
        (40.0, 0.0, 0.0),
        (40.0, 20.0, 0.0),
        (0.0, 20.0, 0.0),
    ];
    let p = save(dir.path(), "plate.dxf", vec![lw(&sq, true)], Units::Inches);
    let part = load_part(&p).unwrap();
    assert_eq!((part.name(), part.units()), ("plate", "in"));
    assert!((part.area() - 800.0).abs() < 1e-9);
    assert!((part.center_of_mass() - pushplan::Vec2::new(20.0, 10.0)).norm() < 1e-9);
    // The same outline with its closing vertex repeated, open flag: still one loop.
    let mut again = sq.to_vec();
    again.push((0.0, 0.0, 0.0));
    let p = save(
        dir.path(),
        "plate2.dxf",
        vec![lw(&again, false)],
        Units::Millimeters,
    );
    let part = load_part(&p).unwrap();
    assert_eq!((part.vertices().len(), part.units()), (4, "mm"));
}

#[test]
fn bulges_and_arcs_are_flattened_within_the_chord_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    // A 30 × 10 slot with a semicircular right end (bulge 1: a half turn, counter-clockwise).
    let pts = [
        (0.0, 0.0, 0.0),
        (30.0, 0.0, 1.0),
        (30.0, 10.0, 0.0),
        (0.0, 10.0, 0.0),
    ];
    let p = save(
        dir.path(),
        "slot.dxf",
        vec![lw(&pts, true)],
        Units::Millimeters,
    );
    let tol = Tolerances::default();
    for chord in [0.1, 0.01, 0.001] {
        let opts = DxfOptions {
            chord_tol: chord,
            ..DxfOptions::default()
        };
        let part = load_dxf_with(&p, &opts, &tol).unwrap();
        let exact = 300.0 + PI * 25.0 / 2.0;
        // Every chord cuts off at most chord × its length: the area error is below
        // chord × the half circumference, and positive (chords lie inside the arc).
        let err = exact - part.area();
        assert!(
            err > 0.0 && err <= chord * PI * 5.0,
            "chord {chord}: error {err}"
        );
        // Every flattened vertex lies on the arc; every chord midpoint within `chord`.
        let c = pushplan::Vec2::new(30.0, 5.0);
        let v = part.vertices();
        for i in 0..v.len() {
            let (a, b) = (v[i], v[(i + 1) % v.len()]);
            if a.x > 30.0 + 1e-9 || b.x > 30.0 + 1e-9 {
                assert!(((a - c).norm() - 5.0).abs() < 1e-9);
                let sag = 5.0 - (0.5 * (a + b) - c).norm();
                assert!(sag <= chord + 1e-12, "sagitta {sag} > {chord}");
            }
        }
    }
    // The same slot as LINEs and an ARC, in shuffled order and directions.
    let mut arc = Arc::new(Point::new(30.0, 5.0, 0.0), 5.0, -90.0, 90.0);
    arc.thickness = 0.0;
    let ents = vec![
        line((0.0, 10.0), (30.0, 10.0)),
        EntityType::Arc(arc),
        line((0.0, 0.0), (0.0, 10.0)),
        line((30.0, 0.0), (0.0, 0.0)),
    ];
    let q = save(dir.path(), "slot2.dxf", ents, Units::Millimeters);
    let a = load_part(&p).unwrap();
    let b = load_part(&q).unwrap();
    assert!((a.area() - b.area()).abs() < 1e-6 * a.area());
    assert_eq!(a.hull().len(), b.hull().len());
}

#[test]
fn holes_move_the_center_of_mass_but_not_the_hull() {
    let dir = tempfile::tempdir().unwrap();
    let sq = [
        (0.0, 0.0, 0.0),
        (40.0, 0.0, 0.0),
        (40.0, 20.0, 0.0),
        (0.0, 20.0, 0.0),
    ];
    let hole = Circle::new(Point::new(30.0, 10.0, 0.0), 5.0);
    let p = save(
        dir.path(),
        "holed.dxf",
        vec![lw(&sq, true), EntityType::Circle(hole)],
        Units::Millimeters,
    );
    let tol = Tolerances::default();
    let opts = DxfOptions {
        chord_tol: 1e-4,
        ..DxfOptions::default()
    };
    let part = load_dxf_with(&p, &opts, &tol).unwrap();
    // Plate 800 at x = 20, hole π·25 at x = 30: x = (800·20 − 25π·30) / (800 − 25π).
    let ah = 25.0 * PI;
    let x = (800.0 * 20.0 - ah * 30.0) / (800.0 - ah);
    let cm = part.center_of_mass();
    assert!(
        (cm.x - x).abs() < 1e-3 && (cm.y - 10.0).abs() < 1e-9,
        "{cm:?} vs {x}"
    );
    assert!(part.center_of_mass_given());
    assert_eq!(part.hull().len(), 4);
    // Plans still come out, verified, for the shifted CM.
    let pp = pushplan::planners::part::plan_part(
        &part,
        pushplan::plan::PlanKind::Push,
        &pushplan::planners::PlanOptions::default(),
    )
    .unwrap();
    assert!(pp.report.is_verified());
}

#[test]
fn bad_drawings_get_an_error_naming_the_entity() {
    let dir = tempfile::tempdir().unwrap();
    // Open: three sides of a square.
    let ents = vec![
        line((0.0, 0.0), (10.0, 0.0)),
        line((10.0, 0.0), (10.0, 10.0)),
        line((10.0, 10.0), (0.0, 10.0)),
    ];
    let p = save(dir.path(), "open.dxf", ents, Units::Millimeters);
    let m = message(&p);
    assert!(
        m.contains("open.dxf") && m.contains("open contour") && m.contains("(LINE)"),
        "{m}"
    );
    // A bow tie: the outline crosses itself.
    let bow = [
        (0.0, 0.0, 0.0),
        (10.0, 10.0, 0.0),
        (10.0, 0.0, 0.0),
        (0.0, 10.0, 0.0),
    ];
    let p = save(
        dir.path(),
        "bow.dxf",
        vec![lw(&bow, true)],
        Units::Millimeters,
    );
    let m = message(&p);
    assert!(m.contains("crosses itself") && m.contains("entity "), "{m}");
    // Two loops that cross.
    let a = [
        (0.0, 0.0, 0.0),
        (10.0, 0.0, 0.0),
        (10.0, 10.0, 0.0),
        (0.0, 10.0, 0.0),
    ];
    let b = [
        (5.0, 5.0, 0.0),
        (15.0, 5.0, 0.0),
        (15.0, 8.0, 0.0),
        (5.0, 8.0, 0.0),
    ];
    let p = save(
        dir.path(),
        "cross.dxf",
        vec![lw(&a, true), lw(&b, true)],
        Units::Millimeters,
    );
    assert!(message(&p).contains("two loops cross"));
    // A second part beside the first.
    let c = [
        (20.0, 0.0, 0.0),
        (25.0, 0.0, 0.0),
        (25.0, 5.0, 0.0),
        (20.0, 5.0, 0.0),
    ];
    let p = save(
        dir.path(),
        "two.dxf",
        vec![lw(&a, true), lw(&c, true)],
        Units::Millimeters,
    );
    assert!(message(&p).contains("outside the part's outline"));
    // No outline at all.
    let p = save(dir.path(), "empty.dxf", vec![], Units::Millimeters);
    let m = message(&p);
    assert!(
        m.contains("empty.dxf") && m.contains("no closed loop"),
        "{m}"
    );
    // A branch: a fourth line from a corner.
    let ents = vec![
        line((0.0, 0.0), (10.0, 0.0)),
        line((10.0, 0.0), (10.0, 10.0)),
        line((10.0, 10.0), (0.0, 10.0)),
        line((0.0, 10.0), (0.0, 0.0)),
        line((0.0, 0.0), (-5.0, -5.0)),
    ];
    let p = save(dir.path(), "branch.dxf", ents, Units::Millimeters);
    let m = message(&p);
    assert!(m.contains("branches") || m.contains("open contour"), "{m}");
    // A closed polyline of one repeated point (a fuzzing finding: it used to panic).
    let dot = [(3.0, 3.0, 0.0), (3.0, 3.0, 0.0)];
    let p = save(
        dir.path(),
        "dot.dxf",
        vec![lw(&a, true), lw(&dot, true)],
        Units::Millimeters,
    );
    let m = message(&p);
    assert!(m.contains("a closed loop of 1 distinct point"), "{m}");
    // Not a DXF file at all.
    let p = dir.path().join("junk.dxf");
    std::fs::write(&p, b"\x00\xff not a drawing").unwrap();
    let m = message(&p);
    assert!(m.contains("junk.dxf") && m.contains("malformed DXF"), "{m}");
}

#[test]
fn hand_made_r12_and_2018_files_load() {
    let dir = root().join("tests/parts/dxf");
    let r12 = load_part(dir.join("l-plate-r12.dxf")).unwrap();
    // An L of 50 × 20 and 20 × 15 (written POLYLINE/VERTEX/SEQEND, no $INSUNITS).
    assert_eq!((r12.units(), r12.vertices().len()), ("unitless", 6));
    assert!((r12.area() - (50.0 * 20.0 + 20.0 * 15.0)).abs() < 1e-9);
    let slot = load_part(dir.join("slot-2018.dxf")).unwrap();
    assert_eq!(slot.units(), "mm");
    // 30 × 10 with a semicircular end (bulge 1) and a hole of radius 2 at (8, 5).
    let exact = 300.0 + PI * 25.0 / 2.0;
    assert!(slot.area() < exact && slot.area() > exact - 0.01 * PI * 5.0);
    let outer_x = (300.0 * 15.0 + PI * 12.5 * (30.0 + 20.0 / (3.0 * PI))) / exact;
    let hole = 4.0 * PI;
    let x = (exact * outer_x - hole * 8.0) / (exact - hole);
    assert!(
        (slot.center_of_mass().x - x).abs() < 0.02,
        "{:?}",
        slot.center_of_mass()
    );
    let m = message(&dir.join("open-square.dxf"));
    assert!(m.contains("entity 42 (LINE)"), "{m}");
}

#[test]
fn the_commands_take_dxf_parts() {
    let dir = tempfile::tempdir().unwrap();
    let src = root().join("tests/parts/dxf/slot-2018.dxf");
    let part = dir.path().join("slot-2018.dxf");
    std::fs::copy(&src, &part).unwrap();
    let o = run(dir.path(), &["part", "slot-2018.dxf"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("mm"));
    let o = run(
        dir.path(),
        &["plan", "squeeze", "slot-2018.dxf", "-o", "s.ron"],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = run(dir.path(), &["verify", "s.ron", "--part", "slot-2018.dxf"]);
    assert!(o.status.success(), "{}", text(&o.stdout));
}

/// `--chord-tol` reaches every command that reads a part: a coarser tolerance cuts the
/// slot's arc into fewer chords, and `verify` reads the part as the plan did (another
/// tolerance is another part, refused by its geometry hash).
#[test]
fn every_command_takes_the_chord_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let src = root().join("tests/parts/dxf/slot-2018.dxf");
    std::fs::copy(&src, dir.path().join("slot-2018.dxf")).unwrap();
    let vertices = |chord: &str| -> u64 {
        let o = run(
            dir.path(),
            &["part", "slot-2018.dxf", "--json", "--chord-tol", chord],
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        j["vertex_count"].as_u64().unwrap()
    };
    let (fine, coarse) = (vertices("0.001"), vertices("0.5"));
    assert!(fine > coarse, "{fine} vs {coarse}");
    let plan = [
        "plan",
        "squeeze",
        "slot-2018.dxf",
        "-o",
        "s.ron",
        "--chord-tol",
        "0.5",
    ];
    let o = run(dir.path(), &plan);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let verify = |chord: &str| {
        run(
            dir.path(),
            &[
                "verify",
                "s.ron",
                "--part",
                "slot-2018.dxf",
                "--chord-tol",
                chord,
            ],
        )
    };
    assert_eq!(verify("0.5").status.code(), Some(0));
    let o = verify("0.001");
    assert_ne!(o.status.code(), Some(0));
    assert!(text(&o.stderr).contains("hash"), "{}", text(&o.stderr));
    for cmd in [
        vec![
            "grasp",
            "slot-2018.dxf",
            "--opening",
            "40",
            "--closure",
            "1",
            "--chord-tol",
            "0.5",
        ],
        vec![
            "align",
            "slot-2018.dxf",
            "--orientation",
            "10",
            "--chord-tol",
            "0.5",
        ],
    ] {
        let o = run(dir.path(), &cmd);
        assert_ne!(o.status.code(), Some(2), "{cmd:?}: {}", text(&o.stderr));
    }
    let o = run(dir.path(), &["part", "slot-2018.dxf", "--chord-tol", "-1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("--chord-tol"),
        "{}",
        text(&o.stderr)
    );
}

/// `save`, then `edit` of the written text (the `dxf` crate writes doubles with 12
/// decimals, so a bulge of `1e-300` or NaN has to be written over a placeholder).
fn save_edited(
    dir: &Path,
    name: &str,
    ents: Vec<EntityType>,
    edit: &dyn Fn(&str) -> String,
) -> PathBuf {
    let p = save(dir, name, ents, Units::Millimeters);
    let written = std::fs::read_to_string(&p).unwrap();
    let edited = edit(&written);
    assert_ne!(edited, written, "the edit changed nothing");
    std::fs::write(&p, edited).unwrap();
    p
}

/// A 10 × 10 square whose right edge has bulge `0.25`, for `save_edited` to replace.
fn square_with_placeholder_bulge() -> Vec<EntityType> {
    let sq = [
        (0.0, 0.0, 0.0),
        (10.0, 0.0, 0.25),
        (10.0, 10.0, 0.0),
        (0.0, 10.0, 0.0),
    ];
    vec![lw(&sq, true)]
}

#[test]
fn a_non_finite_bulge_is_refused_naming_the_entity() {
    let dir = tempfile::tempdir().unwrap();
    for (name, bulge) in [
        ("nan.dxf", "NaN"),
        ("inf.dxf", "inf"),
        ("minus.dxf", "-inf"),
    ] {
        let edit = |t: &str| t.replace(" 42\r\n0.25\r\n", &format!(" 42\r\n{bulge}\r\n"));
        let p = save_edited(dir.path(), name, square_with_placeholder_bulge(), &edit);
        let m = message(&p);
        assert!(
            m.contains(name)
                && m.contains(&format!(
                    " (LWPOLYLINE): vertex 1 has bulge {bulge} (group code 42)"
                ))
                && m.contains("not a finite number"),
            "{m}"
        );
    }
}

#[test]
fn a_tiny_bulge_is_a_straight_edge_and_a_small_one_stays_on_its_chord() {
    let dir = tempfile::tempdir().unwrap();
    for bulge in ["1e-300", "-1e-300", "1e-13", "5e-324"] {
        let edit = |t: &str| t.replace(" 42\r\n0.25\r\n", &format!(" 42\r\n{bulge}\r\n"));
        let p = save_edited(
            dir.path(),
            "tiny.dxf",
            square_with_placeholder_bulge(),
            &edit,
        );
        let part = load_part(&p).unwrap_or_else(|e| panic!("bulge {bulge}: {e}"));
        assert_eq!(part.vertices().len(), 4, "bulge {bulge}");
        assert!((part.area() - 100.0).abs() < 1e-12, "bulge {bulge}");
    }
    // Just above the threshold the edge is an arc of sagitta 5·10⁻¹⁰ (inwards: the bulge
    // is negative), flattened from a centre 2.5·10¹¹ away: its points stay within that of
    // the chord x = 10.
    let edit = |t: &str| t.replace(" 42\r\n0.25\r\n", " 42\r\n-1e-10\r\n");
    let p = save_edited(
        dir.path(),
        "flat.dxf",
        square_with_placeholder_bulge(),
        &edit,
    );
    let part = load_part(&p).unwrap();
    for v in part.vertices().iter().filter(|v| v.x > 5.0) {
        assert!(v.x <= 10.0 + 1e-12 && v.x >= 10.0 - 1e-9, "{v:?}");
    }
    assert!((part.area() - 100.0).abs() < 1e-8, "{}", part.area());
}

/// Replaces the value of `$INSUNITS` in a text DXF file.
fn with_insunits(t: &str, value: &str) -> String {
    let mut lines: Vec<&str> = t.split("\r\n").collect();
    let i = lines.iter().position(|l| l.trim() == "$INSUNITS").unwrap();
    assert_eq!(lines[i + 1].trim(), "70");
    lines[i + 2] = value;
    lines.join("\r\n")
}

#[test]
fn an_insunits_value_outside_the_table_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let sq = [
        (0.0, 0.0, 0.0),
        (4.0, 0.0, 0.0),
        (4.0, 4.0, 0.0),
        (0.0, 4.0, 0.0),
    ];
    for value in ["99", "-1", "25", "2.5"] {
        let edit = |t: &str| with_insunits(t, &format!("{value:>6}"));
        let p = save_edited(dir.path(), "units.dxf", vec![lw(&sq, true)], &edit);
        let m = message(&p);
        assert!(
            m.contains("units.dxf")
                && m.contains(&format!("$INSUNITS: {value} is not a unit"))
                && m.contains("0 to 24"),
            "{value}: {m}"
        );
    }
    // The table's ends are units: 0 (unitless) and 24 (US survey miles).
    for (value, units) in [("0", "unitless"), ("24", "us-mi"), ("4.0", "mm")] {
        let edit = |t: &str| with_insunits(t, &format!("{value:>6}"));
        let p = save_edited(dir.path(), "units.dxf", vec![lw(&sq, true)], &edit);
        let part = load_part(&p).unwrap_or_else(|e| panic!("{value}: {e}"));
        assert_eq!(part.units(), units);
    }
    // A binary file: the value is the 16-bit integer after the variable's name.
    let mut d = Drawing::new();
    d.header.version = dxf::enums::AcadVersion::R2018;
    d.header.default_drawing_units = Units::Millimeters;
    d.add_entity(Entity::new(lw(&sq, true)));
    let p = dir.path().join("binary.dxf");
    d.save_file_binary(&p).unwrap();
    let mut bytes = std::fs::read(&p).unwrap();
    let key = b"$INSUNITS\0\x46\0";
    let at = bytes.windows(key.len()).position(|w| w == key).unwrap() + key.len();
    assert_eq!(&bytes[at..at + 2], &[4, 0]);
    assert_eq!(load_part(&p).unwrap().units(), "mm");
    bytes[at] = 99;
    std::fs::write(&p, &bytes).unwrap();
    let m = message(&p);
    assert!(
        m.contains("binary.dxf") && m.contains("$INSUNITS: 99 is not a unit"),
        "{m}"
    );
}
