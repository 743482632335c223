//! The contact walk (module docs, *Contact sequence*): the contact vertices from a start to
//! the stable edge, and the closed-form integral of one contact piece.

use crate::angle;
use crate::geometry::hull::edge_normal;
use crate::math::Vec2;
use crate::mechanics::align::frame::{check_alpha, check_psi};
use crate::mechanics::error::MechanicsError;
use crate::mechanics::locus::Rotation;
use crate::tol::Tolerances;

fn unstable_start(psi: f64) -> MechanicsError {
    MechanicsError::InvalidParameter {
        name: "orientation",
        requirement:
            "not at an unstable equilibrium (a hull vertex pointing straight at the fence)",
        value: psi,
    }
}

/// `ρ'` of vertex `v` at `ψ`: `v·u⊥(ψ)`.
pub(super) fn slope(v: Vec2, psi: f64) -> f64 {
    let (s, c) = psi.sin_cos();
    -v.x * s + v.y * c
}

/// The walk of the module docs on a counter-clockwise hull about the CM.
pub(super) struct Walk {
    pub(super) psi_start: f64,
    pub(super) psi_final: f64,
    pub(super) sense: Rotation,
    /// `(hull vertex, psi_from, psi_to)`.
    pub(super) pieces: Vec<(usize, f64, f64)>,
    pub(super) stable_edge: usize,
}

pub(super) fn walk(h: &[Vec2], psi: f64, tol: &Tolerances) -> Result<Walk, MechanicsError> {
    let m = h.len();
    let psi = angle::normalize(psi);
    let u = angle::unit(psi);
    let i = (0..m)
        .max_by(|&p, &q| h[p].dot(&u).total_cmp(&h[q].dot(&u)))
        .expect("a hull has vertices");
    let prev = (i + m - 1) % m;
    // Start: (vertex, ψ, sense), or a flush stable edge.
    let flush =
        |e: usize, nu: f64| -> Result<Result<(usize, f64, Rotation), usize>, MechanicsError> {
            let (l, r) = (h[e], h[(e + 1) % m]);
            let (sl, sr) = (slope(l, nu), slope(r, nu));
            let eps = tol.angle * l.norm().max(r.norm());
            if sl < 0.0 && sr > 0.0 {
                Ok(Err(e))
            } else if sr < -eps {
                Ok(Ok(((e + 1) % m, nu, Rotation::Cw)))
            } else if sl > eps {
                Ok(Ok((e, nu, Rotation::Ccw)))
            } else {
                Err(unstable_start(psi))
            }
        };
    let nu_i = edge_normal(h, i);
    let nu_p = edge_normal(h, prev);
    let start = if angle::diff(psi, nu_i).abs() <= tol.angle {
        flush(i, nu_i)?
    } else if angle::diff(psi, nu_p).abs() <= tol.angle {
        flush(prev, nu_p)?
    } else {
        let gamma = h[i].y.atan2(h[i].x);
        if angle::diff(psi, gamma).abs() <= tol.angle {
            return Err(unstable_start(psi));
        }
        let s = slope(h[i], psi);
        Ok((i, psi, if s < 0.0 { Rotation::Cw } else { Rotation::Ccw }))
    };
    let (mut v, psi0, sense) = match start {
        Err(edge) => {
            return Ok(Walk {
                psi_start: psi,
                psi_final: psi,
                sense: Rotation::Translation,
                pieces: Vec::new(),
                stable_edge: edge,
            })
        }
        Ok(s) => s,
    };
    // Unwrap ψ0 next to psi (a flush start may have snapped across 0).
    let psi0 = psi + angle::diff(psi0, psi);
    let mut cur = psi0;
    let mut pieces = Vec::new();
    for _ in 0..=m {
        if sense == Rotation::Cw {
            let nu = edge_normal(h, v);
            let to = cur + angle::normalize(nu - cur);
            pieces.push((v, cur, to));
            let next = (v + 1) % m;
            if slope(h[next], nu) > 0.0 {
                return Ok(Walk {
                    psi_start: psi,
                    psi_final: to,
                    sense,
                    pieces,
                    stable_edge: v,
                });
            }
            v = next;
            cur = to;
        } else {
            let e = (v + m - 1) % m;
            let nu = edge_normal(h, e);
            let to = cur - angle::normalize(cur - nu);
            pieces.push((v, cur, to));
            if slope(h[e], nu) < 0.0 {
                return Ok(Walk {
                    psi_start: psi,
                    psi_final: to,
                    sense,
                    pieces,
                    stable_edge: e,
                });
            }
            v = e;
            cur = to;
        }
    }
    Err(MechanicsError::NoConvergence {
        solver: "contact walk",
        reason: "no stable edge after a full turn".into(),
    })
}

/// `t` of the module docs: the angle of the contact from the fence normal, in `(0, π/2)`
/// on a piece (clockwise: `ψ − γ`; counter-clockwise: `γ − ψ`).
pub(super) fn t_of(v: Vec2, psi: f64, sense: Rotation) -> f64 {
    let gamma = v.y.atan2(v.x);
    let t = match sense {
        Rotation::Ccw => gamma - psi,
        _ => psi - gamma,
    };
    angle::normalize_signed(t)
}

/// `∫ (R sin t + a²/(R sin t)) dt` from `t0` to `t1` and the sum of the terms' magnitudes.
pub(super) fn piece_integral(r: f64, a: f64, t0: f64, t1: f64) -> (f64, f64) {
    let lin = r * (t0.cos() - t1.cos());
    let log = a * a / r * ((0.5 * t1).tan() / (0.5 * t0).tan()).ln();
    (lin + log, lin.abs() + log.abs() + r + a * a / r)
}

/// Checks the fence angle and the start, then walks the contacts.
pub(super) fn checked_walk(
    h: &[Vec2],
    psi: f64,
    alpha: f64,
    tol: &Tolerances,
) -> Result<Walk, MechanicsError> {
    check_alpha(alpha, tol)?;
    check_psi(psi)?;
    walk(h, psi, tol)
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::*;
    use crate::geometry::polygon::Part;
    use approx::assert_relative_eq;

    fn part(v: &[(f64, f64)]) -> Part {
        crate::geometry::polygon::test_part("p", v, &Tolerances::default())
    }

    fn rect() -> Part {
        part(&[(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)])
    }

    #[test]
    fn contact_in_the_paper_frame_is_c_minus_cos_beta_sin_beta() {
        // The β mapping used for equation 45, against the paper-frame contact R(Θ) h.
        let tol = Tolerances::default();
        let p = rect();
        for (psi_deg, alpha_deg) in [(262.0, 90.0), (262.0, 70.0), (278.0, 70.0), (275.0, 120.0)] {
            let psi: f64 = f64::to_radians(psi_deg);
            let alpha = f64::to_radians(alpha_deg);
            let w = walk(p.hull(), psi, &tol).unwrap();
            let (v, from, _) = w.pieces[0];
            let h = p.hull()[v];
            let th = alpha + FRAC_PI_2 - from;
            let mut c = crate::math::rotate(h, th);
            let mut al = alpha;
            if w.sense == Rotation::Ccw {
                c.y = -c.y;
                al = PI - alpha;
            }
            // The contact is the paper frame's min of n·p: check the facing normal.
            let t = t_of(h, from, w.sense);
            let beta = match w.sense {
                Rotation::Ccw => t + alpha - FRAC_PI_2,
                _ => t + FRAC_PI_2 - alpha,
            };
            let r = h.norm();
            assert_relative_eq!(c.x, -r * beta.cos(), epsilon = 1e-9);
            assert_relative_eq!(c.y, r * beta.sin(), epsilon = 1e-9);
            assert!(angle::unit(al).dot(&c) > 0.0);
        }
    }
}
