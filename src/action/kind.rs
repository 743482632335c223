//! [`PlanKind`]: the one list of plan kinds, the tag of a strategy file.

use serde::{Deserialize, Serialize};

/// The kinds of plans: the tag of a strategy file, and the one list of kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlanKind {
    /// Fence pushes (push function, Mani & Wilson).
    Push,
    /// Parallel-jaw squeezes (squeeze function, Goldberg 1993).
    Squeeze,
    /// Push-grasps: one jaw pushes the part flush, then the jaws squeeze it (Goldberg 1993).
    #[serde(rename = "push_grasp")]
    PushGrasp,
}

impl PlanKind {
    /// Every kind, in the order of strategy files and listings.
    pub const ALL: [PlanKind; 3] = [PlanKind::Push, PlanKind::Squeeze, PlanKind::PushGrasp];

    /// The kind's name in file names, the command line and messages: `push`, `squeeze`,
    /// `push-grasp` (its tag in strategy files is `push_grasp`, a RON identifier).
    pub fn name(self) -> &'static str {
        match self {
            PlanKind::Push => "push",
            PlanKind::Squeeze => "squeeze",
            PlanKind::PushGrasp => "push-grasp",
        }
    }

    /// The key of a step's angle in strategy files: `push_angle_deg`, `squeeze_angle_deg`.
    pub fn angle_key(self) -> &'static str {
        match self {
            PlanKind::Push => "push_angle_deg",
            PlanKind::Squeeze => "squeeze_angle_deg",
            PlanKind::PushGrasp => "push_grasp_angle_deg",
        }
    }

    /// What the kind's actions are, in a few words (command-line help).
    pub fn summary(self) -> &'static str {
        match self {
            PlanKind::Push => "Fence pushes",
            PlanKind::Squeeze => "Frictionless parallel-jaw squeezes",
            PlanKind::PushGrasp => {
                "Push-grasps: one jaw pushes the part flush, then the jaws squeeze"
            }
        }
    }

    /// What the kind's guaranteed distances measure, in words.
    pub fn distance_meaning(self) -> &'static str {
        match self {
            PlanKind::Push => "fence advance, exact COR-locus bound for any support distribution",
            PlanKind::Squeeze => "jaw closure once both jaws touch (exact for frictionless jaws)",
            PlanKind::PushGrasp => {
                "pushing jaw's normal push until flush (exact COR-locus bound) plus the jaw \
                 closure once both jaws touch"
            }
        }
    }

    /// The kind whose angle key is `key`, if any.
    pub fn from_angle_key(key: &str) -> Option<PlanKind> {
        PlanKind::ALL.into_iter().find(|k| k.angle_key() == key)
    }
}

impl std::fmt::Display for PlanKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_keys_name_their_kind_and_round_trip() {
        for k in PlanKind::ALL {
            let tag = k.name().replace('-', "_");
            assert_eq!(k.angle_key(), format!("{tag}_angle_deg"));
            assert_eq!(PlanKind::from_angle_key(k.angle_key()), Some(k));
            let json = serde_json::to_value(k).unwrap();
            assert_eq!(json, tag.as_str());
        }
        assert_eq!(PlanKind::from_angle_key("fence_angle"), None);
    }
}
