//! The fence designer: [`design`] searches, lays out, replays and simulates a design.

use crate::action::kind::PlanKind;
use crate::action::robust::PartTolerances;
use crate::fences::belt::{Belt, Side};
use crate::fences::design::{Fence, FenceDesign, FenceEvidence};
use crate::fences::error::FenceError;
use crate::fences::exit::exit_turn_bound;
use crate::fences::layout::{layout, LayoutError, PlannedFence, Reach};
use crate::fences::options::{DesignOptions, FIT_EXTRA_FENCES};
use crate::fences::part::diameter;
use crate::fences::replay::{replay, FenceReplayReport};
use crate::fences::search;
use crate::fences::sim::evidence::SimEvidence;
use crate::fences::sim::simulate_design;
use crate::fences::tail::Tail;
use crate::geometry::polygon::Part;
use crate::math::Vec2;
use crate::mechanics::StepFunction;
use crate::tol::{BELT_WIDTH_BISECTION_RELATIVE, FENCE_ANGLE_LIMIT_SLACK_DEG, LANE_FIT_RELATIVE};

/// Designs the fences for `part` on `belt`: fewest fences that fit, then shortest belt, verified by
/// exact replay and by the belt simulation before it is returned.
///
/// # Errors
///
/// [`FenceError::InvalidBelt`] for bad belt fields; [`FenceError::Infeasible`] with the
/// reason and what would fit (the smallest belt width, or the angle range needed);
/// [`FenceError::Plan`] when the replay or the simulation fails (a bug, reported rather than
/// written).
pub fn design(part: &Part, belt: &Belt, opts: &DesignOptions) -> Result<FenceDesign, FenceError> {
    belt.validate()?;
    opts.validate()?;
    if opts.tail_end >= belt.min_angle {
        return Err(FenceError::InvalidBelt {
            field: "tail end",
            reason: format!(
                "must be below the smallest fence angle {}°, got {}°",
                belt.min_angle.to_degrees(),
                opts.tail_end.to_degrees()
            ),
        });
    }
    let d = diameter(part);
    let pt = opts.part_tolerances_for(part);
    let knives = PlanKind::Push.knife_edges(part, &pt);
    if !knives.is_empty() {
        let names: Vec<String> = knives
            .iter()
            .map(|k| format!("the edge with normal {:.3}°", k.normal.to_degrees()))
            .collect();
        return Err(FenceError::Infeasible {
            reason: format!(
                "the part has {} knife edge(s), {}: an edge whose stability against a fence \
                 flips within the part tolerances (CM {:.6}, vertices {:.6}), so the part may \
                 stop there or go on, and no fence design can hold for both (see `pushplan \
                 part`; smaller --cm-tol / --vertex-tol may settle it)",
                knives.len(),
                names.join(", "),
                pt.cm,
                pt.vertex
            ),
        });
    }
    let tol = opts.tolerances;
    let allowance = PlanKind::Push.angle_allowance(part, &pt);
    let f = crate::mechanics::push::push_function(part, &tol);
    // A part symmetric only to within its tolerances is planned on its symmetrized push
    // function, every margin also keeping the difference ignored (as `plan` does,
    // [`crate::planners::part`]); the replay runs on the part's own function.
    let (f, slack) = match f.near_symmetry(opts.angle_tolerance + allowance) {
        Some((g, off)) if off > tol.angle => (g, off),
        _ => (f, 0.0),
    };
    let planner = Planner {
        part,
        diameter: d,
        reach: Reach::of(part, &pt, opts.angle_tolerance),
        f: &f,
        opts,
        allowance: allowance + slack,
        slack,
    };
    let lane = belt.lane(d);
    if lane.1 - lane.0 < d * (1.0 - LANE_FIT_RELATIVE) {
        let what = if belt.entry.is_none() {
            // The default lane grows with the belt.
            match planner.smallest_width(belt)? {
                Some(w) => format!(
                    "the default lane runs from a part diameter off the left rail to the middle \
                     of the belt; the smallest belt width that fits a design is {w:.6}"
                ),
                None => "the default lane runs from a part diameter off the left rail to the \
                         middle of the belt, and no belt width up to 2²⁰ times this one fits a \
                         design"
                    .into(),
            }
        } else {
            format!("give a lane at least {d:.6} wide")
        };
        return Err(FenceError::Infeasible {
            reason: format!(
                "the part's diameter {d:.6} is wider than the entry lane {}..{} (every \
                 orientation must fit): {what}",
                lane.0, lane.1
            ),
        });
    }
    let given = belt;
    let belt = &Belt {
        entry: Some(lane),
        ..*given
    };
    let found = planner.search(belt)?;
    let Some(planned) = found.best else {
        let lane = if given.entry.is_none() {
            " (with the default lane, from a part diameter off the left rail to the middle)"
        } else {
            " (with the same entry lane)"
        };
        if let Some((fences, reason)) = found.misfits.iter().min_by_key(|(f, _)| f.len()) {
            let what = match planner.smallest_width(given)? {
                Some(w) => format!("the smallest belt width that fits a design is {w:.6}{lane}"),
                None => format!(
                    "no belt width up to 2²⁰ times this one fits a design{lane}: a fence on the \
                     other rail must reach past the part where the previous one leaves it and \
                     still leave a gap as wide as the part at its tip; give a lane away from \
                     the rails (--entry) or other angles"
                ),
            };
            return Err(FenceError::Infeasible {
                reason: format!(
                    "{} fence(s) orient the part but no design of up to {} fences fits the \
                     belt (the shortest of the fewest: {reason}); {what}",
                    fences.len(),
                    fences.len() + FIT_EXTRA_FENCES
                ),
            });
        }
        let closest = match &found.closest {
            Some((normals, n)) if normals.len() > 1 => {
                let list: Vec<String> = normals
                    .iter()
                    .map(|r| format!("{:.3}°", r.to_degrees()))
                    .collect();
                format!(
                    " (the fewest edges any sequence leaves the part on is {}, normals {}, \
                     after {n} fence(s))",
                    normals.len(),
                    list.join(", ")
                )
            }
            _ => String::new(),
        };
        return Err(FenceError::Infeasible {
            reason: format!(
                "no sequence of fences with angles {:.1}°..{:.1}° orients the part: \
                 {}{closest}; {}",
                belt.min_angle.to_degrees(),
                belt.max_angle.to_degrees(),
                found.reason.unwrap_or_else(|| "no plan".into()),
                planner.wider_ranges(belt)
            ),
        });
    };
    let mut provisional = provisional_design(part, belt, &planned, opts, &pt, allowance);
    let replay = replay(part, &provisional, &tol);
    provisional.symmetry_slack_deg = replay.symmetry_slack_deg;
    if !replay.verified {
        return Err(FenceError::NotReplayed {
            problems: replay.problems.join("; "),
        });
    }
    let replayed: Vec<PlannedFence> = planned
        .iter()
        .zip(&replay.fences)
        .map(|(p, r)| PlannedFence::new(p.side, p.beta, r.distance, r.tail.clone()))
        .collect();
    let mut design = complete(part, belt, &planner.reach, provisional, &replay, &replayed)
        .map_err(|e| FenceError::LayoutMismatch {
            reason: e.to_string(),
        })?;
    let evidence = simulate_design(
        part,
        &design,
        opts.sim_seed,
        opts.sim_passes,
        &opts.tolerances,
    )?;
    if evidence.failures > 0
        || evidence.max_travel_ratio > 1.0
        || evidence.max_exit_turn_ratio > 1.0
    {
        return Err(FenceError::SimulationFailed {
            summary: format!(
                "{} failures, largest travel ratio {:.4}, largest exit \
                 turn ratio {:.4}{}",
                evidence.failures,
                evidence.max_travel_ratio,
                evidence.max_exit_turn_ratio,
                evidence
                    .first_failure
                    .as_ref()
                    .map(|s| format!(" (first: {s})"))
                    .unwrap_or_default()
            ),
        });
    }
    design.verification.simulation = evidence;
    Ok(design)
}

/// What the planner's searches for one part share: the push function planned on (the
/// part's own, or its symmetrized one for a near-symmetric part), the options, the angle
/// allowance every margin keeps and the symmetry slack.
struct Planner<'a> {
    part: &'a Part,
    /// The part's diameter ([`diameter`]), computed once.
    diameter: f64,
    /// The part's reach over its tolerances and the fences' ([`Reach`]).
    reach: Reach,
    f: &'a StepFunction,
    opts: &'a DesignOptions,
    allowance: f64,
    slack: f64,
}

impl Planner<'_> {
    /// The search's parameters for the angle range of `belt`.
    fn params(&self, belt: &Belt) -> search::SearchParams {
        search::SearchParams::of(
            self.part,
            self.opts,
            (belt.min_angle, belt.max_angle),
            self.allowance,
            self.slack,
        )
    }

    /// The belt's geometry as the layout needs it.
    fn geometry(&self, belt: &Belt) -> search::BeltGeometry {
        search::BeltGeometry {
            width: belt.width,
            entry: belt.lane(self.diameter),
            reach: self.reach,
        }
    }

    /// A search over the angle range of `belt` ([`search::Search`]).
    fn searcher(&self, belt: &Belt) -> search::Search<'_> {
        search::Search::new(self.part, self.f, &self.opts.tolerances, self.params(belt))
    }

    /// The search ([`search`]) on `belt`.
    fn search(&self, belt: &Belt) -> Result<search::Found, FenceError> {
        self.searcher(belt)
            .at(self.geometry(belt), true)
            .map_err(FenceError::Bound)
    }

    /// The smallest belt width (the entry lane scaled with it when it is the default) at
    /// which the search finds a design that fits, by bisection between the belt's width (no
    /// design) and the first of its doublings that has one; `None` when no width up to
    /// `2²⁰` times the belt's has one.
    fn smallest_width(&self, belt: &Belt) -> Result<Option<f64>, FenceError> {
        let d = self.diameter;
        // One exploration for every width: only the layout depends on it.
        let mut search = self.searcher(belt);
        let mut fits = |w: f64| -> Result<bool, FenceError> {
            let b = Belt { width: w, ..*belt };
            let lane = b.lane(d);
            Ok(lane.1 <= w
                && lane.1 - lane.0 >= d
                && search
                    .at(self.geometry(&b), false)
                    .map_err(FenceError::Bound)?
                    .best
                    .is_some())
        };
        let mut lo = belt.width;
        let mut hi = 2.0 * belt.width;
        let mut n = 0;
        while !fits(hi)? {
            if n == 20 {
                return Ok(None);
            }
            lo = hi;
            hi *= 2.0;
            n += 1;
        }
        while hi - lo > BELT_WIDTH_BISECTION_RELATIVE * hi {
            let mid = 0.5 * (lo + hi);
            if fits(mid)? {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Ok(Some(hi))
    }

    /// Which wider angle ranges would give a design (the belt's width aside), in words.
    fn wider_ranges(&self, belt: &Belt) -> String {
        let lo0 = belt.min_angle.to_degrees();
        let hi0 = belt.max_angle.to_degrees();
        let widest = Belt {
            min_angle: 2f64.to_radians(),
            max_angle: 80f64.to_radians(),
            ..*belt
        };
        // The search on the widest range, when the loop below makes it.
        let mut widest_found: Option<search::Found> = None;
        for (lo, hi) in [(5.0, 45.0), (5.0, 60.0), (2.0, 80.0)] {
            if lo >= lo0 - FENCE_ANGLE_LIMIT_SLACK_DEG && hi <= hi0 + FENCE_ANGLE_LIMIT_SLACK_DEG {
                continue;
            }
            let wider = Belt {
                min_angle: f64::min(lo, lo0).to_radians(),
                max_angle: f64::max(hi, hi0).to_radians(),
                ..*belt
            };
            // Only whether a sequence exists matters here (its belt is the user's next
            // question), so nothing is laid out.
            let s = self.searcher(&wider).explore();
            if let Some(n) = s.fewest {
                return format!(
                    "with fence angles {:.1}°..{:.1}° a sequence of {n} fence(s) exists \
                     (--fence-min-angle {} --fence-max-angle {}; it may need a wider belt)",
                    wider.min_angle.to_degrees(),
                    wider.max_angle.to_degrees(),
                    wider.min_angle.to_degrees(),
                    wider.max_angle.to_degrees()
                );
            }
            if wider == widest {
                widest_found = Some(s);
            }
        }
        let caught = match widest_found {
            Some(s) => s.caught,
            None => self.searcher(&widest).explore().caught,
        };
        if caught {
            "no wider range up to 2°..80° gives one either: at every such angle the tip would \
             catch the part"
                .into()
        } else {
            "no wider range up to 2°..80° gives one either: the exit windows (each as wide as \
             its fence's angle, since the part may leave the tip anywhere between flush and its \
             edge parallel to the belt) do not fit the part's capture intervals"
                .into()
        }
    }
}

/// A design with the fences' rails and angles and nothing else computed yet.
fn provisional_design(
    part: &Part,
    belt: &Belt,
    planned: &[PlannedFence],
    opts: &DesignOptions,
    pt: &PartTolerances,
    allowance: f64,
) -> FenceDesign {
    FenceDesign {
        kind: crate::action::kind::FileKind::Fences,
        part: part.name().to_string(),
        geometry_hash: part.geometry_hash(),
        units: part.units().to_string(),
        belt_width: belt.width,
        min_angle_deg: belt.min_angle.to_degrees(),
        max_angle_deg: belt.max_angle.to_degrees(),
        tail_end_deg: Some(opts.tail_end.to_degrees()),
        entry: belt.lane(diameter(part)),
        angle_tolerance_deg: opts.angle_tolerance.to_degrees(),
        cm_tolerance: pt.cm,
        vertex_tolerance: pt.vertex,
        angle_allowance_deg: allowance.to_degrees(),
        symmetry_slack_deg: 0.0,
        start_margin_deg: opts.start_margin.to_degrees(),
        part_radius: part.radius(),
        part_diameter: diameter(part),
        fences: planned
            .iter()
            .map(|p| Fence {
                side: p.side,
                angle_deg: p.beta.to_degrees(),
                push_angle_deg: p.side.push_angle(p.beta).to_degrees(),
                position: 0.0,
                length: 0.0,
                guaranteed_distance: 0.0,
                exit_turn_bound_deg: exit_turn_bound(p.beta).to_degrees(),
                exit_window_deg: Vec::new(),
                margin_deg: None,
                // Marks the fence tailed for the replay, which recomputes the tail.
                tail: p.tail.as_ref().map(|t| Tail {
                    end_angle_deg: t.end_angle().to_degrees(),
                    length: 0.0,
                    across: 0.0,
                    along: 0.0,
                    polyline: Vec::new(),
                    tangent_deg: Vec::new(),
                }),
            })
            .collect(),
        belt_length: 0.0,
        final_orientations_deg: Vec::new(),
        final_window_deg: 0.0,
        period_deg: 0.0,
        verification: FenceEvidence {
            replay_verified: false,
            classes_checked: 0,
            min_margin_deg: None,
            simulation: SimEvidence::default(),
        },
    }
}

/// Fills in the geometry and the replay's findings, or says why the geometry does not fit.
fn complete(
    part: &Part,
    belt: &Belt,
    reach: &Reach,
    mut design: FenceDesign,
    replay: &FenceReplayReport,
    planned: &[PlannedFence],
) -> Result<FenceDesign, LayoutError> {
    let (geom, belt_length) = layout(planned, belt.width, belt.lane(diameter(part)), reach)?;
    for ((f, r), (&(y, len), p)) in design
        .fences
        .iter_mut()
        .zip(&replay.fences)
        .zip(geom.iter().zip(planned))
    {
        f.position = y;
        f.length = len;
        f.guaranteed_distance = p.distance;
        f.exit_window_deg = r.exit_windows_deg.clone();
        f.margin_deg = r.margin_deg;
        f.exit_turn_bound_deg = r.exit_turn_bound.to_degrees();
        f.tail = p
            .tail
            .as_ref()
            .map(|t| t.to_tail(straight_end(f, belt.width)));
    }
    design.belt_length = belt_length;
    design.final_orientations_deg = replay.final_orientations_deg.clone();
    design.final_window_deg = replay.final_window_deg;
    design.period_deg = replay.period_deg;
    design.verification.replay_verified = true;
    design.verification.classes_checked = replay.classes_checked;
    design.verification.min_margin_deg = replay.min_margin_deg;
    Ok(design)
}

/// The end of a fence's straight section (where its tail starts), belt coordinates.
pub fn straight_end(f: &Fence, width: f64) -> Vec2 {
    let (sb, cb) = f.angle_deg.to_radians().sin_cos();
    match f.side {
        Side::Left => Vec2::new(f.length * sb, f.position + f.length * cb),
        Side::Right => Vec2::new(width - f.length * sb, f.position + f.length * cb),
    }
}
