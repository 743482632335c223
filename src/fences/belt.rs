//! The belt and its rails: [`Side`], [`Belt`] and the default fence angle limits.

use std::f64::consts::{PI, TAU};

use serde::{Deserialize, Serialize};

use crate::angle;
use crate::fences::error::FenceError;

/// Default smallest fence angle to the belt's motion, degrees: 5°. Shallower fences push
/// the part with `sin β` of the belt's speed and need long travel (the bound grows as
/// `1/sin β`); the search takes the shortest belt, so it uses them only when it must.
pub const DEFAULT_MIN_ANGLE_DEG: f64 = 5.0;

/// Default largest fence angle, degrees: 60°. Steeper fences stall parts on the belt in
/// practice (contact friction, not modelled, caps the angle; a later limit comes from it).
pub const DEFAULT_MAX_ANGLE_DEG: f64 = 60.0;

/// How far (in part diameters) the first fence must catch the part from its anchor rail:
/// a part arriving against the rail meets the fence next to its anchor, in the corner
/// between rail and fence, and turning there can swing a corner through the rail (the belt
/// simulation found it, [`sim`](crate::fences::sim): about 0.15% of passes, corners up to 0.08 mm through,
/// with the lane starting at the rail). Every point of the part lies within `D` of its
/// contact with the fence, so with the contact starting `D` off the rail the part stays
/// clear as long as the contact does not slide back towards the anchor by more than its
/// turn brings it in; that is not proved here, it is checked: the belt simulation tests
/// every step of every pass against the rails, and found no rail contact with the lane a
/// radius or more off the rail.
pub const RAIL_CLEARANCE_DIAMETERS: f64 = 1.0;

/// The rail a fence is fixed to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// `x = 0`.
    Left,
    /// `x = W`.
    Right,
}

impl Side {
    /// `left` or `right`.
    pub fn name(self) -> &'static str {
        match self {
            Side::Left => "left",
            Side::Right => "right",
        }
    }

    /// The other rail.
    pub fn other(self) -> Side {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// The equivalent push angle `φ_eq` (radians, `[0, 2π)`) of a fence at angle `beta`.
    pub fn push_angle(self, beta: f64) -> f64 {
        match self {
            Side::Left => angle::normalize(TAU - beta),
            Side::Right => angle::normalize(PI + beta),
        }
    }

    /// The face angle `α` of [`crate::mechanics::align`] (fence motion along `−y`).
    pub fn alpha(self, beta: f64) -> f64 {
        match self {
            Side::Left => PI - beta,
            Side::Right => beta,
        }
    }

    /// The sense of the exit turn: `+1` counter-clockwise (left), `−1` clockwise (right).
    pub fn exit_sense(self) -> f64 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// The rail and fence angle of an equivalent push angle, `None` when it belongs to no
    /// rail (a fence angle outside `(0°, 90°)`).
    pub fn of_push_angle(phi: f64) -> Option<(Side, f64)> {
        let phi = angle::normalize(phi);
        if phi > 1.5 * PI && phi < TAU {
            Some((Side::Left, TAU - phi))
        } else if phi > PI && phi < 1.5 * PI {
            Some((Side::Right, phi - PI))
        } else {
            None
        }
    }
}

/// The belt and the limits of its fences.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Belt {
    /// Width `W` between the rails (part units).
    pub width: f64,
    /// Smallest fence angle to the belt's motion (radians).
    pub min_angle: f64,
    /// Largest fence angle (radians).
    pub max_angle: f64,
    /// The lane `(x₀, x₁)` the parts arrive in: every point of every part within it.
    /// `None`: the default lane for the part ([`Belt::default_entry`]).
    pub entry: Option<(f64, f64)>,
}

impl Belt {
    /// A belt of width `width` with the default angle limits and entry lane
    /// ([`Belt::default_entry`]).
    pub fn new(width: f64) -> Self {
        Self {
            width,
            min_angle: DEFAULT_MIN_ANGLE_DEG.to_radians(),
            max_angle: DEFAULT_MAX_ANGLE_DEG.to_radians(),
            entry: None,
        }
    }

    /// The default lane for a part of diameter `d`: from `d` off the left rail to the
    /// middle of the belt, `(D, W/2)`. Not the whole belt: a fence leaves a gap at its tip
    /// for the part to pass, so no first fence catches a part that arrives in that gap (a
    /// feeder puts parts in a lane, with a guide upstream); and not from the rail itself:
    /// the first fence must catch the part at least `D` from its anchor rail
    /// ([`RAIL_CLEARANCE_DIAMETERS`]).
    pub fn default_entry(width: f64, d: f64) -> (f64, f64) {
        (RAIL_CLEARANCE_DIAMETERS * d, 0.5 * width)
    }

    /// The lane for a part of diameter `d`: the given one or the default.
    pub fn lane(&self, d: f64) -> (f64, f64) {
        self.entry
            .unwrap_or_else(|| Self::default_entry(self.width, d))
    }

    /// Checks the fields: finite positive width, `0 < min ≤ max < 90°`, a lane inside the
    /// belt with `x₀ < x₁`.
    ///
    /// # Errors
    ///
    /// [`FenceError::InvalidBelt`] naming the field.
    pub fn validate(&self) -> Result<(), FenceError> {
        let bad =
            |field: &'static str, reason: String| Err(FenceError::InvalidBelt { field, reason });
        if !(self.width.is_finite() && self.width > 0.0) {
            return bad(
                "belt width",
                format!("must be finite and positive, got {}", self.width),
            );
        }
        let (lo, hi) = (self.min_angle.to_degrees(), self.max_angle.to_degrees());
        if !(1.0..89.0).contains(&lo) {
            return bad(
                "min angle",
                format!("must be at least 1° and below 89°, got {lo}°"),
            );
        }
        if !(hi.is_finite() && hi >= lo && hi < 89.0) {
            return bad(
                "max angle",
                format!("must be at least the min angle ({lo}°) and below 89°, got {hi}°"),
            );
        }
        let Some((x0, x1)) = self.entry else {
            return Ok(());
        };
        if !(x0.is_finite() && x1.is_finite() && 0.0 <= x0 && x0 < x1 && x1 <= self.width) {
            return bad(
                "entry",
                format!(
                    "must be X0,X1 with 0 ≤ X0 < X1 ≤ the belt width {}, got {x0},{x1}",
                    self.width
                ),
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::align::{orientation_after, psi_facing_fence};

    /// The equivalent push angle gives the same facing normal and the same final
    /// orientation as the slanted fence of `mechanics::align` moving along −y.
    #[test]
    fn a_fence_is_a_push_along_its_normal() {
        for side in [Side::Left, Side::Right] {
            for beta in [10f64, 30.0, 55.0, 80.0] {
                let beta = beta.to_radians();
                let phi = side.push_angle(beta);
                assert_eq!(Side::of_push_angle(phi).map(|x| x.0), Some(side));
                assert!((Side::of_push_angle(phi).unwrap().1 - beta).abs() < 1e-12);
                for theta in [0.0, 1.0, 2.5, 4.0] {
                    let a = psi_facing_fence(theta, 1.5 * PI, side.alpha(beta));
                    let b = angle::normalize(phi + PI - theta);
                    assert!(angle::diff(a, b).abs() < 1e-12);
                    let r = 0.7;
                    let o1 = orientation_after(r, 1.5 * PI, side.alpha(beta));
                    let o2 = angle::normalize(phi + PI - r);
                    assert!(angle::diff(o1, o2).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn belt_fields_are_checked_by_name() {
        let mut b = Belt::new(100.0);
        assert!(b.validate().is_ok());
        b.entry = Some((60.0, 40.0));
        assert!(matches!(
            b.validate(),
            Err(FenceError::InvalidBelt { field: "entry", .. })
        ));
        let mut b = Belt::new(100.0);
        b.max_angle = 4f64.to_radians();
        assert!(matches!(
            b.validate(),
            Err(FenceError::InvalidBelt {
                field: "max angle",
                ..
            })
        ));
        let b = Belt::new(f64::NAN);
        assert!(matches!(
            b.validate(),
            Err(FenceError::InvalidBelt {
                field: "belt width",
                ..
            })
        ));
    }
}
