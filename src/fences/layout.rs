//! The geometry of a sequence of fences on a belt: positions, lengths and the belt length
//! ([`layout`]; `docs/fences.md`, *Geometry*).

use std::sync::Arc;

use crate::action::robust::PartTolerances;
use crate::fences::belt::Side;
use crate::fences::tail::TailShape;
use crate::geometry::polygon::Part;
use crate::tol::{FENCE_LENGTH_QUANTUM, LANE_FIT_RELATIVE};

/// What the layout knows of the part and of the fences' setting (`docs/fences.md`,
/// *Geometry*): every length over the part's tolerances, every fence up to `angle_tol` off.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// `a`: the largest distance from the CM to a point of the part (the circumscribed
    /// radius about the CM, plus the CM and vertex tolerances).
    pub a: f64,
    /// `D`: the largest distance between two points of the part (the hull's diameter, plus
    /// twice the vertex tolerance).
    pub d: f64,
    /// `h`: the largest height of the part over the line of one of its hull edges (its
    /// width across that edge), plus twice the vertex tolerance; never above `D`.
    pub height: f64,
    /// `ε`: how far each fence's angle may be from its stated one (radians). A fence is
    /// rigid and mounted at its rail: set `ε` off, it turns about that point, tail and all.
    pub angle_tol: f64,
}

impl Reach {
    /// The reach of `part` within `pt`, for fences set within `angle_tol`.
    pub fn of(part: &Part, pt: &PartTolerances, angle_tol: f64) -> Self {
        let hull = part.hull();
        let m = hull.len();
        let mut height: f64 = 0.0;
        for i in 0..m {
            let (p, q) = (hull[i], hull[(i + 1) % m]);
            let e = q - p;
            let len = e.norm();
            if len <= 0.0 {
                continue;
            }
            let n = crate::math::Vec2::new(e.y, -e.x) / len;
            let h = hull
                .iter()
                .map(|v| (v - p).dot(&n).abs())
                .fold(0.0, f64::max);
            height = height.max(h);
        }
        let d = crate::fences::part::diameter(part) + 2.0 * pt.vertex;
        Self {
            a: part.radius() + pt.cm + pt.vertex,
            d,
            height: (height + 2.0 * pt.vertex).min(d),
            angle_tol,
        }
    }

    /// The same part with exact fences and nominal lengths `a`, `D` (`h = D`): the layout
    /// before the angle tolerance and the part's height were taken into account, for tests.
    pub fn nominal(a: f64, d: f64) -> Self {
        Self {
            a,
            d,
            height: d,
            angle_tol: 0.0,
        }
    }
}

/// `sin` over `[g − e, g + e]` within `[0, π/2]`: `(min, max)`.
fn sin_range(g: f64, e: f64) -> (f64, f64) {
    let half = std::f64::consts::FRAC_PI_2;
    let lo = (g - e).clamp(0.0, half);
    let hi = (g + e).clamp(0.0, half);
    (lo.sin(), hi.sin())
}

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
        r: &Reach,
        check: bool,
    ) -> Result<(Layout, (f64, f64)), LayoutError> {
        let (a, d, e) = (r.a, r.d, r.angle_tol);
        // The fence's real angle β' lies in [β − ε, β + ε].
        let (sin_lo, sin_hi) = sin_range(f.beta, e);
        // The first contact is a point of the part: farthest along a fence at its shallowest.
        let s_first = match f.side {
            Side::Left => self.xh / sin_lo,
            Side::Right => (width - self.xl) / sin_lo,
        };
        // The contact must stay on the fence upstream too: it starts at least `s_near` from
        // the rail, and comes back towards it by at most `2a` (contact and CM within `a` at
        // both ends) plus what the CM may move upstream (`X sin β` against the belt's
        // `X cos β`; the most at the steepest angle).
        let s_near = match f.side {
            Side::Left => self.xl / sin_hi,
            Side::Right => (width - self.xh) / sin_hi,
        };
        let room = upstream_room(a, f.distance, (f.beta + e).min(std::f64::consts::FRAC_PI_2));
        if check && s_near < room {
            return Err(LayoutError::NoRoomUpstream {
                fence: index + 1,
                side: f.side,
                angle_deg: f.beta.to_degrees(),
                near: s_near,
                room,
            });
        }
        let len = length_needed(s_first, a, f.distance, f.beta, e);
        // The tail's end from the fence's anchor, in the rail's frame (`u` across the belt
        // away from the rail, `w` along the belt's motion), at the stated angle; the real
        // fence turns it by up to `ε` about the anchor.
        let (sb, cb) = f.beta.sin_cos();
        let (tail_across, tail_along) = f.tail_extent;
        let (u, w) = (len * sb + tail_across, len * cb + tail_along);
        let (rho, g) = (u.hypot(w), u.atan2(w));
        let (su_lo, su_hi) = sin_range(g, e);
        let (u_lo, u_hi) = (rho * su_lo, rho * su_hi);
        // Along the belt: cos is largest at the smallest angle.
        let w_hi = rho * (g - e).max(0.0).cos();
        // Every point of the fence lies between its anchor and the tail's end across the
        // belt (every tangent is more than `ε` from the belt's motion), so `u_hi` is how far
        // it reaches.
        let proj = u_hi;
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
        // Leaving the end, the part touches it with an edge at most `ψ` (the end's tangent
        // angle plus `ε`) from the belt's motion, on the fence's side of that edge's line: its
        // points lie from `D sin ψ` behind the end (towards the rail) to `D sin ψ + h` beyond
        // it, and within `D` of it.
        let end = f.tail.as_ref().map_or(f.beta, |t| t.end_angle());
        let (_, sin_psi) = sin_range(end, e);
        let behind = (d * sin_psi).min(d);
        let beyond = (d * sin_psi + r.height).min(d);
        let (u_min, u_max) = (u_lo - behind, u_hi + beyond);
        let (xl, xh) = match f.side {
            Side::Left => (u_min, u_max),
            Side::Right => (width - u_max, width - u_min),
        };
        let y = self.next_y;
        Ok((
            Layout {
                xl: xl.max(0.0),
                xh: xh.min(width),
                next_y: y + w_hi + d,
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
    reach: &Reach,
) -> Result<(Vec<(f64, f64)>, f64), LayoutError> {
    let d = reach.d;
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
        let (next, placed) = at.place(i, f, width, reach, true)?;
        out.push(placed);
        at = next;
    }
    Ok((out, at.next_y))
}

/// The length of a fence (`docs/fences.md`): `s_first + 2a + X (cos β' + sin β')` at the
/// worst angle `β'` within `eps` of `beta`, rounded up to a multiple of `1e-9 a` (so that a
/// file's rounded value still covers it).
pub fn length_needed(s_first: f64, a: f64, distance: f64, beta: f64, eps: f64) -> f64 {
    // cos + sin = √2 sin(β + 45°): largest at 45°, else at the end nearest it.
    let quarter = std::f64::consts::FRAC_PI_4;
    let worst = quarter.clamp(beta - eps, beta + eps);
    let l = s_first + 2.0 * a + distance * (worst.cos() + worst.sin());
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
            match at.place(1, &f, w, &Reach::nominal(a, d), true) {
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
        assert!(at.place(1, &f, w, &Reach::nominal(a, d), false).is_ok());
    }

    /// A tailed fence set anywhere within `ε` of its angle, turned about its anchor by an
    /// explicit rotation: its end stays inside the stated reach, the part's points leaving it
    /// inside the stated hand-over, and the bounds are attained at `±ε` (not loose).
    #[test]
    fn the_layout_holds_for_every_fence_angle_within_the_tolerance() {
        let (w, a, d, h) = (900.0, 32.5, 65.0, 25.0);
        let eps = 0.5f64.to_radians();
        let reach = Reach {
            a,
            d,
            height: h,
            angle_tol: eps,
        };
        let (across, along) = (120.0, 260.0);
        // 40°: the part may reach a whole D beyond the end; 10°: only D sin ψ + h.
        for (side, beta_deg) in [
            (Side::Left, 40.0),
            (Side::Right, 40.0),
            (Side::Left, 10.0),
            (Side::Right, 10.0),
        ] {
            let beta = f64::to_radians(beta_deg);
            // No tail shape: the end's tangent is the fence's own angle (a tail's extent
            // given all the same, to turn it with the fence).
            let end_angle = beta;
            let mut f = fence(side, beta_deg, 300.0);
            f.tail_extent = (across, along);
            // The part 100..165 from the fence's rail, on a belt of any width.
            let at_on = |width: f64| match side {
                Side::Left => Layout {
                    xl: 100.0,
                    xh: 165.0,
                    next_y: 50.0,
                },
                Side::Right => Layout {
                    xl: width - 165.0,
                    xh: width - 100.0,
                    next_y: 50.0,
                },
            };
            let at = at_on(w);
            let (next, (y, len)) = at.place(1, &f, w, &reach, true).unwrap();
            // The end in the rail's frame at the stated angle, then turned by e.
            let (sb, cb) = beta.sin_cos();
            let (u0, w0) = (len * sb + across, len * cb + along);
            let (mut umax, mut umin, mut wmax) = (f64::MIN, f64::MAX, f64::MIN);
            for k in 0..=200 {
                let e = -eps + 2.0 * eps * k as f64 / 200.0;
                let (se, ce) = e.sin_cos();
                // Turning towards the belt's width (a larger angle to the motion).
                let (u, ww) = (u0 * ce + w0 * se, -u0 * se + w0 * ce);
                umax = umax.max(u);
                umin = umin.min(u);
                wmax = wmax.max(ww);
                // The part leaving with its edge at up to ψ = β + e from the motion, its
                // points within D of the end and on the fence's side of the edge's line.
                let psi = end_angle + e;
                for (uu, vv) in [(-d, 0.0), (d, 0.0), (0.0, h), (d, h), (-d, h)] {
                    let (p, q) = (uu, vv);
                    let r = (p * p + q * q).sqrt();
                    let (p, q) = if r > d {
                        (p * d / r, q * d / r)
                    } else {
                        (p, q)
                    };
                    let du = p * psi.sin() + q * psi.cos();
                    let x = match side {
                        Side::Left => u + du,
                        Side::Right => w - (u + du),
                    };
                    assert!(
                        x >= next.xl - 1e-9 && x <= next.xh + 1e-9,
                        "{side:?} e {e} x {x}"
                    );
                }
            }
            let (x_far, x_near) = match side {
                Side::Left => (next.xh, next.xl),
                Side::Right => (w - next.xl, w - next.xh),
            };
            let sin_psi = (end_angle + eps).sin();
            assert!(
                (x_far - (umax + (d * sin_psi + h).min(d))).abs() < 1e-6,
                "{side:?} {beta_deg}"
            );
            assert!(
                (x_near - (umin - d * sin_psi)).abs() < 1e-6,
                "{side:?} {beta_deg}"
            );
            assert!((next.next_y - (y + wmax + d)).abs() < 1e-6);
            // The tip gap: refused just when the turned end comes within D of the far rail.
            for (width, ok) in [(umax + d + 1e-6, true), (umax + d - 1e-6, false)] {
                let r = at_on(width).place(1, &f, width, &reach, true);
                assert_eq!(r.is_ok(), ok, "{side:?} width {width}: {r:?}");
            }
            // The length covers the first contact at the shallowest angle.
            let s_first = 165.0 / (beta - eps).sin();
            let g = 45f64.to_radians().clamp(beta - eps, beta + eps);
            assert!(len >= s_first + 2.0 * a + 300.0 * (g.cos() + g.sin()) - 1e-9);
        }
    }
}
