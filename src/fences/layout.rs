//! The geometry of a sequence of fences on a belt: positions, lengths and the belt length
//! ([`layout`]; `docs/fences.md`, *Geometry*).

use crate::fences::belt::Side;
use crate::fences::tail::TailShape;
use crate::tol::{FENCE_LENGTH_QUANTUM, LANE_FIT_RELATIVE};

/// One fence as planned, before its geometry.
#[derive(Debug, Clone)]
pub struct PlannedFence {
    /// The rail.
    pub side: Side,
    /// Fence angle (radians).
    pub beta: f64,
    /// Guaranteed belt travel.
    pub distance: f64,
    /// The fence's curved tail, `None` for a straight fence.
    pub tail: Option<TailShape>,
}

/// Where the layout of a sequence of fences stands after some of them (`docs/fences.md`,
/// *Geometry*): the `x` range the next fence must catch, and where it may start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// Lowest `x` of the part's points as it reaches the next fence.
    pub xl: f64,
    /// Highest `x`.
    pub xh: f64,
    /// Where the next fence meets its rail: `D` past the last tip (the belt's length once
    /// the last fence is placed).
    pub next_y: f64,
}

impl Layout {
    /// Before the first fence: the entry lane, and the first fence at `y = 0`.
    pub fn start(entry: (f64, f64)) -> Self {
        Self {
            xl: entry.0,
            xh: entry.1,
            next_y: 0.0,
        }
    }

    /// Places fence number `index` (0-based, for messages): the layout after it and the
    /// fence's `(position, length)`.
    ///
    /// # Errors
    ///
    /// [`LayoutError::NoTipGap`] when `check` is set and the fence does not leave its tip
    /// gap on a belt of `width`.
    pub fn place(
        &self,
        index: usize,
        f: &PlannedFence,
        width: f64,
        a: f64,
        d: f64,
        check: bool,
    ) -> Result<(Layout, (f64, f64)), LayoutError> {
        let (sb, cb) = f.beta.sin_cos();
        let s_first = match f.side {
            Side::Left => self.xh / sb,
            Side::Right => (width - self.xl) / sb,
        };
        let len = length_needed(s_first, a, f.distance, f.beta);
        let (tail_across, tail_along) = f.tail.as_ref().map_or((0.0, 0.0), |t| t.extent());
        let proj = len * sb + tail_across;
        if check && proj + d > width {
            return Err(LayoutError::NoTipGap {
                fence: index + 1,
                side: f.side,
                angle_deg: f.beta.to_degrees(),
                across: proj,
                gap: d,
                width,
            });
        }
        let tip_x = match f.side {
            Side::Left => proj,
            Side::Right => width - proj,
        };
        let y = self.next_y;
        let tip_y = y + len * cb + tail_along;
        Ok((
            Layout {
                xl: (tip_x - d).max(0.0),
                xh: (tip_x + d).min(width),
                next_y: tip_y + d,
            },
            (y, len),
        ))
    }
}

/// Why a sequence of fences does not fit the belt ([`layout`], [`Layout::place`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LayoutError {
    /// The entry lane is narrower than the part's diameter.
    #[error("the part (diameter {diameter:.6}) does not fit the entry lane {x0:.6}..{x1:.6}")]
    LaneTooNarrow {
        /// The part's diameter `D`.
        diameter: f64,
        /// The lane's start `x₀`.
        x0: f64,
        /// The lane's end `x₁`.
        x1: f64,
    },
    /// A fence reaches so far across the belt that the gap at its tip is narrower than the
    /// part.
    #[error(
        "fence {fence} ({} rail, {angle_deg:.3}°) needs {across:.6} across the belt plus the tip \
         gap {gap:.6} (the part's diameter), more than the width {width:.6}",
        .side.name()
    )]
    NoTipGap {
        /// The fence, from 1.
        fence: usize,
        /// Its rail.
        side: Side,
        /// Its angle, degrees.
        angle_deg: f64,
        /// How far it reaches across the belt.
        across: f64,
        /// The tip gap needed: the part's diameter.
        gap: f64,
        /// The belt's width.
        width: f64,
    },
}

/// The geometry of a sequence of fences on a belt (`docs/fences.md`, *Geometry*): positions,
/// lengths and the belt length, or why it does not fit.
///
/// # Errors
///
/// [`LayoutError`] when the lane is narrower than the part or a fence does not leave its
/// tip gap.
pub fn layout(
    fences: &[PlannedFence],
    width: f64,
    entry: (f64, f64),
    a: f64,
    d: f64,
) -> Result<(Vec<(f64, f64)>, f64), LayoutError> {
    if entry.1 - entry.0 < d * (1.0 - LANE_FIT_RELATIVE) {
        return Err(LayoutError::LaneTooNarrow {
            diameter: d,
            x0: entry.0,
            x1: entry.1,
        });
    }
    let mut at = Layout::start(entry);
    let mut out = Vec::with_capacity(fences.len());
    for (i, f) in fences.iter().enumerate() {
        let (next, placed) = at.place(i, f, width, a, d, true)?;
        out.push(placed);
        at = next;
    }
    Ok((out, at.next_y))
}

/// The length of a fence (`docs/fences.md`): `s_first + 2a + X (cos β + sin β)`, rounded up to a
/// multiple of `1e-9 a` (so that a file's rounded value still covers it).
pub fn length_needed(s_first: f64, a: f64, distance: f64, beta: f64) -> f64 {
    let l = s_first + 2.0 * a + distance * (beta.cos() + beta.sin());
    let q = FENCE_LENGTH_QUANTUM * a;
    (l / q).ceil() * q
}
