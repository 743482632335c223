//! The geometry of a push on a disk: the pushed point, the push direction, the sense of
//! rotation, and the slowest rotation the COR locus allows.

use std::f64::consts::FRAC_1_SQRT_2;

use crate::angle;
use crate::math::Vec2;
use crate::mechanics::error::MechanicsError;
use crate::tol::Tolerances;

/// The sense in which the pushed part turns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Rotation {
    /// Clockwise: `sin α · α⃗·c > 0`.
    Cw,
    /// Counter-clockwise: `sin α · α⃗·c < 0`.
    Ccw,
    /// Pure translation: `|α⃗·c| ≤ tol.length · a`; the locus is at infinity.
    Translation,
}

impl Rotation {
    /// `"cw"`, `"ccw"` or `"translation"`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Rotation::Cw => "cw",
            Rotation::Ccw => "ccw",
            Rotation::Translation => "translation",
        }
    }
}

/// Which pieces make up the COR-locus boundary (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LocusShape {
    /// `k < a/√2`: tip branch outside the disk, meeting the equation 30 branch on the rim.
    TipBranch,
    /// `a/√2 ≤ k < a`: tip branch, then an arc of the rim, then the equation 30 branch.
    TipBranchAndRim,
    /// `k ≥ a`: an arc of the rim, then the equation 30 branch; the locus is inside the disk.
    RimOnly,
}

/// The pushing problem of the paper: disk radius `a`, contact `c`, edge angle `α` (radians).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PushGeometry {
    pub(super) a: f64,
    pub(super) c: Vec2,
    pub(super) alpha: f64,
}

/// A point of the half boundary in local polar coordinates.
#[derive(Debug, Clone, Copy)]
pub(super) struct Polar {
    pub(super) rho: f64,
    pub(super) phi: f64,
}

impl PushGeometry {
    /// A validated pushing geometry. A contact outside the disk is allowed.
    ///
    /// # Errors
    ///
    /// [`MechanicsError::InvalidParameter`] when `a` is not finite and positive, when `c` or
    /// `alpha` is not finite, or when `sin α = 0` within `Tolerances::default().angle` (an
    /// edge parallel to the push receives no force).
    pub fn new(a: f64, c: Vec2, alpha: f64) -> Result<Self, MechanicsError> {
        if !(a.is_finite() && a > 0.0) {
            return Err(MechanicsError::InvalidParameter {
                name: "radius a",
                requirement: "finite and positive",
                value: a,
            });
        }
        for (name, v) in [("contact x", c.x), ("contact y", c.y)] {
            if !v.is_finite() {
                return Err(MechanicsError::InvalidParameter {
                    name,
                    requirement: "finite",
                    value: v,
                });
            }
        }
        if !alpha.is_finite() {
            return Err(MechanicsError::InvalidParameter {
                name: "edge angle",
                requirement: "finite",
                value: alpha,
            });
        }
        if alpha.sin().abs() <= Tolerances::default().angle {
            return Err(MechanicsError::InvalidParameter {
                name: "edge angle",
                requirement: "not parallel to the line of pushing (sin α ≠ 0)",
                value: alpha,
            });
        }
        Ok(Self { a, c, alpha })
    }

    /// The disk radius `a`.
    pub fn a(&self) -> f64 {
        self.a
    }
    /// The contact point `c`.
    pub fn c(&self) -> Vec2 {
        self.c
    }
    /// The edge angle `α` (radians).
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// `α⃗·c`, signed.
    pub fn alpha_dot_c(&self) -> f64 {
        angle::unit(self.alpha).dot(&self.c)
    }

    /// The rotation sense (module docs).
    pub fn rotation(&self, tol: &Tolerances) -> Rotation {
        rotation_of(self.alpha, self.alpha_dot_c(), tol.length * self.a)
    }

    /// The axis `e = sign(α⃗·c) α⃗` of the mirrored construction (module docs).
    pub fn axis(&self) -> Vec2 {
        let u = angle::unit(self.alpha);
        if u.dot(&self.c) < 0.0 {
            -u
        } else {
            u
        }
    }

    /// `k = |α⃗·c|`, `None` for translation.
    pub fn lever(&self, tol: &Tolerances) -> Option<f64> {
        match self.rotation(tol) {
            Rotation::Translation => None,
            _ => Some(self.alpha_dot_c().abs()),
        }
    }

    /// Which pieces make up the boundary; `None` for translation.
    pub fn shape(&self, tol: &Tolerances) -> Option<LocusShape> {
        let k = self.lever(tol)?;
        Some(if k < FRAC_1_SQRT_2 * self.a {
            LocusShape::TipBranch
        } else if k < self.a {
            LocusShape::TipBranchAndRim
        } else {
            LocusShape::RimOnly
        })
    }

    /// The rotation per unit push advance `δθ/δx = sin α / (α⃗·(c − r))` (equation 3),
    /// positive clockwise in the paper's convention.
    pub fn rotation_rate(&self, r: Vec2) -> f64 {
        let u = angle::unit(self.alpha);
        self.alpha.sin() / u.dot(&(self.c - r))
    }

    /// Converts local polar `(ρ, φ)` to a point of the plane.
    pub(super) fn world(&self, p: Polar) -> Vec2 {
        let e = self.axis();
        let ep = Vec2::new(-e.y, e.x);
        p.rho * (p.phi.cos() * (-e) + p.phi.sin() * ep)
    }

    /// Local polar coordinates `(ρ, φ ∈ (−π, π])` of a point.
    pub fn to_local_polar(&self, r: Vec2) -> (f64, f64) {
        let e = self.axis();
        let ep = Vec2::new(-e.y, e.x);
        let x = -(e.dot(&r));
        let y = ep.dot(&r);
        (r.norm(), y.atan2(x))
    }
}

/// The rotation sense from `α` and `α⃗·c` with the translation threshold `eps` (a length).
pub(crate) fn rotation_of(alpha: f64, alpha_dot_c: f64, eps: f64) -> Rotation {
    if alpha_dot_c.abs() <= eps {
        Rotation::Translation
    } else if alpha.sin() * alpha_dot_c > 0.0 {
        Rotation::Cw
    } else {
        Rotation::Ccw
    }
}

/// The slowest rotation of a locus (see [`PushGeometry::slowest_rotation`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowestRotation {
    /// The COR maximizing the lever arm.
    pub cor: Vec2,
    /// `|α⃗·(c − r)|` at that COR, the largest over the locus.
    pub lever_arm: f64,
    /// `|δθ/δx| = |sin α| / lever_arm`, the slowest rotation per unit push (radians per
    /// length).
    pub rate: f64,
}
