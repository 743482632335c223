//! `verify` refuses a strategy file with any one field changed: every leaf of every committed
//! push, squeeze and push-grasp file (a generated list, not a hand-picked one), each changed
//! in turn (numbers by 1 % and a little, counts by one, flags flipped, names extended) and
//! checked through the library as `pushplan verify` checks it: the file read
//! ([`StrategyFile::to_plan`]), replayed and recomputed ([`verify_strategy`]) and its
//! evidence rerun ([`pushplan::evidence::check`]).
//!
//! Every output field is refused and named (by the mismatch, the evidence field that
//! differs, or the error). A changed action angle makes another plan, refused by what no
//! longer follows from it (its margins, distances, finals). A changed seed or run count
//! draws other runs, refused by the evidence fields they change. The tolerances and the
//! start margin are the question the file answers: changed, the file is refused when its
//! answers no longer hold, and may still verify when they do: a plan that holds within
//! 0.5° holds within 0.505°. Its distances are bounds over the tolerances it states,
//! recomputed for the tolerances the file states: a 1 % change moves them by less than
//! verify's comparison allows, a larger one is refused by the distances it changes
//! ([`a_cm_tolerance_raised_in_the_file_is_refused_by_the_distances`]).

use pushplan::evidence::check as check_evidence;
use pushplan::io::load_part;
use pushplan::plan::error::PlanError;
use pushplan::plan::StrategyFile;
use pushplan::verify::verify_strategy;
use pushplan::Tolerances;

use crate::cli_support::root;
use crate::leaves::{at, leaves, names, tamper};

/// The question a plan answers: changed, the file may still answer it.
const INPUTS: [&str; 4] = [
    "angle_tolerance_deg",
    "cm_tolerance",
    "vertex_tolerance",
    "start_margin_deg",
];

/// The plan's actions: changed, they make another plan.
fn is_action(path: &str) -> bool {
    path.starts_with("steps[") && path.ends_with("_angle_deg")
}

/// The evidence's inputs: changed, the runs drawn are others.
fn is_evidence_input(path: &str) -> bool {
    path == "evidence.seed" || path == "evidence.runs"
}

/// The fields verify names for `file` on `part`, or `None` when it verifies.
fn refused_fields(file: &StrategyFile, part: &pushplan::geometry::Part) -> Option<Vec<String>> {
    let tol = Tolerances::default();
    let plan = match file.to_plan() {
        Ok(p) => p,
        Err(PlanError::InvalidPlan { field, .. }) => return Some(vec![field]),
        Err(e) => panic!("to_plan: {e}"),
    };
    let check = match verify_strategy(file, part, &tol) {
        Ok(c) => c,
        Err(PlanError::InvalidPlan { field, .. }) => return Some(vec![field]),
        Err(PlanError::GeometryMismatch { .. }) => return Some(vec!["geometry_hash".into()]),
        Err(e) => return Some(vec![format!("error: {e}")]),
    };
    let mut fields: Vec<String> = check.mismatches.iter().map(|m| m.field.clone()).collect();
    let mut ok = check.is_verified();
    let ev = file
        .evidence
        .as_ref()
        .expect("the committed files carry evidence");
    match check_evidence(ev, part, &plan, &tol) {
        Ok(e) => {
            ok &= e.matches() && e.recomputed.holds();
            fields.extend(e.differences().into_iter().map(|(f, _, _)| f));
        }
        Err(e) => {
            ok = false;
            fields.push(format!("error: {e}"));
        }
    }
    if ok {
        None
    } else {
        Some(fields)
    }
}

#[test]
fn every_field_of_every_committed_plan_is_checked() {
    let mut names_list: Vec<String> = std::fs::read_dir(root().join("strategies"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".ron") && !n.ends_with(".fences.ron"))
        .collect();
    names_list.sort();
    assert_eq!(names_list.len(), 32);
    let (mut total, mut by_reader) = (0, 0);
    let mut problems = Vec::new();
    for name in &names_list {
        let text = std::fs::read_to_string(root().join("strategies").join(name)).unwrap();
        let file: StrategyFile = ron::from_str(&text).unwrap();
        let part = load_part(root().join("parts").join(format!("{}.ron", file.part))).unwrap();
        assert_eq!(refused_fields(&file, &part), None, "{name} as committed");
        let json = serde_json::to_value(&file).unwrap();
        assert_eq!(
            serde_json::from_value::<StrategyFile>(json.clone()).unwrap(),
            file,
            "{name}: the JSON form reads back"
        );
        let mut paths = Vec::new();
        leaves(&json, String::new(), &mut paths);
        for path in &paths {
            total += 1;
            let mut v = json.clone();
            tamper(at(&mut v, path));
            // A value the format does not take (another `kind`) is refused by the reader.
            let Ok(changed) = serde_json::from_value::<StrategyFile>(v) else {
                by_reader += 1;
                continue;
            };
            let refused = refused_fields(&changed, &part);
            if INPUTS.iter().any(|i| names(i, path)) {
                continue;
            }
            let Some(fields) = refused else {
                problems.push(format!("{name}: {path} changed and still verified"));
                continue;
            };
            let named = if is_action(path) {
                !fields.is_empty()
            } else if is_evidence_input(path) {
                fields.iter().any(|f| f.starts_with("evidence."))
            } else {
                fields.iter().any(|f| names(f, path))
            };
            if !named {
                problems.push(format!("{name}: {path} refused as {fields:?}"));
            }
        }
    }
    assert!(problems.is_empty(), "{problems:#?}");
    // 32 files of about 30 leaves each; `kind` is the only leaf the reader refuses.
    assert!(total > 800, "{total} leaves");
    assert_eq!(by_reader, names_list.len());
}

/// A file whose evidence was cut out is refused by the reader, naming the field; a file
/// written without evidence says so.
#[test]
fn a_file_without_its_evidence_block_is_refused() {
    let text = std::fs::read_to_string(root().join("strategies/square.push.ron")).unwrap();
    let start = text.find("    evidence: (").unwrap();
    let cut = format!("{})\n", &text[..start]);
    let err = ron::from_str::<StrategyFile>(&cut).unwrap_err().to_string();
    assert!(err.contains("evidence"), "{err}");
    let none = format!("{}    evidence: None,\n)\n", &text[..start]);
    let file: StrategyFile = ron::from_str(&none).unwrap();
    assert_eq!(file.evidence, None);
}

/// A CM tolerance raised in a committed file tenfold (the rectangle's push) or set to 0 is
/// refused by the distances it changes: they are bounds over the tolerances the file
/// states, and recomputed for them. (Before issue 19 both verified.)
#[test]
fn a_cm_tolerance_raised_in_the_file_is_refused_by_the_distances() {
    for name in [
        "rectangle.push.ron",
        "rectangle.squeeze.ron",
        "hinge-plate.push.ron",
    ] {
        let text = std::fs::read_to_string(root().join("strategies").join(name)).unwrap();
        let file: StrategyFile = ron::from_str(&text).unwrap();
        let part = load_part(root().join("parts").join(format!("{}.ron", file.part))).unwrap();
        let stated = file.cm_tolerance.unwrap();
        // A squeeze's closure depends on the vertex tolerance (0 in the file), not on the
        // CM's: that one is raised instead.
        let squeeze = name.contains("squeeze");
        let values = if squeeze {
            vec![10.0 * stated]
        } else {
            vec![10.0 * stated, 0.0]
        };
        for changed in values {
            let mut f = file.clone();
            if squeeze {
                f.vertex_tolerance = Some(changed);
            } else {
                f.cm_tolerance = Some(changed);
            }
            let fields = refused_fields(&f, &part)
                .unwrap_or_else(|| panic!("{name}: tolerance {changed} verified"));
            assert!(
                fields.iter().any(|f| f.ends_with("guaranteed_distance")),
                "{name}: tolerance {changed}: refused as {fields:?}"
            );
        }
    }
}
