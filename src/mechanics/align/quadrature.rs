//! The exact bound integrated independently of its closed form, by Gauss–Legendre
//! quadrature of the locus engine: [`exact_bound_by_locus`].

use std::f64::consts::{FRAC_PI_2, PI};

use crate::geometry::polygon::Part;
use crate::math::{rotate, Vec2};
use crate::mechanics::align::bound::align;
use crate::mechanics::error::MechanicsError;
use crate::mechanics::locus::PushGeometry;
use crate::tol;
use crate::tol::Tolerances;

/// Gauss–Legendre nodes and weights on `[−1, 1]` (Newton on `P_n`).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            let pn = if n == 0 { 1.0 } else { p1 };
            let pm = if n <= 1 { 1.0 } else { p0 };
            dp = n as f64 * (x * pn - pm) / (x * x - 1.0);
            let dx = pn / dp;
            x -= dx;
            if dx.abs() < tol::GAUSS_LEGENDRE_NODE {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// The exact bound integrated independently of the closed form: Gauss–Legendre quadrature
/// (`nodes` and `2·nodes` points per contact piece) of the locus engine's largest lever arm
/// ([`PushGeometry::slowest_rotation`], the support function of the computed boundary), with
/// the contact and `α` in the paper frame at every node. Returns `(value, error estimate)`,
/// the estimate being the difference of the two rules. Slow (a boundary per node): for tests
/// and checks.
///
/// # Errors
///
/// As [`align`], and the locus engine's errors.
pub fn exact_bound_by_locus(
    part: &Part,
    psi_start: f64,
    alpha: f64,
    nodes: usize,
    tol: &Tolerances,
) -> Result<(f64, f64), MechanicsError> {
    let al = align(part, psi_start, alpha, tol)?;
    let h = part.hull();
    let a = part.radius();
    let lever = |v: Vec2, psi: f64| -> Result<f64, MechanicsError> {
        // Paper frame: Θ = α + π/2 − ψ, contact R(Θ) v.
        let th = alpha + FRAC_PI_2 - psi;
        let cp = rotate(v, th);
        let g = PushGeometry::new(a, cp, alpha)?;
        Ok(g.slowest_rotation(tol)?
            .map_or(f64::INFINITY, |s| s.lever_arm))
    };
    let rule = |n: usize| -> Result<f64, MechanicsError> {
        let gl = gauss_legendre(n);
        let mut total = 0.0;
        for p in &al.contacts {
            let (mid, half) = (
                0.5 * (p.psi_from + p.psi_to),
                0.5 * (p.psi_to - p.psi_from).abs(),
            );
            let sign = (p.psi_to - p.psi_from).signum();
            for &(x, wt) in &gl {
                total += wt * half * lever(h[p.hull_vertex], mid + sign * half * x)?;
            }
        }
        Ok(total / alpha.sin())
    };
    let coarse = rule(nodes)?;
    let fine = rule(2 * nodes)?;
    Ok((fine, (fine - coarse).abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::locus::Rotation;
    use approx::assert_relative_eq;

    fn part(v: &[(f64, f64)]) -> Part {
        crate::geometry::polygon::test_part("p", v, &Tolerances::default())
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        for n in [1, 2, 5, 8] {
            let gl = gauss_legendre(n);
            let s: f64 = gl.iter().map(|(_, w)| w).sum();
            assert_relative_eq!(s, 2.0, epsilon = 1e-13);
            let deg = 2 * n - 1;
            let v: f64 = gl.iter().map(|(x, w)| w * x.powi(deg as i32 - 1)).sum();
            // ∫ x^(deg−1) over [−1, 1] (deg−1 even).
            assert_relative_eq!(v, 2.0 / deg as f64, epsilon = 1e-13);
        }
    }

    #[test]
    fn closed_form_matches_gauss_quadrature_of_the_locus_engine() {
        let tol = Tolerances::default();
        let p = part(&[
            (0.0, 0.0),
            (50.0, 0.0),
            (60.0, 15.0),
            (20.0, 30.0),
            (-5.0, 12.0),
        ]);
        for (psi, alpha) in [(0.3, 1.2), (2.0, FRAC_PI_2), (4.0, 2.2), (5.5, 0.8)] {
            let al = align(&p, psi, alpha, &tol).unwrap();
            if al.sense == Rotation::Translation {
                continue;
            }
            let (q, err) = exact_bound_by_locus(&p, psi, alpha, 6, &tol).unwrap();
            assert!(
                (q - al.bound.exact).abs() <= 10.0 * err + 1e-6 * al.bound.exact,
                "ψ {psi} α {alpha}: closed {} vs quadrature {q} ± {err}",
                al.bound.exact
            );
        }
    }
}
