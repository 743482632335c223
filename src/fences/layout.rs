//! The geometry of a sequence of fences on a belt: positions, lengths and the belt length
//! ([`layout`]; `docs/fences.md`, *Geometry*).

use std::sync::Arc;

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
    /// The fence's curved tail, `None` for a straight fence (shared: the planner's ways
    /// into a state share their fences).
    pub tail: Option<Arc<TailShape>>,
    /// The tail's extent across and along the belt ([`TailShape::extent`], zero for a
    /// straight fence), computed once ([`PlannedFence::new`]).
    pub tail_extent: (f64, f64),
}

impl PlannedFence {
    /// A fence with its tail's extent.
    pub fn new(side: Side, beta: f64, distance: f64, tail: Option<TailShape>) -> Self {
        let tail_extent = tail.as_ref().map_or((0.0, 0.0), TailShape::extent);
        Self {
            side,
            beta,
            distance,
            tail: tail.map(Arc::new),
            tail_extent,
        }
    }

    /// A tailed fence whose tail (of extent `tail_extent`) others share.
    pub fn shared(
        side: Side,
        beta: f64,
        distance: f64,
        tail: Arc<TailShape>,
        tail_extent: (f64, f64),
    ) -> Self {
        Self {
            side,
            beta,
            distance,
            tail: Some(tail),
            tail_extent,
        }
    }

    /// The same fence with `tail` instead.
    pub fn with_tail(&self, tail: Option<TailShape>) -> Self {
        Self::new(self.side, self.beta, self.distance, tail)
    }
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
        // The contact must stay on the fence upstream too: it starts at least `s_near` from
        // the rail, and comes back towards it by at most `2a` (contact and CM within `a` at
        // both ends) plus what the CM may move upstream (`X sin β` against the belt's
        // `X cos β`).
        let s_near = match f.side {
            Side::Left => self.xl / sb,
            Side::Right => (width - self.xh) / sb,
        };
        let room = upstream_room(a, f.distance, f.beta);
        if check && s_near < room {
            return Err(LayoutError::NoRoomUpstream {
                fence: index + 1,
                side: f.side,
                angle_deg: f.beta.to_degrees(),
                near: s_near,
                room,
            });
        }
        let len = length_needed(s_first, a, f.distance, f.beta);
        let (tail_across, tail_along) = f.tail_extent;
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
    /// The part may meet a fence so close to its rail that the contact could slide back
    /// past the fence's start while the part aligns (and the part touch the rail).
    #[error(
        "fence {fence} ({} rail, {angle_deg:.3}°) may meet the part {near:.6} along it from \
         the rail, less than the {room:.6} the contact may come back towards the rail while \
         the part aligns (2a + X·max(0, sin β − cos β)); the part must arrive farther from \
         that rail",
        .side.name()
    )]
    NoRoomUpstream {
        /// The fence, from 1.
        fence: usize,
        /// Its rail.
        side: Side,
        /// Its angle, degrees.
        angle_deg: f64,
        /// The least distance along the fence of the first contact.
        near: f64,
        /// The room the contact needs behind it.
        room: f64,
    },
}

/// How far from its rail a fence must first meet the part so that the contact never
/// leaves the fence upstream (`docs/fences.md`, *Geometry*): `2a + X max(0, sin β − cos β)`.
pub fn upstream_room(a: f64, distance: f64, beta: f64) -> f64 {
    let (sb, cb) = beta.sin_cos();
    2.0 * a + distance * (sb - cb).max(0.0)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn fence(side: Side, beta_deg: f64, distance: f64) -> PlannedFence {
        PlannedFence::new(side, beta_deg.to_radians(), distance, None)
    }

    /// A part handed on right at the far rail would meet the next fence at its very start,
    /// and its contact could come back past the rail while it aligns: refused, with the room
    /// it needs; the same fence with the part farther from the rail is laid out.
    #[test]
    fn a_fence_needs_room_behind_its_first_contact() {
        let (w, a, d) = (800.0, 32.5, 65.0);
        let f = fence(Side::Right, 50.0, 150.0);
        let room = upstream_room(a, 150.0, 50f64.to_radians());
        let (sb, cb) = 50f64.to_radians().sin_cos();
        assert!((room - (2.0 * a + 150.0 * (sb - cb))).abs() < 1e-12);
        // Below 45° the belt carries the CM downstream faster than it can move back.
        assert_eq!(upstream_room(a, 150.0, 30f64.to_radians()), 2.0 * a);
        for (gap, ok) in [
            (0.0, false),
            (0.99 * room * sb, false),
            (1.01 * room * sb, true),
        ] {
            let at = Layout {
                xl: w - gap - d,
                xh: w - gap,
                next_y: 0.0,
            };
            match at.place(1, &f, w, a, d, true) {
                Ok(_) => assert!(ok, "gap {gap}"),
                Err(LayoutError::NoRoomUpstream {
                    fence,
                    near,
                    room: r,
                    ..
                }) => {
                    assert!(!ok, "gap {gap}");
                    assert_eq!(fence, 2);
                    assert!((near - gap / sb).abs() < 1e-9 && (r - room).abs() < 1e-12);
                }
                Err(e) => panic!("{e}"),
            }
        }
        // Without the check (the smallest-width report) the layout is still computed.
        let at = Layout {
            xl: w - d,
            xh: w,
            next_y: 0.0,
        };
        assert!(at.place(1, &f, w, a, d, false).is_ok());
    }
}
