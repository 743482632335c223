//! `verify` of a fence design refuses a file with any one field changed: every leaf of the
//! committed designs of the square and the rectangle (a generated list, long polylines
//! sampled at their ends and middle), each changed in turn, through the library's
//! `verify_design`. Every output field is refused and named by the mismatch, every choice
//! (a fence's rail, angle, tail end) refused by what no longer follows from it. A changed
//! input (the belt, the angle limits, the tolerances, the seed) asks another question: the
//! file is refused when its outputs no longer answer it, and may verify when they still do
//! (a one-fence design on a wider belt is that design too).

use crate::cli_support::root;
use crate::leaves::{at, leaves, names, tamper};
use pushplan::fences::FenceDesign;
use pushplan::io::load_part;
use pushplan::verify::fences::verify_design;
use pushplan::Tolerances;

/// The request a design answers: changing one of these asks another question, which the
/// file's other fields may or may not still answer.
const INPUTS: [&str; 11] = [
    "belt_width",
    "min_angle_deg",
    "max_angle_deg",
    "tail_end_deg",
    "entry",
    "angle_tolerance_deg",
    "cm_tolerance",
    "vertex_tolerance",
    "start_margin_deg",
    "verification.simulation.seed",
    "verification.simulation.passes",
];

/// The design's own choices, per fence: changed, they make another design, which the
/// file's other fields (distances, lengths, windows, tails) no longer describe.
const CHOICES: [&str; 3] = ["side", "angle_deg", "tail.end_angle_deg"];

fn is_choice(path: &str) -> bool {
    path.strip_prefix("fences[")
        .and_then(|r| r.split_once("]."))
        .is_some_and(|(i, rest)| i.parse::<usize>().is_ok() && CHOICES.contains(&rest))
}

fn check(file: &str) -> usize {
    let text = std::fs::read_to_string(root().join("strategies").join(file)).unwrap();
    let design: FenceDesign = ron::from_str(&text).unwrap();
    let part = load_part(root().join("parts").join(format!("{}.ron", design.part))).unwrap();
    let tol = Tolerances::default();
    assert!(verify_design(&part, &design, &tol).is_empty(), "{file}");
    let json = serde_json::to_value(&design).unwrap();
    let mut paths = Vec::new();
    leaves(&json, String::new(), &mut paths);
    let mut unnamed = Vec::new();
    for path in &paths {
        let mut v = json.clone();
        tamper(at(&mut v, path));
        // A value the format does not take (a kind that is not `fences`) is refused by the
        // reader.
        let Ok(changed) = serde_json::from_value::<FenceDesign>(v) else {
            continue;
        };
        let m = verify_design(&part, &changed, &tol);
        if INPUTS.iter().any(|i| names(i, path)) {
            continue;
        }
        assert!(!m.is_empty(), "{file}: {path} changed and still verified");
        if !is_choice(path) && !m.iter().any(|x| names(&x.field, path)) {
            unnamed.push(format!(
                "{path}: {:?}",
                m.iter().map(|x| x.field.as_str()).collect::<Vec<_>>()
            ));
        }
    }
    assert!(unnamed.is_empty(), "{file}: not named: {unnamed:#?}");
    paths.len()
}

#[test]
fn every_field_of_the_square_design_is_checked() {
    let n = check("square.fences.ron");
    assert!(n > 40, "{n} fields");
}

#[test]
fn every_field_of_the_rectangle_design_is_checked() {
    let n = check("rectangle.fences.ron");
    assert!(n > 80, "{n} fields");
}
