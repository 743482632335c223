//! The planner's "fewest fences" checked by brute force: every sequence of one or two
//! tailed fences, on either rail, at angles on a 0.25° grid, is replayed here with the exit
//! windows (the part leaves the tail's end flush at the tail's end angle and turns by less
//! than it; widened by the angle tolerance at the flush end, kept more than the angle
//! tolerance plus the part tolerances' allowance from every breakpoint, the tail's end
//! releasing the part, a tail existing for the edges held), on the push function, with no
//! planner or library replay code. The planner searches the critical angles exactly, so a
//! part it designs with `n` fences has no shorter sequence on the grid, and its design is
//! one of the brute force's own sequences when `n ≤ 2`; a part it refuses has no sequence
//! of one or two.

use std::f64::consts::PI;

use proptest::prelude::*;
use pushplan::action::robust::PartTolerances;
use pushplan::action::PlanKind;
use pushplan::angle;
use pushplan::fences::tail::{design_tail, TailSpec, TAIL_PIECES};
use pushplan::fences::{
    design, diameter, edge_of_normal, releases_cleanly, Belt, DesignOptions, FenceError, Side,
};
use pushplan::geometry::Part;
use pushplan::mechanics::push::push_function;
use pushplan::mechanics::{StepFunction, StepOutcome};
use pushplan::{Tolerances, Vec2};

use crate::cli_support::part_file;

struct Check<'a> {
    part: &'a Part,
    f: StepFunction,
    eps: f64,
    need: f64,
    release_margin: f64,
    betas: Vec<f64>,
    gamma: f64,
    spec: TailSpec,
    /// Whether a tail exists for a rail and a set of edges (it does not depend on the
    /// fence's angle).
    tails: std::cell::RefCell<std::collections::HashMap<(Side, Vec<usize>), bool>>,
}

impl<'a> Check<'a> {
    fn new(part: &'a Part, belt: &Belt) -> Self {
        let tol = Tolerances::default();
        let opts = DesignOptions::default();
        let lambda = PlanKind::Push.angle_allowance(part, &PartTolerances::default_for(part));
        let eps = opts.angle_tolerance;
        let step = 0.25f64.to_radians();
        let mut betas = Vec::new();
        let mut b = belt.min_angle;
        while b <= belt.max_angle + 1e-12 {
            betas.push(b);
            b += step;
        }
        if (betas.last().unwrap() - belt.max_angle).abs() > 1e-9 {
            betas.push(belt.max_angle);
        }
        Self {
            part,
            f: push_function(part, &tol),
            eps,
            need: eps + lambda,
            release_margin: tol.angle + lambda,
            betas,
            gamma: opts.tail_end,
            spec: TailSpec {
                beta: belt.max_angle,
                end: opts.tail_end,
                angle_tolerance: eps,
                part_tolerances: PartTolerances::default_for(part),
                pieces: TAIL_PIECES,
            },
            tails: Default::default(),
        }
    }

    /// The flush orientations after a fence `(side, beta)` met by windows `ws` (`None` for
    /// every orientation), or `None` when a window meets a breakpoint or the tip catches.
    fn fence(&self, side: Side, beta: f64, ws: Option<&[(f64, f64)]>) -> Option<Vec<f64>> {
        let phi = match side {
            Side::Left => 2.0 * PI - beta,
            Side::Right => PI + beta,
        };
        let mut results = Vec::new();
        match ws {
            None => results.extend(self.f.steps.iter().map(|s| s.result)),
            Some(ws) => {
                for &(lo, hi) in ws {
                    // ψ = φ + π − θ over the window.
                    let (p0, p1) = (phi + PI - hi, phi + PI - lo);
                    let StepOutcome::Inside(k) = self.f.locate(0.5 * (p0 + p1), 1e-12) else {
                        return None;
                    };
                    let s = self.f.steps[k];
                    let d0 = angle::normalize(p0 - s.from);
                    let d1 = d0 + (p1 - p0);
                    if d1 >= s.to - s.from || d0.min(s.to - s.from - d1) <= self.need {
                        return None;
                    }
                    results.push(s.result);
                }
            }
        }
        // Flush at the tail's end: the edge at `γ` to the belt's motion.
        let at_end = match side {
            Side::Left => 3.0 * PI - self.gamma,
            Side::Right => 2.0 * PI + self.gamma,
        };
        let _ = phi;
        let mut thetas = Vec::new();
        let mut edges = Vec::new();
        for r in results {
            let e = edge_of_normal(self.part, angle::normalize(r), 1e-6)?;
            if !releases_cleanly(
                self.part,
                e,
                side,
                self.gamma + self.eps,
                self.release_margin,
            ) {
                return None;
            }
            edges.push(e);
            thetas.push(at_end - r);
        }
        edges.sort_unstable();
        edges.dedup();
        let tail = *self
            .tails
            .borrow_mut()
            .entry((side, edges.clone()))
            .or_insert_with(|| {
                design_tail(self.part, &edges, side, &self.spec, &Tolerances::default()).is_ok()
            });
        tail.then_some(thetas)
    }

    /// The exit windows of flush orientations `thetas` (at the tail's end) after a fence on
    /// `side`.
    fn windows(&self, side: Side, thetas: &[f64]) -> Vec<(f64, f64)> {
        thetas
            .iter()
            .map(|&t| match side {
                Side::Left => (t - self.eps, t + self.gamma),
                Side::Right => (t - self.gamma, t + self.eps),
            })
            .collect()
    }

    /// Whether the sequence `fences` (rail, angle) leaves the part in one orientation.
    fn orients(&self, fences: &[(Side, f64)]) -> bool {
        let mut windows: Option<Vec<(f64, f64)>> = None;
        let mut thetas = Vec::new();
        for &(side, beta) in fences {
            let Some(t) = self.fence(side, beta, windows.as_deref()) else {
                return false;
            };
            windows = Some(self.windows(side, &t));
            thetas = t;
        }
        !thetas.is_empty() && self.one(&thetas)
    }

    /// Whether the flush orientations are one modulo the period.
    fn one(&self, thetas: &[f64]) -> bool {
        let p = self.f.period;
        thetas.iter().all(|t| {
            let d = (t - thetas[0]).rem_euclid(p);
            d.min(p - d) < 1e-7
        })
    }

    /// The fewest fences (1 or 2) of any sequence on the grid, or `None`.
    fn fewest(&self) -> Option<usize> {
        let mut two = false;
        for side in [Side::Left, Side::Right] {
            for &b1 in &self.betas {
                let Some(t1) = self.fence(side, b1, None) else {
                    continue;
                };
                if self.one(&t1) {
                    return Some(1);
                }
                if two {
                    continue;
                }
                let w1 = self.windows(side, &t1);
                'second: for side2 in [Side::Left, Side::Right] {
                    for &b2 in &self.betas {
                        if let Some(t2) = self.fence(side2, b2, Some(&w1)) {
                            if self.one(&t2) {
                                two = true;
                                break 'second;
                            }
                        }
                    }
                }
            }
        }
        two.then_some(2)
    }
}

fn agrees(p: &Part, belt: &Belt) -> Result<(), TestCaseError> {
    // The belt simulation is checked elsewhere (`fences_sim`); here the search.
    let quick = DesignOptions {
        sim_passes: 0,
        ..DesignOptions::default()
    };
    let check = Check::new(p, belt);
    let brute = check.fewest();
    match design(p, belt, &quick) {
        Ok(d) => {
            let n = d.fences.len();
            if let Some(b) = brute {
                prop_assert!(n <= b, "planner {} fences, brute force {}", n, b);
            }
            if n <= 2 {
                // The planner's design is one of the brute force's sequences (its fences
                // all tailed here: a straight fence's wider window only fits where the
                // tailed one does).
                let seq: Vec<(Side, f64)> = d
                    .fences
                    .iter()
                    .map(|f| (f.side, f.angle_deg.to_radians()))
                    .collect();
                prop_assert!(
                    check.orients(&seq),
                    "the planner's {:?} does not orient the part in the brute force's replay",
                    seq
                );
                // The grid may miss a class narrower than its step, never a shorter design.
                prop_assert!(
                    brute.is_none_or(|b| b == n),
                    "planner {} fences, brute force {:?}",
                    n,
                    brute
                );
            } else {
                prop_assert!(
                    brute.is_none(),
                    "planner {} fences, brute force {:?}",
                    n,
                    brute
                );
            }
        }
        Err(FenceError::Infeasible { reason }) => {
            // Refused for the part, not for the belt's geometry: then no short sequence
            // orients it.
            if !reason.contains("no design fits") {
                prop_assert!(
                    brute.is_none(),
                    "refused ({}) but {:?} fences orient it",
                    reason,
                    brute
                );
            }
        }
        Err(e) => prop_assert!(false, "{}", e),
    }
    Ok(())
}

#[test]
fn the_parts_library_agrees_with_brute_force() {
    let tol = Tolerances::default();
    let mut checked = 0;
    for name in [
        "rectangle.ron",
        "square.ron",
        "equilateral-triangle.ron",
        "trapezoid.ron",
        "t-part.ron",
        "hinge-plate.ron",
        "five-sided.ron",
        "offset-cm-plate.ron",
    ] {
        let p = pushplan::io::load_part_with(part_file(name), &tol).unwrap();
        // A belt wide enough that its geometry never refuses a sequence.
        let belt = Belt::new(200.0 * diameter(&p));
        agrees(&p, &belt).unwrap_or_else(|e| panic!("{name}: {e}"));
        checked += 1;
    }
    assert_eq!(checked, 8);
}

fn rect(ratio: f64, turn: f64) -> Vec<Vec2> {
    let (w, h) = (40.0, 40.0 / ratio);
    let (s, c) = turn.sin_cos();
    [(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)]
        .iter()
        .map(|&(x, y)| Vec2::new(c * x - s * y, s * x + c * y))
        .collect()
}

proptest! {
    #![proptest_config(crate::proptest_config(6))]

    #[test]
    fn random_parts_agree_with_brute_force(v in crate::common::star_polygon(4..9)) {
        let tol = Tolerances::default();
        let v: Vec<Vec2> = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        if let Ok(p) = Part::new("random", "mm", v, None, &tol) {
            agrees(&p, &Belt::new(200.0 * diameter(&p)))?;
        }
    }

    #[test]
    fn random_rectangles_agree_with_brute_force(ratio in 1.05f64..4.0, turn in 0.0f64..std::f64::consts::TAU) {
        let tol = Tolerances::default();
        let p = Part::new("rect", "mm", rect(ratio, turn), None, &tol).unwrap();
        agrees(&p, &Belt::new(200.0 * diameter(&p)))?;
    }
}
