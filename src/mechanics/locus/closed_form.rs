//! The closed forms of section 5: `r_min`, `r_tip`, the radii of curvature at both, the
//! disk crossing (equation 32) and the inner branch inside the disk (equation 30).

use super::push_geometry::PushGeometry;
use crate::angle;
use crate::math::Vec2;
use crate::tol::Tolerances;

impl PushGeometry {
    /// `r_min = a k / (2a + k)` (equation 31), the smallest distance from the CM to the
    /// boundary, at polar angle `α` (CW). `None` for translation.
    pub fn r_min(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        Some(self.a * k / (2.0 * self.a + k))
    }

    /// `r_tip = a² / k` (section 5.2.1). `None` for translation. A boundary point only when
    /// `k < a` (module docs).
    pub fn r_tip(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        Some(self.a * self.a / k)
    }

    /// The polar angle of the tip direction `−e` in `[0, 2π)`: `π + α` for CW (`0 < α < π`),
    /// `α` for CCW. `None` for translation.
    pub fn tip_angle(&self, tol: &Tolerances) -> Option<f64> {
        self.lever(tol)?;
        let e = self.axis();
        Some(angle::normalize((-e.y).atan2(-e.x)))
    }

    /// The tip point `−r_tip e`. `None` for translation.
    pub fn tip_point(&self, tol: &Tolerances) -> Option<Vec2> {
        Some(-self.r_tip(tol)? * self.axis())
    }

    /// The point of the boundary nearest the CM, `r_min e`. `None` for translation.
    pub fn r_min_point(&self, tol: &Tolerances) -> Option<Vec2> {
        Some(self.r_min(tol)? * self.axis())
    }

    /// Radius of curvature of the boundary at the tip, `a⁴ / (2 r_tip³) = k³ / (2a²)`: the
    /// value the computed boundary and the CORs of diametral dipods have (module docs; the
    /// paper's equation 42 is about twice this, see
    /// [`PushGeometry::tip_radius_of_curvature_eq42`]). `None` for translation; a boundary
    /// property only when `k < a`.
    pub fn tip_radius_of_curvature(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        Some(k.powi(3) / (2.0 * self.a * self.a))
    }

    /// The paper's equation 42, `r_tip / (1/2 + r_tip⁴/a⁴)`, as printed (exponent restored).
    /// It disagrees with the boundary by a factor approaching 2 for `r_tip ≫ a` (module
    /// docs). `None` for translation.
    pub fn tip_radius_of_curvature_eq42(&self, tol: &Tolerances) -> Option<f64> {
        let rt = self.r_tip(tol)?;
        Some(rt / (0.5 + (rt / self.a).powi(4)))
    }

    /// Radius of curvature of the boundary at `r_min` (equation 34). `None` for translation.
    pub fn min_radius_of_curvature(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        let a = self.a;
        Some(
            a * k * (k + 2.0 * a).powi(2)
                / (k.powi(3) + 4.0 * a * k * k + 8.0 * a * a * k + 4.0 * a.powi(3)),
        )
    }

    /// `φ` of the equation 32 disk crossing, in `(0, π/2)`: `cos φ = (√(k² + 4a²) − k)/(2a)`.
    pub fn disk_crossing_phi(&self, tol: &Tolerances) -> Option<f64> {
        let k = self.lever(tol)?;
        let a = self.a;
        Some(
            (((k * k + 4.0 * a * a).sqrt() - k) / (2.0 * a))
                .clamp(-1.0, 1.0)
                .acos(),
        )
    }

    /// The two polar angles (in `[0, 2π)`) at which the equation 30 branch crosses the disk
    /// (equation 32). `None` for translation.
    pub fn disk_crossing_angles(&self, tol: &Tolerances) -> Option<[f64; 2]> {
        let phi = self.disk_crossing_phi(tol)?;
        let t = self.tip_angle(tol)?;
        Some([angle::normalize(t + phi), angle::normalize(t - phi)])
    }
}

/// Inner branch, equation 30: `cos φ` at radius `ρ`.
pub(super) fn eq30_cos(a: f64, k: f64, rho: f64) -> f64 {
    (rho * (k * k + (rho + a).powi(2)).sqrt() - a * k) / (rho * (rho + a))
}
