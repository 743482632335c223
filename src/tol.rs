//! Numeric tolerances: the only home of epsilons in the crate.
//!
//! Length tolerances are *relative*: multiply by a length scale of the problem (a part's
//! circumscribed radius, a disk radius `a`). Angle tolerances are absolute radians.

/// The tolerances every computation takes explicitly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative length tolerance (times the problem's length scale): two points closer than
    /// this are the same point. Default `1e-9`, well above f64 round-off on centroid-centred
    /// coordinates and far below any manufacturing tolerance.
    pub length: f64,
    /// Absolute angle tolerance in radians: two angles closer than this are the same angle.
    /// Default `1e-9`.
    pub angle: f64,
    /// Relative area tolerance (times the squared length scale) below which three points are
    /// collinear and a polygon has no area. Default `1e-12`.
    pub collinear_area: f64,
    /// Relative tolerance on the residual of iterative solvers (Newton, bisection),
    /// default `1e-12`.
    pub solver: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Self {
            length: 1e-9,
            angle: 1e-9,
            collinear_area: 1e-12,
            solver: 1e-12,
        }
    }
}

/// Iteration cap of the bracketed root searches and golden-section refinements of the COR
/// locus (bisection-like methods halve the bracket at least every other step, so 200 steps
/// reach f64 resolution from any bracket).
pub(crate) const MAX_ROOT_ITERATIONS: usize = 200;

/// Iteration cap of the safeguarded Newton method for the energy-minimizing COR. Newton
/// converges quadratically near the minimum; 100 steps leave room for the damped phase from a
/// poor start.
pub const MAX_NEWTON_ITERATIONS: usize = 100;

/// Relative slack (times the disk radius `a`) added to a COR-locus polyline's own sagitta
/// before a sampled COR counts as outside the boundary: covers the root-search and Newton
/// tolerances (`solver`), far below any physical effect. Default `1e-7`.
pub(crate) const LOCUS_OUTSIDE_SLACK: f64 = 1e-7;

/// Stationarity threshold of the energy-minimizing COR: Newton has converged when its step
/// is below `solver · scale` and `|L ∇E| = |∇d + E e|` (dimensionless, of order 1 far from
/// the minimum) is below this. Default `1e-7`: quadratic convergence takes it to round-off
/// one step later, while a stall at a kink leaves it of order 1.
pub(crate) const COR_STATIONARITY: f64 = 1e-7;

/// Relative distance (times the support's scale) within which a Newton iterate is "at" a
/// support point's kink, where the Hessian blows up; the iterate then leaves along the
/// point's steepest-descent direction. Default `1e-9`.
pub(crate) const COR_KINK_RADIUS: f64 = 1e-9;

/// Relative floor (times the sum of the eigenvalues' magnitudes) under the absolute
/// eigenvalues of the saddle-free Newton Hessian of the energy-minimizing COR, default
/// `1e-12`: keeps the step finite where one curvature vanishes (every support point
/// collinear with the iterate) while leaving any resolvable curvature untouched, about
/// 10⁴ ulp.
pub(crate) const COR_EIGENVALUE_FLOOR: f64 = 1e-12;

/// Sufficient-decrease constant of the Armijo line search of the energy-minimizing COR
/// (dimensionless, times the directional derivative), default `1e-4`, the customary value:
/// any real decrease is accepted, only a rise (or a stall) backtracks.
pub(crate) const ARMIJO_DECREASE: f64 = 1e-4;

/// Halvings of a backtracking line search or of a kink-escape ray before it gives up
/// (dimensionless): 60 halvings shrink a step by 2⁻⁶⁰ ≈ 10⁻¹⁸, below f64 resolution.
pub(crate) const HALVING_STEPS: usize = 60;

/// Relative distance (times the support's scale) beyond which Newton iterates of the
/// energy-minimizing COR have run off to infinity; a further `scale² / (k · tol.length)`
/// is added, the COR distance of the smallest lever a rotation can have. Default `1e6`:
/// a valid support's locus is bounded, so only a degenerate support gets there.
pub(crate) const COR_RUNAWAY_RATIO: f64 = 1e6;

/// Largest turning angle (radians) between consecutive chords of the preliminary COR-locus
/// polyline before its intervals are bisected, default `0.05` (a chord's sagitta is then
/// below 1/160 of its length; the final polyline is re-spaced by turning and arc length
/// anyway, so this only has to resolve where the turning is).
pub(crate) const LOCUS_TURN: f64 = 0.05;

/// Bisection passes of the preliminary COR-locus polyline (each can double the resolution
/// where the boundary turns sharply).
pub(crate) const LOCUS_REFINE_PASSES: usize = 24;
/// Smallest accepted ratio `area / scale²` of a part, where `scale` is the diagonal of the
/// vertices' bounding box. Below it a polygon is a sliver with no usable area (a 100 mm part
/// would need less than 10⁻⁴ mm² of area): its CM and stable edges are ill-conditioned, and
/// validation rejects it. Relative, so it does not depend on the part's units.
pub const MIN_AREA_RATIO: f64 = 1e-8;

/// Smallest depth of a potential well, relative to the part's circumscribed radius `a`: a
/// local minimum of the radius or width function that lies less than
/// `MIN_WELL_DEPTH_RATIO · a` below a neighbouring maximum is no stable orientation (the
/// pair is merged away). 10⁻⁶ · a is 30 nm on a 30 mm part, far below any real part's
/// flatness, and it keeps every remaining well at least about 10⁻³ rad wide (a well of
/// angular width `θ` is about `ρ θ²/2` deep), so the step functions carry no steps that
/// no physical push could resolve. The exception is a part with rotational symmetry of
/// order `k` whose wells are all that shallow (a regular polygon of more than about 2,200
/// sides): merging them one by one would leave one arbitrary well, so wells go with their
/// images and the last one of each turn of `2π/k` stays (`geometry::stable`); the
/// knife-edge check refuses to plan on such wells.
pub const MIN_WELL_DEPTH_RATIO: f64 = 1e-6;

/// How many angle tolerances ([`Tolerances::angle`]) a push start must lie from every edge
/// normal and from its support vertex's direction for
/// [`crate::mechanics::align::AdvanceTable`] to look its bound up; nearer starts, where
/// the contact walk's tolerance-based decisions (a flush edge, an unstable equilibrium)
/// apply, go to the walk itself.
pub(crate) const ADVANCE_TABLE_GUARD: f64 = 8.0;

/// Relative bound on the round-off of the exact fence-advance bound's closed form, as a
/// multiple of the sum of the magnitudes of its terms (dimensionless, times that sum):
/// `32 ε`, with `ε` the f64 machine epsilon, covers the few operations per term (a `tan`,
/// a `ln`, products and a quotient, each within an ulp or two) with room to spare.
pub(crate) const ADVANCE_ROUND_OFF: f64 = 32.0 * f64::EPSILON;

/// Absolute convergence threshold of the Newton iteration for Gauss–Legendre nodes on
/// `[−1, 1]`, default `1e-16`: below half an ulp of the nodes' magnitude, so Newton stops
/// only when it no longer moves (the iteration cap ends it otherwise).
pub(crate) const GAUSS_LEGENDRE_NODE: f64 = 1e-16;

/// Relative margin (times the larger of `a` and `r_tip`, and at least times `a`) of the first
/// upper bracket of the equation 36 root search beyond the disk, default `1e-3`: the root
/// is at most `max(a, r_tip)` from the CM, so the first bracket usually holds, and the
/// bracket doubles otherwise.
pub(crate) const LOCUS_BRACKET_MARGIN: f64 = 1e-3;

/// Relative half-width (times the hinted radius) of the bracket tried first when an
/// equation 36 root is sought at the midpoint of two neighbouring boundary points while
/// the preliminary COR-locus polyline is refined, default `1e-2`: the chords are short, so
/// the midpoint radius is within a percent; a bracket that fails falls back to the full
/// search, so the value only affects speed.
pub(crate) const LOCUS_HINT_MIDPOINT: f64 = 1e-2;

/// Relative half-width (times the hinted radius) of the first bracket when the final
/// COR-locus polyline is resampled from the preliminary one, default `1e-4`: the hint is
/// interpolated along a refined polyline, so it is much closer than at refinement; a
/// bracket that fails falls back to the full search, so the value only affects speed.
pub(crate) const LOCUS_HINT_RESAMPLE: f64 = 1e-4;

/// Relative shortfall (times the requested total rotation) below which a simulation that
/// ran out of steps counts as not having turned far enough, default `1e-12`: the steps
/// sum to the total up to round-off of the summation, far below this.
pub(crate) const SIMULATION_ROTATION_SHORTFALL: f64 = 1e-12;

/// Relative change of the simulated advance (times the advance) allowed when the
/// simulation step is halved from 1/200 of the rotation, default `1e-4`: the step error is
/// second order, and 10⁻⁴ is far below the distances' physical uncertainty (also
/// `mechanics::simulate::STEP_TOLERANCE`).
pub const SIMULATION_STEP: f64 = 1e-4;

// Rendering, I/O and command-line tolerances.

/// Floor of a plot's axis extent (absolute, in the plotted quantity's units: lengths or
/// radians): the largest value of a series is at least this before it scales an axis, so an
/// all-zero series draws flat instead of dividing by zero. `1e-12`, far below any extent worth
/// drawing.
pub(crate) const PLOT_EXTENT_FLOOR: f64 = 1e-12;

/// Relative tolerance (times the tick spacing) within which an axis tick sits at zero and is
/// left out, the axis itself standing there. `1e-12`: accumulated tick positions drift from
/// multiples of the spacing by round-off only, far less than this.
pub(crate) const TICK_AT_ZERO: f64 = 1e-12;

/// Absolute angle tolerance in degrees for comparing a strategy file's stated final
/// orientation and period with the replay's: the files keep 9 decimals (5·10⁻¹⁰ °
/// rounding), and `1e-6` ° leaves room for the replay's own round-off while still
/// catching any edit of the stated angles in their first six decimals.
pub const STATED_ANGLE_TOLERANCE_DEG: f64 = 1e-6;

/// Largest magnitude of a DXF polyline bulge (`tan(θ/4)`, dimensionless) read as a
/// straight segment: `1e-12`. Such an arc's sagitta is below `10⁻¹²` of its chord (under
/// a picometre on a metre-long edge), while its centre lies `1/(4·bulge)` chords away, so
/// flattening it would only add round-off; a bulge of `1e-300` would put the centre beyond
/// f64's range.
pub(crate) const STRAIGHT_BULGE: f64 = 1e-12;

// Verification.

/// Absolute tolerance for comparing a strategy file's stated start coverage (a fraction of
/// a turn) with the recomputed one, default `1e-6`: both come from the same breakpoints,
/// to round-off (about `1e-15`), and the files keep 9 decimals; `1e-6` (0.00036° of a
/// turn) still catches any edit in the fraction's first six decimals.
pub const STATED_FRACTION_TOLERANCE: f64 = 1e-6;

/// Relative tolerance (times the larger magnitude) for comparing a strategy file's stated
/// guaranteed distances with the ones `pushplan verify` recomputes, default `1e-6`. The
/// planners cost steps from lookup tables and verification from the direct distances (the
/// push contact walk, the squeeze width over the hull), which agree to round-off (about
/// `1e-12` relative); the files keep 9 decimals. `1e-6` leaves room for both and still
/// catches any edit in a distance's first six significant digits.
pub const STATED_DISTANCE_RELATIVE: f64 = 1e-6;

/// Relative floor (times the part's circumscribed radius `a`) under the tolerance of
/// [`STATED_DISTANCE_RELATIVE`], default `1e-8`, for distances near zero (a step that
/// barely turns the part), where a relative tolerance vanishes: it covers the files'
/// rounding to 9 decimals (`5·10⁻¹⁰` units) for any part of radius `a ≥ 0.05` units, and
/// is 0.3 nm on a 30 mm part, far below any edit worth making.
pub const STATED_DISTANCE_FLOOR: f64 = 1e-8;
// Part validation.

/// Smallest accepted size of a part (the diagonal of its vertices' bounding box), absolute,
/// in the file's own units: `1e-50`. Validation itself is scale-free (it scales the
/// vertices by a power of two), but the planners work in the file's units and multiply
/// lengths (squared lengths, areas, products with tolerances), which underflow into the
/// subnormal range (below `2.2e-308`, where relative precision is lost) for tiny parts: an
/// L-bracket scaled to `1e-120` gets a `-inf` push distance, a square of `1e-150` the wrong
/// symmetry order, while both plan correctly at `1e-100`. `1e-50` leaves fifty orders of
/// magnitude of margin.
pub const MIN_PART_SIZE: f64 = 1e-50;

/// Largest accepted size of a part (the diagonal of its vertices' bounding box), absolute,
/// in the file's own units: `1e50`, the mirror of [`MIN_PART_SIZE`]. Squared lengths
/// overflow for large parts: a square of `1e150` and an L-bracket of `1e120` never finish
/// planning, while both plan correctly at `1e100`.
pub const MAX_PART_SIZE: f64 = 1e50;

// Planning options.

/// Smallest start margin (radians, absolute) a plan's first step may cover: `10⁻⁶` rad
/// (5.7·10⁻⁵°). The guaranteed distance of the first step grows without bound as the
/// margin shrinks, and below about a thousand angle tolerances ([`Tolerances::angle`]) the
/// starts it covers are no longer told from the breakpoint in f64 (a start `10⁻¹⁵` rad from
/// a breakpoint is the breakpoint), so no honest finite distance can be stated.
pub const MIN_START_MARGIN: f64 = 1e-6;

// Default planning options (also the fence designer's).

/// Default angle tolerance of a fence or jaw as set (radians): 0.5°, a fence or jaw set with
/// an ordinary protractor or indexing plate (a fixture is set to a fraction of a degree,
/// never to a thousandth). The default of `PlanOptions::angle_tolerance` and of
/// `fences::DesignOptions::angle_tolerance`.
pub const DEFAULT_ANGLE_TOLERANCE: f64 = 0.5 * std::f64::consts::PI / 180.0;

/// Default start margin of a plan's first step (radians): 1° (0.01745 rad), well inside any
/// real part's orientation uncertainty, and where the bound for a push is still finite and
/// moderate. The default of `PlanOptions::start_margin` and of
/// `fences::DesignOptions::start_margin`.
pub const DEFAULT_START_MARGIN: f64 = std::f64::consts::PI / 180.0;

// Fence design and the belt simulation (`fences`).

/// Slack (degrees) of comparisons of fence angles with their limits: a design file's
/// limits against a belt's, a fence's angle against the file's limits, one range of
/// fence angles inside another. The values went through a decimal round trip.
pub(crate) const FENCE_ANGLE_LIMIT_SLACK_DEG: f64 = 1e-9;

/// Relative shortfall of an entry lane below the part's diameter that still counts as a
/// fit: `lane ≥ D (1 − 1e-12)`.
pub(crate) const LANE_FIT_RELATIVE: f64 = 1e-12;

/// A fence's length is rounded up to a multiple of this many part radii, so that a file's
/// rounded value still covers it.
pub(crate) const FENCE_LENGTH_QUANTUM: f64 = 1e-9;

/// Relative difference above which a fence's tail end angle counts as later than the
/// design's tail end (a tail that ends early, `fences::replay::replay_tail`).
pub(crate) const TAIL_END_MATCH_RELATIVE: f64 = 1e-9;

/// Radians within which a resting normal or an orientation matches the push function's
/// or a hull edge's (the search's, the replay's and the belt simulation's matches, on top
/// of a near-symmetric part's slack).
pub(crate) const FENCE_NORMAL_MATCH: f64 = 1e-6;

/// Relative width at which the bisection for the smallest belt width that fits a design
/// stops.
pub(crate) const BELT_WIDTH_BISECTION_RELATIVE: f64 = 1e-4;

/// Radians within which two orientations (or results, modulo the period) of a fence design
/// are one.
pub(crate) const FENCE_ORIENTATION_DEDUP: f64 = 1e-9;

/// Two critical fence angles closer than this (radians) are one: the classes between them
/// are empty ([`crate::fences::search`]).
pub(crate) const FENCE_CRITICAL_DEDUP: f64 = 1e-12;

/// How far inside a class of fence angles (degrees, at most a quarter of the class) the
/// layout tries its ends: a fence there clears the margin by about as much.
pub(crate) const FENCE_CELL_INSET_DEG: f64 = 0.25;

/// The widest spacing (degrees) of the fence angles the layout tries inside a class: the
/// outcome is the class's everywhere in it, the belt's length and fit are not.
pub(crate) const FENCE_CANDIDATE_SPACING_DEG: f64 = 2.5;

/// The belt simulation's length tolerance, in part radii: positions within it of a rail,
/// a fence or its ends count as on them, and a belt travel or a support's mean within it
/// counts as zero.
pub(crate) const BELT_SIM_LENGTH: f64 = 1e-9;

/// How far beyond a fence's line (in [`BELT_SIM_LENGTH`]s) a hull vertex must be to count
/// as through it, and how far short of the tip a vertex or the tip's path may meet the
/// fence or the part after the exit.
pub(crate) const BELT_SIM_CROSSING_FACTOR: f64 = 1e3;

/// Where the simulated exit starts, as a fraction of the way from the CM's foot to the
/// flush edge's trailing end: every third pass at the smallest, [`EXIT_START_FRACTION_MIN`],
/// the others uniform up to [`EXIT_START_FRACTION_MAX`].
pub(crate) const EXIT_START_FRACTION_MIN: f64 = 1e-4;

/// The smallest start fraction of the exit that continues a tail (the contact at or next to
/// the CM's foot when the tail ends): far below the exit start gap allowed.
pub(crate) const EXIT_START_AFTER_TAIL_MIN: f64 = 1e-12;

/// The largest start fraction of a simulated exit ([`EXIT_START_FRACTION_MIN`]).
pub(crate) const EXIT_START_FRACTION_MAX: f64 = 1e-2;

/// Part radii by which the simulated exit may start away from where the slide ends.
pub(crate) const EXIT_START_GAP: f64 = 1e-6;

/// Radians of exit turn against the rail's sense that the belt simulation lets pass as
/// round-off.
pub(crate) const EXIT_TURN_SENSE_SLACK: f64 = 1e-9;

/// Magnitudes below which a quantity is not divided by (a determinant, a cross product, a
/// COR's distance): far below anything a valid part gives (its size is at least
/// [`MIN_PART_SIZE`]), just above the subnormal range (below `2.2e-308`).
pub(crate) const DIVISION_FLOOR: f64 = 1e-300;

/// How far inside the part's rim the adversarial supports of the belt simulation sit, as a
/// fraction of the distance from the CM.
pub(crate) const SUPPORT_RIM_INSET: f64 = 1e-3;

/// The exit simulator's tip meets the edge's line only when the edge's normal has more than
/// this component along the tip's motion (the tail simulator's tail likewise).
pub(crate) const EXIT_MEET_DENOMINATOR: f64 = 1e-15;

/// An edge whose normal has less than this component along the belt's motion is parallel
/// to it: at the exit the tip slides to the trailing end without pushing.
pub(crate) const EXIT_PARALLEL_EDGE: f64 = 1e-9;

/// A torque about the CM below this many length tolerances times the part's size counts as
/// zero at the exit and on a tail (the contact at the CM's foot).
pub(crate) const EXIT_TORQUE_FACTOR: f64 = 1e-3;

/// Part sizes by which the exit simulator nudges the contact off the CM's foot.
pub(crate) const EXIT_FOOT_NUDGE: f64 = 1e-9;

/// Smallest rotation step (radians) of the exit and tail simulators before they give up
/// halving.
pub(crate) const EXIT_MIN_STEP: f64 = 1e-12;

/// Relative width (of the step) at which the exit simulator's bisection for the release
/// stops (the tail simulator's for the contact at the trailing end likewise).
pub(crate) const EXIT_BISECTION_RELATIVE: f64 = 1e-15;

/// Iterations of the secant search for the backward-Euler step of the tail simulator
/// ([`crate::fences::sim::tail`]) before the step is halved instead: 60, far more than the
/// few a smooth residual needs.
pub(crate) const TAIL_IMPLICIT_ITERATIONS: usize = 60;

/// Relative change of the lever (times the lever) at which the tail simulator asks the COR
/// solver again when it fails at a lever (a dipod whose COR lies on its own line stalls
/// Newton): `1e-6`, far below the simulation's resolution.
pub(crate) const TAIL_COR_NUDGE: f64 = 1e-6;

/// Relative tolerance with which the check of a design file compares a stated field with
/// its recomputed value (lengths scaled by the part's radius, angles by a degree).
pub(crate) const DESIGN_FIELD_RELATIVE: f64 = 1e-6;

/// Absolute floor of that comparison, in the same scale ([`DESIGN_FIELD_RELATIVE`]).
pub(crate) const DESIGN_FIELD_FLOOR: f64 = 1e-9;

/// Radians within which a design file's stated push angle matches its fence's rail and
/// angle.
pub(crate) const DESIGN_PUSH_ANGLE_MATCH: f64 = 1e-8;
