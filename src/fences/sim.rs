//! The belt simulation of a fence design: random supports inside the part (seeded), random
//! entry orientations and lane positions, through the whole design with its geometry, the
//! part's hull checked against the rails and every fence at every step.
//!
//! # What is modelled
//!
//! Each pass draws an orientation `θ₀`, a lane position (every point of the part inside the
//! entry lane, uniform) and a support: a uniform tripod inside the part (half the passes),
//! a tripod on the part's corners (a quarter), or (a quarter, each in turn) an *adversarial*
//! support concentrated where the tip pushes at the exit: nearly all the weight just inside
//! one hull vertex, at both ends of one hull edge, or at the CM's foot on one hull edge,
//! balanced about the CM by two points on the opposite rim. Then, fence by fence, in the
//! world (fences fixed, the belt carrying the part along `+y`):
//!
//! 1. *first contact*: the part, carried along `+y`, touches the fence's line; the contact
//!    must lie on the fence (`0 ≤ s ≤ L`) and the part must reach it from upstream (not
//!    behind where it left the previous fence);
//! 2. *alignment*: the quasi-static simulator stepped in the world frame: each step turns
//!    the part by at most [`ALIGN_STEP`] about the energy-minimizing COR of the support for
//!    the contact's force ([`crate::mechanics::support::cor_from`], with the predictor of
//!    [`crate::mechanics::simulate::simulate`], which it reproduces to rounding: unit test
//!    `the_belt_stepper_is_the_quasi_static_simulator`), then the belt carries the part
//!    until it touches the fence again. At every step the contact must lie on the fence;
//!    the edge reached must be the push function's; the belt travel is compared with the
//!    fence's guaranteed distance;
//! 3. *flush*: the CM's foot `F` on the flush edge must lie on the fence (between its
//!    anchor and its tip: beyond the tip the part would leave before it is aligned, behind
//!    the anchor it would pivot about it);
//! 4. *slide*: the part translates along the fence (frictionless: it stays flush while `F`
//!    has not passed the tip) in steps of at most [`SLIDE_STEP`] part radii (at most
//!    [`MAX_SLIDE_STEPS`]: the motion is a straight line, so the checks at the steps' ends
//!    cover it) until the exit's start point is at the tip;
//! 5. *exit*: [`super::exit::simulate_exit_observed`] from there, every step's position
//!    checked; the last step is bisected so that the exit ends exactly when the tip leaves
//!    the part at the edge's trailing end `A` (no slack in the hand-over). The turn is
//!    compared with its bound ([`exit_turn_bound`], `β`; a turn at or beyond it is a
//!    failure), must be in the rail's sense, and the tip must not catch the next edge;
//! 6. *hand-over*: carried along `+y` from where it left the tip, no hull vertex may reach
//!    the fence it left, and the tip's path relative to the part must miss the part; then
//!    the next fence's first contact.
//!
//! At every step of 1–5, every hull vertex must lie on the belt (`0 ≤ x ≤ W`: neither rail
//! crossed, the anchor rail included) and on the part's side of every fence it lies
//! along. After the last fence the orientation (before the last exit turn) must be the
//! design's final orientation modulo the period. Counted: failures (must be 0), by kind
//! ([`failure_kind`], with the first of each); the largest ratio of simulated travel to
//! guaranteed (must be ≤ 1); the largest exit turn and its ratio to the bound (must be
//! < 1), also among the adversarial passes alone; the largest share of a fence's length a
//! contact used. Passes whose first contact is within the start margin of an unstable
//! equilibrium are drawn again (the first fence's distance does not cover them).
//!
//! # What is not
//!
//! Contact with a rail is not simulated, it is a failure: a part touching a rail while on a
//! fence is pushed by two walls, which the simulator does not model. Fences other than the
//! one in contact are checked only for crossing, not for a second contact reached between
//! fences (the layout leaves a part diameter). The belt's friction is the support's
//! (quasi-static, Coulomb, no inertia); the fences are frictionless.
//!
//! # Numbers
//!
//! `cargo run --release --example fence_sim -- parts/NAME.ron strategies/NAME.fences.ron`
//! (10,000 passes, seed 1), on the designs of `strategies/` (the catalog's belt, 12 part
//! diameters, the default lane from one part diameter off the left rail to the middle):
//! the rectangle (780 mm belt, 2 fences) 0 failures, travel at most 0.913 of the guarantee,
//! exit turn at most 0.9995 of its bound (0.83 for the adversarial supports), at most 0.69
//! of a fence's length used; the square (1 fence) 0 failures, 0.851, 0.9996 (adversarial
//! 0.71), 0.69; the equilateral triangle (1 fence) 0 failures, 0.546, 0.9999 (adversarial
//! 0.81), 0.59; the 24-tooth gear (2 fences at 2° and 2.5°) 0 failures, 0.931, 0.70
//! (adversarial 0.003), 0.82. The exit bound is tight for long edges (corner tripods turn
//! the edge almost all the way to the belt's direction; the supports concentrated at the
//! tip turn it less) and looser for the gear's short tooth tops, which the tip crosses
//! before the part has turned all the way; the fence lengths are conservative by 1.2× to
//! 1.7× (the length bound uses the disk of radius `a` and the whole guaranteed travel).
//!
//! *The anchor rail.* With the lane starting at the left rail (the planner's default
//! before it kept a clearance, `(0, W/2)`), a part entering within a few millimetres of the rail meets a left first
//! fence next to its anchor and, turning against it, swings a corner through the rail
//! (by up to 0.08 mm): 14 passes in 10,000 for the rectangle's design, 6 for the square's,
//! 32 for the triangle's (and 1 each with the contact behind the anchor). A lane starting
//! one part radius off the rail removes them all; the default lane keeps a diameter
//! ([`crate::fences::RAIL_CLEARANCE_DIAMETERS`]).
//!
//! # Speed
//!
//! 10,000 passes of the rectangle's design take 3.0 s of CPU (`/usr/bin/time` on the
//! `fence_sim` example; 2.3 s before the checks at every step, the adversarial supports and
//! the bisected exit), so about 1.5 s on two idle cores. Criterion (`cargo bench --bench
//! fences -- --warm-up-time 1 --measurement-time 3 --noplot simulation`, on two cores shared
//! with other builds, load about 5): 1,000 passes of the rectangle's design 487 ms, of the
//! 24-tooth gear's 158 ms. The largest rectangle exit turn over 10,000 passes is 0.9995 of
//! its bound; before, 0.99995, with corner tripods on half the passes instead of a quarter
//! and the exit's last step carried past the release.
//!
//! # Step sizes
//!
//! Alignment [`ALIGN_STEP`] = 1/100 rad, exit [`EXIT_STEP`] = 1/800 rad with at most
//! `4 · step` part radii of CM motion per exit step, slide [`SLIDE_STEP`] = 0.01 radii.
//! Halving all three (test `halving_the_steps_changes_no_stated_digit`, 200 passes): the
//! exit-turn ratios agree to 5 digits (rectangle 0.99535, triangle 0.98170), the length
//! ratios to 4 (0.60546; 0.54404 → 0.54400), the travel ratios to 2 (rectangle 0.5686 → 0.5677, triangle 0.5446 → 0.5428: the
//! default step overstates the travel by about 0.3%, on the safe side of the `≤ 1` check).

use std::collections::BTreeMap;
use std::f64::consts::{PI, TAU};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::MechanicsError;
use crate::fences::belt::Side;
use crate::fences::design::FenceDesign;
use crate::fences::exit::{exit_turn_bound, simulate_exit_observed};
use crate::fences::part::edge_of_normal;
use crate::geometry::hull::edge_normal;
use crate::geometry::Part;
use crate::mechanics::push::push_function;
use crate::mechanics::sample::chunk_rng;
use crate::mechanics::support::{cor_from, Support, SupportSampler};
use crate::mechanics::StepOutcome;
use crate::{angle, Tolerances, Vec2};
use rand::Rng;

/// Passes of the simulation written in design files.
pub const DEFAULT_PASSES: usize = 400;

/// Largest rotation per step of the alignment, radians (module docs, *Step sizes*).
pub const ALIGN_STEP: f64 = 1.0 / 100.0;

/// Largest rotation per step of the exit, radians.
pub const EXIT_STEP: f64 = 1.0 / 800.0;

/// Largest CM motion per step of the slide along a fence, in part radii `a`.
pub const SLIDE_STEP: f64 = 0.01;

/// Most steps of one slide at the default [`SLIDE_STEP`] (twice as many at half of it).
pub const MAX_SLIDE_STEPS: usize = 200;

/// The step sizes of a belt simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimSteps {
    /// Largest rotation per alignment step, radians.
    pub align: f64,
    /// Largest rotation per exit step, radians.
    pub exit: f64,
    /// Largest CM motion per slide step, part radii.
    pub slide: f64,
}

impl Default for SimSteps {
    /// [`ALIGN_STEP`], [`EXIT_STEP`], [`SLIDE_STEP`].
    fn default() -> Self {
        Self {
            align: ALIGN_STEP,
            exit: EXIT_STEP,
            slide: SLIDE_STEP,
        }
    }
}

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
    /// Failures by kind ([`failure_kind`]): how many passes failed each way, and the first.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub failure_kinds: BTreeMap<String, (usize, String)>,
}

/// The kind of a failure message of [`simulate_design`]: `left rail`, `right rail`,
/// `fence crossed`, `contact off the fence` (first contact, alignment or flush beyond the
/// fence's ends), `met again` (the part meets a fence after leaving its tip), `upstream`
/// (the next fence would have to catch the part behind it), `exit` (the exit turn against
/// the sense, beyond its bound, or the tip catching the next edge), `orientation` (an edge
/// or final orientation other than the design's), `lane` (the part does not fit the lane),
/// `solver` (a simulator error), or `other`.
pub fn failure_kind(message: &str) -> &'static str {
    const KINDS: [(&str, &str); 14] = [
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
    if message.contains("normal") || message.contains("ended at") || message.contains("breakpoint")
    {
        return "orientation";
    }
    "other"
}

fn rot(v: Vec2, th: f64) -> Vec2 {
    let (s, c) = th.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// `v` turned by the angle whose sine and cosine are `s`, `c`.
fn rot_sc(v: Vec2, s: f64, c: f64) -> Vec2 {
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn cross(a: Vec2, b: Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

struct Pass {
    failure: Option<String>,
    adversarial: bool,
    travel_ratio: f64,
    length_ratio: f64,
    exit_turn: f64,
    exit_ratio: f64,
}

/// Fence geometry in the world: anchor, unit direction, inward normal, length.
#[derive(Debug, Clone, Copy)]
struct Line {
    anchor: Vec2,
    t: Vec2,
    n: Vec2,
    len: f64,
}

impl Line {
    /// Distance along the fence from its anchor.
    fn s(&self, q: Vec2) -> f64 {
        self.t.dot(&(q - self.anchor))
    }
    /// Height above the fence's line, on the part's side.
    fn h(&self, q: Vec2) -> f64 {
        self.n.dot(&(q - self.anchor))
    }
}

fn line_of(design: &FenceDesign, i: usize) -> Line {
    let f = &design.fences[i];
    let b = f.angle_deg.to_radians();
    let (sb, cb) = b.sin_cos();
    match f.side {
        Side::Left => Line {
            anchor: Vec2::new(0.0, f.position),
            t: Vec2::new(sb, cb),
            n: Vec2::new(cb, -sb),
            len: f.length,
        },
        Side::Right => Line {
            anchor: Vec2::new(design.belt_width, f.position),
            t: Vec2::new(-sb, cb),
            n: Vec2::new(-cb, -sb),
            len: f.length,
        },
    }
}

/// The belt's geometry for the checks made at every step.
struct Belt<'a> {
    hull: &'a [Vec2],
    width: f64,
    lines: Vec<Line>,
    /// Length tolerance: 1e-9 of the part radius.
    eps: f64,
}

impl Belt<'_> {
    fn world(&self, cm: Vec2, th: f64) -> Vec<Vec2> {
        self.hull.iter().map(|h| cm + rot(*h, th)).collect()
    }

    /// Every hull vertex on the belt (`0 ≤ x ≤ W`) and on the part's side of every fence
    /// it lies along (`0 ≤ s ≤ L`: not through the fence). `stage` names the step.
    fn check(&self, cm: Vec2, th: f64, stage: &dyn Fn() -> String) -> Result<(), String> {
        let (sn, cs) = th.sin_cos();
        for (j, q) in self.hull.iter().enumerate() {
            let q = cm + rot_sc(*q, sn, cs);
            if q.x < -self.eps {
                return Err(format!(
                    "{}: hull vertex {j} crosses the left rail (x = {:.6})",
                    stage(),
                    q.x
                ));
            }
            if q.x > self.width + self.eps {
                return Err(format!(
                    "{}: hull vertex {j} crosses the right rail (x = {:.6}, W = {})",
                    stage(),
                    q.x,
                    self.width
                ));
            }
            for (k, l) in self.lines.iter().enumerate() {
                let s = l.s(q);
                if s >= self.eps && s <= l.len - self.eps && l.h(q) < -1e3 * self.eps {
                    // Through the fence only when the part's edge through `q` also crossed
                    // it: a vertex beyond the fence's line with the part on the other side.
                    return Err(format!(
                        "{}: hull vertex {j} crosses fence {} ({:.6} behind it, {:.6} along it)",
                        stage(),
                        k + 1,
                        -l.h(q),
                        s
                    ));
                }
            }
        }
        Ok(())
    }
}

/// Simulates `passes` passes of `design` for `part` (module docs), seeded by `seed`, at the
/// default step sizes.
///
/// # Errors
///
/// [`MechanicsError`] when the part cannot be sampled (a support region without the CM).
pub fn simulate_design(
    part: &Part,
    design: &FenceDesign,
    seed: u64,
    passes: usize,
    tol: &Tolerances,
) -> Result<SimEvidence, MechanicsError> {
    simulate_design_with(part, design, seed, passes, tol, &SimSteps::default())
}

/// [`simulate_design`] at the step sizes `steps`.
///
/// # Errors
///
/// As [`simulate_design`], and [`MechanicsError::InvalidParameter`] for a step that is not
/// finite and positive.
pub fn simulate_design_with(
    part: &Part,
    design: &FenceDesign,
    seed: u64,
    passes: usize,
    tol: &Tolerances,
    steps: &SimSteps,
) -> Result<SimEvidence, MechanicsError> {
    for (name, v) in [
        ("alignment step", steps.align),
        ("exit step", steps.exit),
        ("slide step", steps.slide),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(MechanicsError::InvalidParameter {
                name,
                requirement: "finite and positive",
                value: v,
            });
        }
    }
    let cm = part.center_of_mass();
    let poly: Vec<Vec2> = part.vertices().iter().map(|v| v - cm).collect();
    let sampler = SupportSampler::polygon(&poly, tol)?;
    let f = push_function(part, tol);
    // Whether corner tripods exist (a square's have the CM on an edge: none does), tried
    // once rather than by every pass's rejection sampler.
    let tripods = sampler
        .corner_tripod(&mut chunk_rng(seed, usize::MAX))
        .is_ok();
    let adversarial = adversarial_supports(&poly, part.hull(), tol);
    let belt = Belt {
        hull: part.hull(),
        width: design.belt_width,
        lines: (0..design.fences.len())
            .map(|i| line_of(design, i))
            .collect(),
        eps: 1e-9 * part.radius(),
    };
    let ctx = Ctx {
        part,
        design,
        sampler: &sampler,
        tripods,
        adversarial: &adversarial,
        f: &f,
        seed,
        tol,
        steps,
        belt: &belt,
    };
    let results: Vec<Pass> = (0..passes)
        .into_par_iter()
        .map(|i| one_pass(&ctx, i))
        .collect();
    let mut ev = SimEvidence {
        seed,
        passes,
        ..SimEvidence::default()
    };
    for r in results {
        if let Some(why) = r.failure {
            ev.failures += 1;
            ev.failure_kinds
                .entry(failure_kind(&why).to_string())
                .or_insert_with(|| (0, why.clone()))
                .0 += 1;
            if ev.first_failure.is_none() {
                ev.first_failure = Some(why);
            }
        }
        ev.max_travel_ratio = ev.max_travel_ratio.max(r.travel_ratio);
        ev.max_length_ratio = ev.max_length_ratio.max(r.length_ratio);
        ev.max_exit_turn_deg = ev.max_exit_turn_deg.max(r.exit_turn.to_degrees());
        ev.max_exit_turn_ratio = ev.max_exit_turn_ratio.max(r.exit_ratio);
        if r.adversarial {
            ev.adversarial_passes += 1;
            ev.max_exit_turn_ratio_adversarial =
                ev.max_exit_turn_ratio_adversarial.max(r.exit_ratio);
        }
    }
    Ok(ev)
}

/// Whether `q` lies inside the polygon `poly` (even-odd rule).
fn inside(poly: &[Vec2], q: Vec2) -> bool {
    let m = poly.len();
    let mut c = false;
    for k in 0..m {
        let (a, b) = (poly[k], poly[(k + 1) % m]);
        if (a.y > q.y) != (b.y > q.y) {
            let x = a.x + (q.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if q.x < x {
                c = !c;
            }
        }
    }
    c
}

/// The point of the part (polygon about the CM) on the ray from the CM along `dir`, just
/// inside where the ray first leaves the part.
fn rim_along(poly: &[Vec2], dir: Vec2) -> Option<Vec2> {
    let u = dir / dir.norm();
    let m = poly.len();
    let mut best = f64::INFINITY;
    for k in 0..m {
        let (a, b) = (poly[k], poly[(k + 1) % m]);
        let e = b - a;
        let den = cross(u, e);
        if den.abs() < 1e-300 {
            continue;
        }
        // u t = a + e s.
        let t = cross(a, e) / den;
        let s = cross(a, u) / den;
        if t > 0.0 && (0.0..=1.0).contains(&s) {
            best = best.min(t);
        }
    }
    let q = u * (best * (1.0 - 1e-3));
    (best.is_finite() && inside(poly, q)).then_some(q)
}

/// Adversarial supports concentrated near the part's rim where the tip pushes at the exit:
/// for every hull vertex, nearly all the weight just inside it (balanced about the CM by
/// one point on the opposite rim); for every hull edge, the weight at both its ends; for
/// every hull edge whose CM foot lies inside it, the weight at the foot.
fn adversarial_supports(poly: &[Vec2], hull: &[Vec2], tol: &Tolerances) -> Vec<Support> {
    let m = hull.len();
    let shrink = 1.0 - 1e-3;
    let mut out = Vec::new();
    let balanced = |pts: Vec<Vec2>, out: &mut Vec<Support>| {
        // Equal weights on `pts`, balanced through the CM by two points on the opposite rim,
        // 15° either side of the ray opposite their mean (two points, not one: a support on
        // one line through the CM is degenerate for the COR solver).
        let mean = pts.iter().fold(Vec2::zeros(), |a, p| a + p) / pts.len() as f64;
        if mean.norm() <= 1e-9 * hull.iter().map(|h| h.norm()).fold(0.0, f64::max) {
            return;
        }
        let g = 15f64.to_radians();
        let (Some(c1), Some(c2)) = (
            rim_along(poly, rot(-mean, g)),
            rim_along(poly, rot(-mean, -g)),
        ) else {
            return;
        };
        // w1 c1 + w2 c2 = −mean (the points of `pts` weigh 1 in all).
        let det = cross(c1, c2);
        if det.abs() < 1e-300 {
            return;
        }
        let w1 = cross(-mean, c2) / det;
        let w2 = cross(c1, -mean) / det;
        if !(w1 > 0.0 && w2 > 0.0) {
            return;
        }
        let k = pts.len() as f64;
        let mut w = vec![1.0 / k; pts.len()];
        w.extend([w1, w2]);
        let mut p = pts;
        p.extend([c1, c2]);
        if let Ok(s) = Support::new(p, w, tol) {
            out.push(s);
        }
    };
    for v in hull {
        if inside(poly, v * shrink) {
            balanced(vec![v * shrink], &mut out);
        }
    }
    for j in 0..m {
        let (a, b) = (hull[j] * shrink, hull[(j + 1) % m] * shrink);
        if inside(poly, a) && inside(poly, b) {
            balanced(vec![a, b], &mut out);
        }
    }
    for j in 0..m {
        let (p0, p1) = (hull[j], hull[(j + 1) % m]);
        let nu = angle::unit(edge_normal(hull, j));
        let foot = nu * nu.dot(&p0);
        if (p1 - p0).dot(&(foot - p0)) > 0.0 && (p0 - p1).dot(&(foot - p1)) > 0.0 {
            let q = foot * shrink;
            if inside(poly, q) {
                balanced(vec![q], &mut out);
            }
        }
    }
    out
}

struct Ctx<'a> {
    part: &'a Part,
    design: &'a FenceDesign,
    sampler: &'a SupportSampler,
    tripods: bool,
    adversarial: &'a [Support],
    f: &'a crate::mechanics::StepFunction,
    seed: u64,
    tol: &'a Tolerances,
    steps: &'a SimSteps,
    belt: &'a Belt<'a>,
}

fn one_pass(ctx: &Ctx, pass: usize) -> Pass {
    let mut out = Pass {
        failure: None,
        adversarial: false,
        travel_ratio: 0.0,
        length_ratio: 0.0,
        exit_turn: 0.0,
        exit_ratio: 0.0,
    };
    match run_pass(ctx, pass, &mut out) {
        Ok(()) => {}
        Err(why) => out.failure = Some(format!("pass {pass}: {why}")),
    }
    out
}

/// The outcome of an alignment in the world.
struct Aligned {
    cm: Vec2,
    theta: f64,
    travel: f64,
    /// The contact's largest distance along the fence.
    max_s: f64,
}

/// The quasi-static alignment against fence `k` in the world frame (fence fixed, belt
/// carrying the part along `+y`), from the first contact (`cm`, `theta`): each step turns
/// the part by at most `max_step` about the energy-minimizing COR of the support for the
/// contact's force (the same solver and predictor as
/// [`crate::mechanics::simulate::simulate`]), then moves it with the belt until it
/// touches the fence again. Every step checks that the contact lies on the fence
/// (`0 ≤ s ≤ L`) and the part on the belt ([`Belt::check`]).
fn align(
    belt: &Belt,
    k: usize,
    support: &Support,
    mut cm: Vec2,
    mut th: f64,
    max_step: f64,
    tol: &Tolerances,
) -> Result<Aligned, String> {
    let line = belt.lines[k];
    let hull = belt.hull;
    let m = hull.len();
    let n = line.n;
    // The fence's direction in the convention of `cor_from` (force = direction turned −90°).
    let d = Vec2::new(-n.y, n.x);
    let d_ang = d.y.atan2(d.x);
    let sin_b = -n.y;
    let scale = hull.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let eps = tol.length * scale;
    let stage = |what: &str| format!("fence {}: {what}", k + 1);
    let heights =
        |cm: Vec2, th: f64| -> Vec<f64> { hull.iter().map(|v| line.h(cm + rot(*v, th))).collect() };
    let sense_of = |j: usize, th: f64| -> f64 {
        let t = cross(rot(hull[j], th), n);
        if t > 0.0 {
            1.0
        } else if t < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    let hs = heights(cm, th);
    let dmin = hs.iter().copied().fold(f64::INFINITY, f64::min);
    let close: Vec<usize> = (0..m).filter(|&j| hs[j] <= dmin + eps).collect();
    let mut i;
    let sense;
    match close[..] {
        [j] => {
            i = j;
            sense = sense_of(j, th);
        }
        [j, l] => {
            let (e, f) = if (j + 1) % m == l { (j, l) } else { (l, j) };
            let (se, sf) = (sense_of(e, th), sense_of(f, th));
            if se * sf < 0.0 {
                // Already flush on a stable edge.
                return Ok(Aligned {
                    cm,
                    theta: th,
                    travel: 0.0,
                    max_s: f64::NEG_INFINITY,
                });
            }
            if sf < 0.0 || (se < 0.0 && sf <= 0.0) {
                i = f;
                sense = -1.0;
            } else {
                i = e;
                sense = 1.0;
            }
        }
        _ => return Err(stage("first contact on more than one edge")),
    }
    if sense == 0.0 {
        return Err(stage("met at an unstable equilibrium"));
    }
    let psi_of = |th: f64| angle::normalize((-n).y.atan2((-n).x) - th);
    let to_flush = |i: usize, sense: f64, th: f64| -> f64 {
        let e = if sense < 0.0 { i } else { (i + m - 1) % m };
        let nu = edge_normal(hull, e);
        let psi = psi_of(th);
        if sense < 0.0 {
            angle::normalize(nu - psi)
        } else {
            angle::normalize(psi - nu)
        }
    };
    let mut max_s = f64::NEG_INFINITY;
    let mut on_fence = |i: usize, cm: Vec2, th: f64| -> Result<(), String> {
        let s = line.s(cm + rot(hull[i], th));
        max_s = max_s.max(s);
        if !(s >= -belt.eps && s <= line.len + belt.eps) {
            return Err(stage(&format!(
                "the contact leaves the fence during the alignment ({s:.6} along it, outside 0..{:.6})",
                line.len
            )));
        }
        Ok(())
    };
    let mut left_flush = to_flush(i, sense, th);
    let mut travel = 0.0;
    let mut prev: Option<(Vec2, f64)> = None;
    let mut start: Option<Vec2> = None;
    let budget = ((2.0 * TAU / max_step).ceil() as usize).saturating_mul(2) + 4 * m + 16;
    for _ in 0..budget {
        let dth = max_step.min(left_flush.max(0.0));
        let reached = dth >= left_flush;
        if dth > 0.0 {
            let sol = cor_from(support, hull[i], d_ang - th, start, tol)
                .map_err(|e| stage(&format!("alignment COR: {e}")))?;
            let Some(r) = sol.cor else {
                return Err(stage("a contact force without torque during the alignment"));
            };
            start = Some(r);
            let r_use = match prev {
                Some((rp, hp)) => r + (r - rp) * (0.5 * dth / hp),
                None => r,
            };
            prev = Some((r, dth));
            let pc = cm + rot(r_use, th);
            cm = pc + rot(cm - pc, sense * dth);
            th += sense * dth;
            // The belt carries the part until it touches the fence again.
            let (sn, cs) = th.sin_cos();
            let h = hull
                .iter()
                .map(|v| line.h(cm + rot_sc(*v, sn, cs)))
                .fold(f64::INFINITY, f64::min);
            let dt = h / sin_b;
            cm.y += dt;
            travel += dt;
            on_fence(i, cm, th)?;
            belt.check(cm, th, &|| stage("alignment"))?;
        }
        if reached {
            let next = if sense < 0.0 {
                (i + 1) % m
            } else {
                (i + m - 1) % m
            };
            if sense_of(next, th) * sense > 0.0 {
                i = next;
                on_fence(i, cm, th)?;
                left_flush = to_flush(i, sense, th);
                prev = None;
                start = None;
                continue;
            }
            return Ok(Aligned {
                cm,
                theta: th,
                travel,
                max_s,
            });
        }
        left_flush -= dth;
    }
    Err(stage("the alignment reached no stable edge"))
}

fn run_pass(ctx: &Ctx, pass: usize, out: &mut Pass) -> Result<(), String> {
    let (part, design, tol, f, belt) = (ctx.part, ctx.design, ctx.tol, ctx.f, ctx.belt);
    let mut rng = chunk_rng(ctx.seed, pass);
    let hull = part.hull();
    let m = hull.len();
    let a = part.radius();
    // Supports: uniform tripods (half the passes), corner supports (a quarter), adversarial
    // supports near the rim (a quarter, each in turn).
    let support = match pass % 4 {
        3 if !ctx.adversarial.is_empty() => {
            out.adversarial = true;
            Ok(ctx.adversarial[(pass / 4) % ctx.adversarial.len()].clone())
        }
        1 | 3 if ctx.tripods => ctx.sampler.corner_tripod(&mut rng),
        1 | 3 => ctx
            .sampler
            .corner_k_point(&mut rng, 4)
            .or_else(|_| ctx.sampler.k_point(&mut rng, 6)),
        _ => ctx.sampler.tripod(&mut rng),
    }
    .map_err(|e| e.to_string())?;
    let sm = design.start_margin_deg.to_radians();
    let first = &design.fences[0];
    let phi1 = first.push_angle_deg.to_radians();
    // Draw θ₀ until the first contact is at least the start margin from a breakpoint.
    let mut theta = 0.0;
    for _ in 0..1000 {
        theta = rng.random_range(0.0..TAU);
        let psi = phi1 + PI - theta;
        let near = f
            .breakpoints()
            .any(|b| angle::diff(psi, b).abs() < sm.max(tol.angle));
        if !near {
            break;
        }
    }
    // Lane position: every point of the part inside the lane.
    let (minx, maxx) = hull
        .iter()
        .map(|h| rot(*h, theta).x)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    let (x0, x1) = design.entry;
    let lo = x0 - minx;
    let hi = x1 - maxx;
    if hi < lo {
        return Err(format!(
            "the part does not fit the lane at θ = {:.3}°",
            theta.to_degrees()
        ));
    }
    let mut cm_x = if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    };
    // The part's lowest y does not matter: it moves along +y until it touches.
    let mut cm_y_floor = f64::NEG_INFINITY;
    let n = design.fences.len();
    for i in 0..n {
        let fence = &design.fences[i];
        let line = belt.lines[i];
        let beta = fence.angle_deg.to_radians();
        let phi = fence.push_angle_deg.to_radians();
        let stage = |what: &str| format!("fence {}: {what}", i + 1);
        // First contact: slide the part along +y until min n·(q − anchor) = 0.
        let heights: Vec<f64> = hull.iter().map(|h| line.n.dot(&rot(*h, theta))).collect();
        let (j, mh) = heights
            .iter()
            .enumerate()
            .fold(
                (0, f64::INFINITY),
                |(bj, bh), (j, &h)| if h < bh { (j, h) } else { (bj, bh) },
            );
        // n·(cm − anchor) = −mh with cm = (cm_x, y): n.x (cm_x − ax) + n.y (y − ay) = −mh.
        let y = line.anchor.y + (-mh - line.n.x * (cm_x - line.anchor.x)) / line.n.y;
        if y < cm_y_floor - belt.eps {
            return Err(stage(&format!(
                "the part would have to move upstream to touch it (it is not upstream of \
                 the fence when it leaves the previous one: CM at y = {cm_y_floor:.6}, \
                 touching at y = {y:.6})"
            )));
        }
        let cm = Vec2::new(cm_x, y);
        let s_first = line.s(cm + rot(hull[j], theta));
        if !(s_first >= -belt.eps && s_first <= line.len + belt.eps) {
            return Err(stage(&format!(
                "the first contact misses the fence ({s_first:.6} along it, outside 0..{:.6})",
                line.len
            )));
        }
        belt.check(cm, theta, &|| stage("first contact"))?;
        // Alignment.
        let psi = angle::normalize(phi + PI - theta);
        let expected = match f.locate(psi, tol.angle) {
            StepOutcome::Inside(k) => angle::normalize(f.steps[k].result),
            StepOutcome::Breakpoint(_) => return Err(stage("met at a breakpoint")),
        };
        let al = align(belt, i, &support, cm, theta, ctx.steps.align, tol)?;
        let theta_end = al.theta;
        let psi_end = angle::normalize(phi + PI - theta_end);
        if angle::diff(psi_end, expected).abs() > 1e-6 {
            return Err(stage(&format!(
                "ended on normal {:.4}°, the push function says {:.4}°",
                psi_end.to_degrees(),
                expected.to_degrees()
            )));
        }
        if fence.guaranteed_distance > 0.0 {
            out.travel_ratio = out.travel_ratio.max(al.travel / fence.guaranteed_distance);
        } else if al.travel > 1e-9 * a {
            return Err(stage(&format!(
                "travel {} with a zero guarantee",
                al.travel
            )));
        }
        // Flush: the CM's foot F on the fence, between its anchor and its tip.
        let edge = edge_of_normal(part, expected, 1e-6)
            .ok_or_else(|| stage(&format!("no hull edge with normal {expected}")))?;
        let nu_v = angle::unit(edge_normal(hull, edge));
        let (p0, p1) = (hull[edge], hull[(edge + 1) % m]);
        let foot = nu_v * nu_v.dot(&p0);
        let a_pt = match fence.side {
            Side::Left => p1,
            Side::Right => p0,
        };
        let len_fa = (a_pt - foot).norm();
        let dir = (a_pt - foot) / len_fa;
        let mut cm = al.cm;
        let s_foot = line.s(cm + rot(foot, theta_end));
        out.length_ratio = out
            .length_ratio
            .max(s_first.max(al.max_s).max(s_foot) / line.len);
        if s_foot > line.len + belt.eps {
            return Err(stage(&format!(
                "flush with the CM's foot past the tip ({s_foot:.6} along it, the tip at {:.6}): \
                 the contact leaves the fence before the part is aligned",
                line.len
            )));
        }
        if s_foot < -belt.eps {
            return Err(stage(&format!(
                "flush with the CM's foot behind the anchor ({s_foot:.6} along it)"
            )));
        }
        // Slide: the part translates along the fence until the exit's start point (a
        // fraction `start` of the way from F to the trailing end A) is at the tip.
        let start = if pass % 3 == 0 {
            1e-4
        } else {
            rng.random_range(1e-4..1e-2)
        };
        let c0 = foot + dir * (start * len_fa);
        let dist = line.len - line.s(cm + rot(c0, theta_end));
        if dist < -belt.eps {
            return Err(stage("the exit point is past the tip when flush"));
        }
        // The slide is a translation along a straight line, so each vertex's `x` and its
        // place against every fence change linearly: checks at the steps' ends cover it,
        // and a few hundred steps do on a fence many radii long.
        let k_slide = ((dist.max(0.0) / (ctx.steps.slide * a)).ceil() as usize)
            .min((MAX_SLIDE_STEPS as f64 * ctx.steps.slide / SLIDE_STEP).ceil() as usize);
        for _ in 0..k_slide {
            cm += line.t * (dist / k_slide as f64);
            belt.check(cm, theta_end, &|| stage("slide"))?;
        }
        // Exit, the part's geometry checked at every step.
        let tip = line.anchor + line.t * line.len;
        let mut exit_err: Option<String> = None;
        let mut first_step = true;
        let ex = simulate_exit_observed(
            hull,
            &support,
            edge,
            fence.side,
            beta,
            start,
            ctx.steps.exit,
            tol,
            &mut |turned, rel| {
                if exit_err.is_some() {
                    return;
                }
                let c = tip + rel;
                let th = theta_end + turned;
                if std::mem::take(&mut first_step) && (c - cm).norm() > 1e-6 * a {
                    exit_err = Some(stage(&format!(
                        "the exit starts {:.3e} from where the slide ends",
                        (c - cm).norm()
                    )));
                    return;
                }
                if let Err(e) = belt.check(c, th, &|| stage("exit")) {
                    exit_err = Some(e);
                }
            },
        )
        .map_err(|e| stage(&format!("exit simulator: {e}")))?;
        if let Some(e) = exit_err {
            return Err(e);
        }
        let bound = exit_turn_bound(beta);
        if ex.turn < -1e-9 {
            return Err(stage(&format!(
                "exit turn {:.4}° against the rail's sense",
                ex.turn.to_degrees()
            )));
        }
        if ex.caught {
            return Err(stage("the tip catches the next edge"));
        }
        out.exit_turn = out.exit_turn.max(ex.turn);
        out.exit_ratio = out.exit_ratio.max(ex.turn / bound);
        if ex.turn >= bound {
            return Err(stage(&format!(
                "exit turn {:.4}° beyond its bound {:.4}°",
                ex.turn.to_degrees(),
                bound.to_degrees()
            )));
        }
        if i + 1 == n {
            let per = design.period_deg.to_radians();
            let fin = design
                .final_orientations_deg
                .first()
                .map(|d| d.to_radians())
                .unwrap_or(0.0);
            // A near-symmetric part's finals are one to within the stated slack.
            let within = 1e-6 + design.symmetry_slack_deg.to_radians();
            let d = (theta_end - fin).rem_euclid(per);
            if d.min(per - d) > within {
                return Err(format!(
                    "ended at {:.4}°, the design says {:.4}° modulo {:.4}°",
                    angle::normalize(theta_end).to_degrees(),
                    fin.to_degrees(),
                    design.period_deg
                ));
            }
            break;
        }
        // Hand-over: the part as it leaves the tip, carried along +y to the next fence. It
        // must not meet this fence again on the way: no hull vertex reaches the fence's
        // segment, and the tip's path relative to the part (−y from the tip) misses the
        // part.
        theta = theta_end + ex.turn * fence.side.exit_sense();
        let cm_free = tip + ex.cm_from_tip;
        let world = belt.world(cm_free, theta);
        let (sb, cb) = beta.sin_cos();
        for (j, q) in world.iter().enumerate() {
            let (s, h) = (line.s(*q), line.h(*q));
            let s_hit = s + h * cb / sb;
            if h >= -belt.eps && s_hit >= belt.eps && s_hit < line.len - 1e3 * belt.eps {
                return Err(stage(&format!(
                    "after leaving the tip, hull vertex {j} meets the fence again \
                     ({s_hit:.6} along it)"
                )));
            }
        }
        for k in 0..m {
            let (u, v) = (world[k], world[(k + 1) % m]);
            if (u.x - tip.x) * (v.x - tip.x) < 0.0 {
                let y = u.y + (tip.x - u.x) / (v.x - u.x) * (v.y - u.y);
                if y < tip.y - 1e3 * belt.eps {
                    return Err(stage(&format!(
                        "after leaving the tip, the tip meets hull edge {k}"
                    )));
                }
            }
        }
        cm_x = cm_free.x;
        cm_y_floor = cm_free.y;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::simulate::{simulate_part, SimOptions};

    fn rect() -> Part {
        let v = [(0.0, 0.0), (60.0, 0.0), (60.0, 25.0), (0.0, 25.0)];
        crate::geometry::polygon::test_part("rect", &v, &Tolerances::default())
    }

    /// The belt-frame alignment stepper against the library's quasi-static simulator
    /// ([`simulate_part`], paper frame) from the same start, both rails, random tripods:
    /// the same rotation and the same belt travel (to 1e-7 relative: the stepper works in
    /// world coordinates hundreds of millimetres from the origin).
    #[test]
    fn the_belt_stepper_is_the_quasi_static_simulator() {
        let p = rect();
        let tol = Tolerances::default();
        let poly: Vec<Vec2> = p
            .vertices()
            .iter()
            .map(|v| v - p.center_of_mass())
            .collect();
        let sampler = SupportSampler::polygon(&poly, &tol).unwrap();
        let mut compared = 0;
        for (k, side) in [Side::Left, Side::Right].into_iter().enumerate() {
            for beta_deg in [20.0f64, 40.0] {
                let beta = beta_deg.to_radians();
                let (sb, cb) = beta.sin_cos();
                let w = 2000.0;
                let line = match side {
                    Side::Left => Line {
                        anchor: Vec2::new(0.0, 0.0),
                        t: Vec2::new(sb, cb),
                        n: Vec2::new(cb, -sb),
                        len: 1e4,
                    },
                    Side::Right => Line {
                        anchor: Vec2::new(w, 0.0),
                        t: Vec2::new(-sb, cb),
                        n: Vec2::new(-cb, -sb),
                        len: 1e4,
                    },
                };
                let belt = Belt {
                    hull: p.hull(),
                    width: w,
                    lines: vec![line],
                    eps: 1e-9 * p.radius(),
                };
                let phi = side.push_angle(beta);
                let alpha = side.alpha(beta);
                for i in 0..20 {
                    let mut rng = chunk_rng(3, 100 * k + i);
                    let s = sampler.tripod(&mut rng).unwrap();
                    let theta: f64 = rng.random_range(0.0..TAU);
                    // Touching the fence well inside it, far from both rails.
                    let mid = line.anchor + line.t * 600.0;
                    let mh = p
                        .hull()
                        .iter()
                        .map(|h| line.n.dot(&rot(*h, theta)))
                        .fold(f64::INFINITY, f64::min);
                    let cm = mid - line.n * mh;
                    let psi = angle::normalize(phi + PI - theta);
                    let opts = SimOptions {
                        max_step: ALIGN_STEP,
                        record: false,
                    };
                    let Ok(want) = simulate_part(p.hull(), &s, psi, alpha, &opts, &tol) else {
                        continue;
                    };
                    let got = align(&belt, 0, &s, cm, theta, ALIGN_STEP, &tol).unwrap();
                    assert!(
                        (got.theta - theta - want.rotation).abs() < 1e-9,
                        "rotation {} vs {}",
                        got.theta - theta,
                        want.rotation
                    );
                    assert!(
                        (got.travel - want.advance).abs() <= 1e-7 * want.advance.max(1.0),
                        "travel {} vs {}",
                        got.travel,
                        want.advance
                    );
                    compared += 1;
                }
            }
        }
        assert!(compared >= 60, "{compared} compared");
    }

    #[test]
    fn failure_kinds_name_the_geometry() {
        assert_eq!(
            failure_kind(
                "pass 1: fence 1: alignment: hull vertex 3 crosses the left rail (x = -1)"
            ),
            "left rail"
        );
        assert_eq!(
            failure_kind("pass 1: fence 2: the contact leaves the fence during the alignment"),
            "contact off the fence"
        );
        assert_eq!(
            failure_kind("pass 1: ended at 3°, the design says 0°"),
            "orientation"
        );
    }
}
