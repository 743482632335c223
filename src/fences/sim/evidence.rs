//! What a belt simulation found: [`SimEvidence`].

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

/// Passes of the simulation written in design files.
pub const DEFAULT_PASSES: usize = 400;

/// The evidence of a belt simulation.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SimEvidence {
    /// The seed of the random draws.
    pub seed: u64,
    /// Simulated passes through the whole design.
    pub passes: usize,
    /// Passes that did not end in the design's orientation or broke its geometry.
    pub failures: usize,
    /// Largest simulated belt travel of an alignment over its guaranteed distance.
    pub max_travel_ratio: f64,
    /// Largest simulated exit turn, degrees.
    pub max_exit_turn_deg: f64,
    /// Largest simulated exit turn over its bound.
    pub max_exit_turn_ratio: f64,
    /// The first failure, in words.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub first_failure: Option<String>,
    /// Passes whose support was an adversarial one, concentrated at a hull vertex, at both
    /// ends of a hull edge or at an edge's CM foot (module docs).
    #[serde(default)]
    pub adversarial_passes: usize,
    /// Largest exit turn over its bound among the adversarial passes.
    #[serde(default)]
    pub max_exit_turn_ratio_adversarial: f64,
    /// Largest distance along a fence of the contact during an alignment, or of the CM's
    /// foot when flush, over the fence's length: how much of each fence the passes used.
    #[serde(default)]
    pub max_length_ratio: f64,
    /// Largest lever ratio `k / e` on a tail: the contact's distance behind the CM's foot
    /// over the foot's distance from the edge's trailing end (below 1: every pass kept its
    /// edge along every tail).
    #[serde(default)]
    pub max_tail_lever_ratio: f64,
    /// Failures by kind: how many passes failed each way, and the first. The kinds: `left
    /// rail`, `right rail`, `fence crossed`, `contact off the fence` (first contact,
    /// alignment or flush beyond the fence's ends), `met again` (the part meets a fence
    /// after leaving its tip), `upstream` (the next fence would have to catch the part
    /// behind it), `exit` (the exit turn against the sense, beyond its bound, or the tip
    /// catching the next edge), `tail` (the part lost its edge on a tail), `orientation` (an
    /// edge or final orientation other than the design's), `lane` (the part does not fit the lane), `solver` (a simulator error), or
    /// `other`.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub failure_kinds: BTreeMap<String, (usize, String)>,
}
