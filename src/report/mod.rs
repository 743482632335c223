//! The reports of the `pushplan` commands: what `--json` prints, as documented types.
//!
//! Each command's report is built by the library from the library's results (a plan, a
//! replay, an alignment, a locus, a catalog sync, merged batch reports), so the command
//! line only turns flags into calls and prints the report, as JSON or as a table.
//!
//! | command | report |
//! | --- | --- |
//! | `pushplan part --json` | [`crate::analysis::PartSummary`] |
//! | `pushplan plan KIND --json` | [`plan::PlanReport`] |
//! | `pushplan plan fences --json` | [`crate::fences::FenceDesign`] |
//! | `pushplan verify --json` | [`verify::PlanVerification`], [`verify::DesignVerification`] |
//! | `pushplan align --json` | [`align::AlignReport`] |
//! | `pushplan locus --json` | [`locus::LocusReport`] |
//! | `pushplan grasp --json` | [`grasp::GraspReport`] |
//! | `pushplan strategies --json` | [`strategies::StrategiesReport`] |
//! | `pushplan report --json` | [`batch::MergedReportJson`] |
//!
//! Units: angles in degrees (fields named `*_deg`), lengths in the part's units, unless a
//! field's docs say otherwise. A number that JSON cannot hold (an unbounded distance or
//! closure) is `null`.
//!
//! Key order: [`JsonReport::to_json`] prints some reports with every object's keys in
//! alphabetical order ([`JsonReport::SORTED_KEYS`]), as they always were, and the others
//! in the order of their fields.

use serde::Serialize;

pub mod align;
pub mod batch;
pub mod grasp;
pub mod locus;
pub mod plan;
pub mod strategies;
pub mod verify;

/// A report that a command prints with `--json`.
pub trait JsonReport: Serialize {
    /// Whether [`Self::to_json`] sorts the keys of every object (nested ones too)
    /// alphabetically; otherwise they come in the order of the fields.
    const SORTED_KEYS: bool;

    /// The report as pretty-printed JSON (two-space indents, no trailing newline).
    ///
    /// # Errors
    ///
    /// A serializer error (a map with keys that are not strings; none of the reports has
    /// one).
    ///
    /// # Examples
    ///
    /// ```
    /// use pushplan::report::JsonReport;
    ///
    /// let file = pushplan::strategy::read("strategies/square.push.ron").unwrap();
    /// let report = pushplan::report::plan::PlanReport {
    ///     file,
    ///     closure_limits: None,
    ///     coverage_request: None,
    /// };
    /// let json = report.to_json().unwrap();
    /// assert!(json.starts_with("{\n  \"angle_tolerance_deg\": "));
    /// ```
    fn to_json(&self) -> serde_json::Result<String> {
        if Self::SORTED_KEYS {
            serde_json::to_string_pretty(&serde_json::to_value(self)?)
        } else {
            serde_json::to_string_pretty(self)
        }
    }
}

impl JsonReport for crate::analysis::PartSummary {
    const SORTED_KEYS: bool = false;
}

impl JsonReport for crate::fences::FenceDesign {
    const SORTED_KEYS: bool = false;
}

/// `x` when JSON can hold it, `None` (`null`) for an infinite or NaN number.
pub(crate) fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Unsorted {
        b: u8,
        a: u8,
    }

    impl JsonReport for Unsorted {
        const SORTED_KEYS: bool = false;
    }

    #[derive(Serialize)]
    struct Sorted {
        b: u8,
        a: Unsorted,
    }

    impl JsonReport for Sorted {
        const SORTED_KEYS: bool = true;
    }

    #[test]
    fn sorted_reports_sort_nested_keys_and_others_keep_field_order() {
        let u = Unsorted { b: 1, a: 2 };
        assert_eq!(u.to_json().unwrap(), "{\n  \"b\": 1,\n  \"a\": 2\n}");
        let s = Sorted {
            b: 1,
            a: Unsorted { b: 3, a: 4 },
        };
        assert_eq!(
            s.to_json().unwrap(),
            "{\n  \"a\": {\n    \"a\": 4,\n    \"b\": 3\n  },\n  \"b\": 1\n}"
        );
    }

    #[test]
    fn unbounded_numbers_are_null() {
        assert_eq!(finite(1.5), Some(1.5));
        assert_eq!(finite(f64::INFINITY), None);
        assert_eq!(finite(f64::NAN), None);
    }
}
