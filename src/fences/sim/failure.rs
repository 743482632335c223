//! Why a pass of the simulation failed: [`SimFailure`], with its message and its kind.

use crate::mechanics::error::MechanicsError;

/// The step of a pass at which the part's geometry is checked ([`SimFailure`]'s rail and
/// fence crossings).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Step {
    /// The first contact with a fence.
    FirstContact,
    /// The alignment against a fence.
    Alignment,
    /// The slide along a fence.
    Slide,
    /// The exit at a fence's tip or tail end.
    Exit,
    /// Following a fence's curved tail.
    Tail,
}

impl std::fmt::Display for Step {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Step::FirstContact => "first contact",
            Step::Alignment => "alignment",
            Step::Slide => "slide",
            Step::Exit => "exit",
            Step::Tail => "tail",
        })
    }
}

/// Why a pass failed. The message is what [`super::SimEvidence`] states
/// (`first_failure`, and the first of each kind); [`SimFailure::kind`] is the kind it is
/// counted under.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub(crate) enum SimFailure {
    /// At fence `fence` (1-based): the failure there.
    #[error("fence {fence}: {failure}")]
    AtFence {
        /// The fence, from 1.
        fence: usize,
        /// What went wrong there.
        failure: Box<SimFailure>,
    },
    /// A hull vertex beyond the left rail.
    #[error("{step}: hull vertex {vertex} crosses the left rail (x = {x:.6})")]
    LeftRail {
        /// The step.
        step: Step,
        /// The hull vertex.
        vertex: usize,
        /// Its `x`.
        x: f64,
    },
    /// A hull vertex beyond the right rail.
    #[error("{step}: hull vertex {vertex} crosses the right rail (x = {x:.6}, W = {width})")]
    RightRail {
        /// The step.
        step: Step,
        /// The hull vertex.
        vertex: usize,
        /// Its `x`.
        x: f64,
        /// The belt width.
        width: f64,
    },
    /// A hull vertex through a fence.
    #[error(
        "{step}: hull vertex {vertex} crosses fence {fence} ({behind:.6} behind it, {along:.6} along it)"
    )]
    FenceCrossed {
        /// The step.
        step: Step,
        /// The hull vertex.
        vertex: usize,
        /// The fence crossed, from 1.
        fence: usize,
        /// How far behind the fence's line.
        behind: f64,
        /// How far along the fence.
        along: f64,
    },
    /// The support could not be drawn.
    #[error("{0}")]
    Sampler(MechanicsError),
    /// No lane position fits the part.
    #[error("the part does not fit the lane at θ = {theta_deg:.3}°")]
    Lane {
        /// The orientation drawn, degrees.
        theta_deg: f64,
    },
    /// The next fence would have to catch the part behind it.
    #[error(
        "the part would have to move upstream to touch it (it is not upstream of the fence \
         when it leaves the previous one: CM at y = {floor:.6}, touching at y = {y:.6})"
    )]
    Upstream {
        /// Where the CM left the previous fence.
        floor: f64,
        /// Where it would touch this one.
        y: f64,
    },
    /// The first contact is off the fence.
    #[error("the first contact misses the fence ({along:.6} along it, outside 0..{len:.6})")]
    MissesFence {
        /// The contact's distance along the fence.
        along: f64,
        /// The fence's length.
        len: f64,
    },
    /// The first contact is at a breakpoint of the push function.
    #[error("met at a breakpoint")]
    Breakpoint,
    /// The first contact touches more than one edge.
    #[error("first contact on more than one edge")]
    ManyContacts,
    /// The first contact is at an unstable equilibrium.
    #[error("met at an unstable equilibrium")]
    UnstableEquilibrium,
    /// The contact leaves the fence while the part aligns.
    #[error(
        "the contact leaves the fence during the alignment ({along:.6} along it, outside 0..{len:.6})"
    )]
    ContactLeaves {
        /// The contact's distance along the fence.
        along: f64,
        /// The fence's length.
        len: f64,
    },
    /// The COR solver failed during the alignment.
    #[error("alignment COR: {0}")]
    AlignmentCor(MechanicsError),
    /// The contact's force has no torque about the CM.
    #[error("a contact force without torque during the alignment")]
    NoTorque,
    /// The alignment ran out of steps.
    #[error("the alignment reached no stable edge")]
    NoStableEdge,
    /// The part ends on an edge other than the push function's.
    #[error("ended on normal {got_deg:.4}°, the push function says {want_deg:.4}°")]
    WrongNormal {
        /// The normal reached, degrees.
        got_deg: f64,
        /// The push function's, degrees.
        want_deg: f64,
    },
    /// The part travels with a fence whose guarantee is zero.
    #[error("travel {travel} with a zero guarantee")]
    TravelWithoutGuarantee {
        /// The belt travel.
        travel: f64,
    },
    /// No hull edge has the normal the part rests on.
    #[error("no hull edge with normal {normal}")]
    NoEdge {
        /// The normal, radians.
        normal: f64,
    },
    /// Flush with the CM's foot past the fence's tip.
    #[error(
        "flush with the CM's foot past the tip ({along:.6} along it, the tip at {len:.6}): the \
         contact leaves the fence before the part is aligned"
    )]
    FootPastTip {
        /// The foot's distance along the fence.
        along: f64,
        /// The fence's length.
        len: f64,
    },
    /// Flush with the CM's foot behind the fence's anchor.
    #[error("flush with the CM's foot behind the anchor ({along:.6} along it)")]
    FootBehindAnchor {
        /// The foot's distance along the fence.
        along: f64,
    },
    /// The exit's start point is past the tip already.
    #[error("the exit point is past the tip when flush")]
    ExitPointPastTip,
    /// The exit does not start where the slide ends.
    #[error("the exit starts {gap:.3e} from where the slide ends")]
    ExitStartGap {
        /// The distance between the two.
        gap: f64,
    },
    /// The exit simulator failed.
    #[error("exit simulator: {0}")]
    ExitSimulator(MechanicsError),
    /// The tail simulator failed.
    #[error("tail simulator: {0}")]
    TailSimulator(MechanicsError),
    /// The design file's tail is not a chain of arcs.
    #[error("the fence's tail: {0}")]
    BadTail(String),
    /// On the tail the contact reached the flush edge's trailing end: the part left the
    /// edge before the tail's end.
    #[error("the part loses its edge on the tail (the contact reaches the edge's trailing end)")]
    TailLosesEdge,
    /// The exit turn is against the rail's sense.
    #[error("exit turn {turn_deg:.4}° against the rail's sense")]
    ExitAgainstSense {
        /// The turn, degrees.
        turn_deg: f64,
    },
    /// The tip catches the next edge.
    #[error("the tip catches the next edge")]
    TipCatches,
    /// The exit turn reaches its bound.
    #[error("exit turn {turn_deg:.4}° beyond its bound {bound_deg:.4}°")]
    ExitBeyondBound {
        /// The turn, degrees.
        turn_deg: f64,
        /// The bound, degrees.
        bound_deg: f64,
    },
    /// A hull vertex meets the fence again after the exit.
    #[error(
        "after leaving the tip, hull vertex {vertex} meets the fence again ({along:.6} along it)"
    )]
    MetAgain {
        /// The hull vertex.
        vertex: usize,
        /// Where along the fence.
        along: f64,
    },
    /// The tip meets a hull edge after the exit.
    #[error("after leaving the tip, the tip meets hull edge {edge}")]
    TipMeetsEdge {
        /// The hull edge.
        edge: usize,
    },
    /// The final orientation is not the design's.
    #[error("ended at {got_deg:.4}°, the design says {want_deg:.4}° modulo {period_deg:.4}°")]
    FinalOrientation {
        /// The orientation reached, degrees.
        got_deg: f64,
        /// The design's, degrees.
        want_deg: f64,
        /// The period, degrees.
        period_deg: f64,
    },
}

impl SimFailure {
    /// This failure at fence number `index + 1`.
    pub(crate) fn at(index: usize, failure: SimFailure) -> SimFailure {
        SimFailure::AtFence {
            fence: index + 1,
            failure: Box::new(failure),
        }
    }

    /// The kind the failure is counted under in [`super::SimEvidence::failure_kinds`]:
    /// `left rail`, `right rail`, `fence crossed`, `contact off the fence` (first contact,
    /// alignment or flush beyond the fence's ends), `met again` (the part meets a fence
    /// after leaving its tip), `upstream` (the next fence would have to catch the part
    /// behind it), `exit` (the exit turn against the sense, beyond its bound, or the tip
    /// catching the next edge), `orientation` (an edge or final orientation other than the
    /// design's), `lane` (the part does not fit the lane), `solver` (a simulator error), or
    /// `other`.
    pub(crate) fn kind(&self) -> &'static str {
        use SimFailure::*;
        match self {
            AtFence { failure, .. } => failure.kind(),
            LeftRail { .. } => "left rail",
            RightRail { .. } => "right rail",
            FenceCrossed { .. } => "fence crossed",
            MissesFence { .. }
            | ContactLeaves { .. }
            | FootPastTip { .. }
            | FootBehindAnchor { .. }
            | ExitPointPastTip => "contact off the fence",
            MetAgain { .. } | TipMeetsEdge { .. } => "met again",
            Upstream { .. } => "upstream",
            ExitAgainstSense { .. } | TipCatches | ExitBeyondBound { .. } => "exit",
            TailLosesEdge => "tail",
            AlignmentCor(_) | ExitSimulator(_) | TailSimulator(_) => "solver",
            Lane { .. } => "lane",
            Breakpoint | WrongNormal { .. } | NoEdge { .. } | FinalOrientation { .. } => {
                "orientation"
            }
            Sampler(_)
            | ManyContacts
            | UnstableEquilibrium
            | NoTorque
            | NoStableEdge
            | TravelWithoutGuarantee { .. }
            | ExitStartGap { .. }
            | BadTail(_) => "other",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The kinds as they were told from the messages' words, before the failures were
    /// typed: every failure's kind must be the one its message gives.
    fn failure_kind(message: &str) -> &'static str {
        const KINDS: [(&str, &str); 15] = [
            ("loses its edge on the tail", "tail"),
            ("crosses the left rail", "left rail"),
            ("crosses the right rail", "right rail"),
            ("crosses fence", "fence crossed"),
            ("leaves the fence", "contact off the fence"),
            ("misses the fence", "contact off the fence"),
            ("behind the anchor", "contact off the fence"),
            ("past the tip", "contact off the fence"),
            ("meets", "met again"),
            ("upstream", "upstream"),
            ("exit turn", "exit"),
            ("catches", "exit"),
            ("simulator", "solver"),
            ("COR", "solver"),
            ("lane", "lane"),
        ];
        for (pat, kind) in KINDS {
            if message.contains(pat) {
                return kind;
            }
        }
        if message.contains("normal")
            || message.contains("ended at")
            || message.contains("breakpoint")
        {
            return "orientation";
        }
        "other"
    }

    fn every_failure() -> Vec<SimFailure> {
        use SimFailure::*;
        let sampler = MechanicsError::NoConvergence {
            solver: "support sampler",
            reason: "tripod: 1000 rejections".into(),
        };
        let cor = MechanicsError::NoConvergence {
            solver: "energy-minimizing COR (Newton)",
            reason: "100 iterations".into(),
        };
        let exit = MechanicsError::InvalidParameter {
            name: "edge",
            requirement: "a stable edge (the CM's foot strictly inside it)",
            value: 3.0,
        };
        let exit_solver = MechanicsError::NoConvergence {
            solver: "exit simulator",
            reason: "the tip did not leave the edge after 9 steps".into(),
        };
        let contact = MechanicsError::InvalidParameter {
            name: "contact",
            requirement: "a force with a torque about the CM",
            value: 0.0,
        };
        let mut v = vec![
            Sampler(sampler),
            Lane { theta_deg: 12.5 },
            FinalOrientation {
                got_deg: 3.0,
                want_deg: 0.0,
                period_deg: 180.0,
            },
        ];
        let at_fence = vec![
            LeftRail {
                step: Step::Alignment,
                vertex: 3,
                x: -1.0,
            },
            RightRail {
                step: Step::FirstContact,
                vertex: 1,
                x: 101.0,
                width: 100.0,
            },
            FenceCrossed {
                step: Step::Exit,
                vertex: 2,
                fence: 1,
                behind: 0.1,
                along: 5.0,
            },
            LeftRail {
                step: Step::Slide,
                vertex: 0,
                x: f64::NAN,
            },
            Upstream {
                floor: 10.0,
                y: 9.0,
            },
            MissesFence {
                along: -1.0,
                len: 100.0,
            },
            Breakpoint,
            ManyContacts,
            UnstableEquilibrium,
            ContactLeaves {
                along: 101.0,
                len: 100.0,
            },
            AlignmentCor(cor),
            AlignmentCor(contact.clone()),
            NoTorque,
            NoStableEdge,
            WrongNormal {
                got_deg: 90.0,
                want_deg: 0.0,
            },
            TravelWithoutGuarantee { travel: 0.5 },
            NoEdge { normal: 1.5 },
            FootPastTip {
                along: 101.0,
                len: 100.0,
            },
            FootBehindAnchor { along: -1.0 },
            ExitPointPastTip,
            ExitStartGap { gap: 1e-5 },
            ExitSimulator(exit),
            ExitSimulator(exit_solver),
            ExitSimulator(contact),
            ExitAgainstSense { turn_deg: -1.0 },
            TipCatches,
            ExitBeyondBound {
                turn_deg: 31.0,
                bound_deg: 30.0,
            },
            MetAgain {
                vertex: 2,
                along: 4.0,
            },
            TipMeetsEdge { edge: 1 },
            TailLosesEdge,
            TailSimulator(MechanicsError::NoConvergence {
                solver: "tail simulator",
                reason: "the tail did not end after 9 steps".into(),
            }),
            BadTail("tangent 2 (3°) is not below tangent 1 (2°)".into()),
        ];
        v.extend(at_fence.into_iter().map(|f| SimFailure::at(1, f)));
        v
    }

    #[test]
    fn every_failure_has_the_kind_of_its_message() {
        for f in every_failure() {
            let message = format!("pass 7: {f}");
            assert_eq!(f.kind(), failure_kind(&message), "{message}");
        }
    }

    #[test]
    fn failure_kinds_name_the_geometry() {
        let rail = SimFailure::at(
            0,
            SimFailure::LeftRail {
                step: Step::Alignment,
                vertex: 3,
                x: -1.0,
            },
        );
        assert_eq!(
            rail.to_string(),
            "fence 1: alignment: hull vertex 3 crosses the left rail (x = -1.000000)"
        );
        assert_eq!(rail.kind(), "left rail");
        let leaves = SimFailure::at(
            1,
            SimFailure::ContactLeaves {
                along: 2.0,
                len: 1.0,
            },
        );
        assert!(leaves
            .to_string()
            .starts_with("fence 2: the contact leaves the fence during the alignment"));
        assert_eq!(leaves.kind(), "contact off the fence");
        let finals = SimFailure::FinalOrientation {
            got_deg: 3.0,
            want_deg: 0.0,
            period_deg: 90.0,
        };
        assert_eq!(
            finals.to_string(),
            "ended at 3.0000°, the design says 0.0000° modulo 90.0000°"
        );
        assert_eq!(finals.kind(), "orientation");
    }
}
