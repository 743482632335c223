//! [`PlanKind`]: the one list of plan kinds, the tag of a strategy file; [`FileKind`]: the
//! tag of every output file (a plan kind's strategy file, or a fence design).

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

/// The `kind` tag of an output file: a strategy file of a plan kind (`kind: push`,
/// `squeeze`, `push_grasp`: the [`PlanKind`] tag itself, so plan files read as they always
/// did) or a fence design (`kind: fences`). In RON it is a bare identifier; a fence design
/// of an older version, whose tag was the string `"fences"`, is read by
/// [`crate::fences::file::from_ron`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum FileKind {
    /// A strategy file of a plan kind.
    Plan(PlanKind),
    /// A conveyor fence design.
    Fences,
}

impl FileKind {
    /// Every file kind: the plan kinds ([`PlanKind::ALL`]), then fences.
    pub const ALL: [FileKind; 4] = [
        FileKind::Plan(PlanKind::Push),
        FileKind::Plan(PlanKind::Squeeze),
        FileKind::Plan(PlanKind::PushGrasp),
        FileKind::Fences,
    ];

    /// The kind's name in file names, `--kinds` and reports: a plan kind's
    /// [`PlanKind::name`], or `fences`.
    pub fn name(self) -> &'static str {
        match self {
            FileKind::Plan(k) => k.name(),
            FileKind::Fences => "fences",
        }
    }

    /// The kind's tag in the file (`push`, `squeeze`, `push_grasp`, `fences`).
    pub fn tag(self) -> &'static str {
        match self {
            FileKind::Plan(PlanKind::Push) => "push",
            FileKind::Plan(PlanKind::Squeeze) => "squeeze",
            FileKind::Plan(PlanKind::PushGrasp) => "push_grasp",
            FileKind::Fences => "fences",
        }
    }

    /// The plan kind of a strategy file; `None` for a fence design.
    pub fn plan_kind(self) -> Option<PlanKind> {
        match self {
            FileKind::Plan(k) => Some(k),
            FileKind::Fences => None,
        }
    }
}

impl From<PlanKind> for FileKind {
    fn from(k: PlanKind) -> Self {
        FileKind::Plan(k)
    }
}

impl std::fmt::Display for FileKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

const FILE_KIND_TAGS: [&str; 4] = ["push", "squeeze", "push_grasp", "fences"];

impl Serialize for FileKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let index = FileKind::ALL.iter().position(|k| k == self).unwrap_or(0);
        s.serialize_unit_variant("FileKind", index as u32, self.tag())
    }
}

impl<'de> Deserialize<'de> for FileKind {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Tag;
        impl<'de> serde::de::Visitor<'de> for Tag {
            type Value = FileKind;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a file kind")
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> Result<FileKind, E> {
                FileKind::ALL
                    .into_iter()
                    .find(|k| k.tag() == s)
                    .ok_or_else(|| E::unknown_variant(s, &FILE_KIND_TAGS))
            }
            fn visit_enum<A: serde::de::EnumAccess<'de>>(self, a: A) -> Result<FileKind, A::Error> {
                use serde::de::VariantAccess;
                let (kind, variant) = a.variant_seed(TagSeed)?;
                variant.unit_variant()?;
                Ok(kind)
            }
        }
        // The variant's identifier, read as an identifier (RON) or a string (JSON).
        struct TagSeed;
        impl<'de> serde::de::DeserializeSeed<'de> for TagSeed {
            type Value = FileKind;
            fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<FileKind, D::Error> {
                d.deserialize_identifier(Tag)
            }
        }
        d.deserialize_enum("FileKind", &FILE_KIND_TAGS, Tag)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_kind_is_a_bare_identifier_and_a_plan_kind_keeps_its_tag() {
        #[derive(Debug, PartialEq, Serialize, Deserialize)]
        struct F {
            kind: FileKind,
        }
        for k in FileKind::ALL {
            let text = ron::to_string(&F { kind: k }).unwrap();
            assert_eq!(text, format!("(kind:{})", k.tag()));
            assert_eq!(ron::from_str::<F>(&text).unwrap().kind, k);
            let json = serde_json::to_string(&F { kind: k }).unwrap();
            assert_eq!(serde_json::from_str::<F>(&json).unwrap().kind, k);
            if let Some(p) = k.plan_kind() {
                assert_eq!(ron::to_string(&p).unwrap(), k.tag());
                assert_eq!(k.name(), p.name());
            }
        }
        assert!(ron::from_str::<F>("(kind: wobble)").is_err());
        assert_eq!(FileKind::Fences.to_string(), "fences");
    }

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
