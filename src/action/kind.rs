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

    /// The kind whose angle key is `key`, if any.
    pub(crate) fn from_angle_key(key: &str) -> Option<PlanKind> {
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
