//! SVG picture of a grasp ([`crate::grasp`]): the part between the jaws at first contact
//! (left: the pushing jaw below, touching it; the other jaw the opening `W` above) and
//! aligned (middle: the pushing jaw has advanced the guaranteed push `D`, the other jaw is
//! `W − κ·D` above it), then the guaranteed ranges of initial world orientations on a
//! circle (right: green arcs, each with the orientation it aligns to as a dot; red ticks
//! at the unstable equilibria, where ranges end).
//!
//! Hand-written SVG, no dependency; drawing only, nothing is computed from it.

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt::Write;

use crate::angle;
use crate::grasp::{theta_of, GraspModel, GuaranteedRange, Verdict};
use crate::math::{rotate_sc, Vec2};
use crate::render::escape::escape;

const W: f64 = 1000.0;
const H: f64 = 440.0;

/// The SVG document: the part at the verdict's orientation (or at the outer end of the
/// widest guaranteed range when there is none), its ranges for `opening` and `kappa`.
pub fn grasp_svg(
    model: &GraspModel<'_>,
    opening: f64,
    kappa: f64,
    ranges: &[GuaranteedRange],
    verdict: Option<&Verdict>,
    convergence: Option<f64>,
) -> String {
    let part = model.part();
    let theta0 = verdict.map(|v| v.theta).unwrap_or_else(|| {
        ranges
            .iter()
            .max_by(|a, b| a.measure().total_cmp(&b.measure()))
            .map_or(0.0, |r| r.from)
    });
    let v = verdict
        .copied()
        .unwrap_or_else(|| model.verdict(theta0, opening, kappa));
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {W} {H}" width="{W}" height="{H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="10" y="20" font-size="15">{} between frictionless parallel jaws: opening {:.3} {u}, closure ratio κ = {:.4}</text>"#,
        escape(part.name()),
        opening,
        kappa,
        u = escape(part.units())
    );
    // Both jaw panels share one scale: the opening plus a margin fits 300 px.
    let k = 300.0 / (opening + 0.4 * part.radius()).max(2.2 * part.radius());
    let d = v.guaranteed_distance;
    let title0 = format!(
        "first contact at θ = {:.2}°: {}",
        v.theta.to_degrees(),
        if v.guaranteed {
            "guaranteed"
        } else {
            "not guaranteed"
        }
    );
    jaws_panel(&mut s, model, v.theta, opening, 170.0, k, &title0, None);
    motion_arrows(&mut s, 170.0, opening * k, kappa, convergence);
    if let Some(tf) = v.theta_final {
        let gap = opening - kappa * d;
        let title1 = if d.is_finite() {
            format!(
                "aligned at {:.2}° after D = {:.3}: jaws {:.3} apart",
                tf.to_degrees(),
                d,
                gap
            )
        } else {
            "no finite push is guaranteed".to_string()
        };
        jaws_panel(&mut s, model, tf, gap.max(0.0), 500.0, k, &title1, Some(d));
    }
    circle_panel(&mut s, model, ranges);
    s.push_str("</svg>\n");
    s
}

#[allow(clippy::too_many_arguments)]
fn jaws_panel(
    s: &mut String,
    model: &GraspModel<'_>,
    theta: f64,
    gap: f64,
    cx: f64,
    k: f64,
    title: &str,
    push: Option<f64>,
) {
    let part = model.part();
    let cm = part.center_of_mass();
    let (sn, cs) = theta.sin_cos();
    let world = |p: Vec2| rotate_sc(p - cm, sn, cs);
    let pts: Vec<Vec2> = part.vertices().iter().map(|&p| world(p)).collect();
    let low = pts.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    // The pushing jaw at y = low, drawn at screen y = 380.
    let base = 380.0;
    let map = |p: Vec2| (cx + p.x * k, base - (p.y - low) * k);
    let poly: Vec<String> = pts
        .iter()
        .map(|&p| {
            let (x, y) = map(p);
            format!("{x:.2},{y:.2}")
        })
        .collect();
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="50" text-anchor="middle">{}</text>"##,
        cx,
        escape(title)
    );
    let _ = writeln!(
        s,
        r##"<polygon points="{}" fill="#cfe0f5" stroke="#234" stroke-width="1.2"/>"##,
        poly.join(" ")
    );
    let (x0, y0) = map(Vec2::new(0.0, 0.0));
    let _ = writeln!(
        s,
        r##"<circle cx="{x0:.2}" cy="{y0:.2}" r="3" fill="#234"/>"##
    );
    let half = 150.0;
    let _ = writeln!(
        s,
        r##"<rect x="{:.1}" y="{base:.1}" width="{:.1}" height="10" fill="#555"/>"##,
        cx - half,
        2.0 * half
    );
    let top = base - gap * k;
    let _ = writeln!(
        s,
        r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="10" fill="#555"/>"##,
        cx - half,
        top - 10.0,
        2.0 * half
    );
    let _ = writeln!(
        s,
        r##"<text x="{:.1}" y="{:.1}">pushing jaw ↑</text><text x="{:.1}" y="{:.1}">other jaw, {:.3} above</text>"##,
        cx - half,
        base + 25.0,
        cx - half,
        top - 15.0,
        gap
    );
    if let Some(d) = push.filter(|d| d.is_finite()) {
        let _ = writeln!(
            s,
            r##"<text x="{:.1}" y="{:.1}" fill="#555">pushed D = {:.3} from first contact</text>"##,
            cx + 10.0,
            base + 25.0,
            d
        );
    }
}

/// The jaws' motion at first contact: the pushing jaw head-on; the other jaw towards it,
/// for the hinge grasp along its path at `γ` to the faces.
fn motion_arrows(s: &mut String, cx: f64, gap_px: f64, kappa: f64, convergence: Option<f64>) {
    let base = 380.0;
    let top = base - gap_px;
    let _ = writeln!(
        s,
        r##"<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" orient="auto"><path d="M0,0 L10,5 L0,10 z" fill="#a40"/></marker></defs>"##
    );
    let x1 = cx - 110.0;
    let _ = writeln!(
        s,
        r##"<line x1="{x1:.1}" y1="{:.1}" x2="{x1:.1}" y2="{:.1}" stroke="#a40" stroke-width="2" marker-end="url(#arrow)"/>"##,
        base + 55.0,
        base + 14.0
    );
    let (dx, dy, label) = match convergence {
        Some(g) => (
            g.cos(),
            g.sin(),
            format!(
                "hinge grasp: both jaws at speed v, the other along a path at γ = {:.1}° to the faces: κ = 1 + sin γ = {kappa:.3}",
                g.to_degrees()
            ),
        ),
        None => (0.0, 1.0, format!("the jaws' separation shrinks κ = {kappa:.3} per unit push")),
    };
    let (x2, y2) = (cx + 60.0, top - 60.0);
    let _ = writeln!(
        s,
        r##"<line x1="{x2:.1}" y1="{y2:.1}" x2="{:.1}" y2="{:.1}" stroke="#a40" stroke-width="2" marker-end="url(#arrow)"/>"##,
        x2 + 45.0 * dx,
        y2 + 45.0 * dy
    );
    let _ = writeln!(
        s,
        r##"<text x="10" y="{:.1}" fill="#a40" font-size="11">{}</text>"##,
        H - 10.0,
        escape(&label)
    );
}

fn circle_panel(s: &mut String, model: &GraspModel<'_>, ranges: &[GuaranteedRange]) {
    let (cx, cy, r) = (850.0, 230.0, 120.0);
    // World orientation θ drawn counter-clockwise from the right.
    let at = |t: f64, rr: f64| (cx + rr * t.cos(), cy - rr * t.sin());
    let _ = writeln!(
        s,
        r##"<text x="{cx}" y="50" text-anchor="middle">guaranteed initial orientations θ</text>"##
    );
    let _ = writeln!(
        s,
        r##"<circle cx="{cx}" cy="{cy}" r="{r}" fill="none" stroke="#bbb" stroke-width="6"/>"##
    );
    for q in 0..4 {
        let t = q as f64 * FRAC_PI_2;
        let (x, y) = at(t, r + 22.0);
        let _ = writeln!(
            s,
            r##"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{}°</text>"##,
            y + 4.0,
            q * 90
        );
    }
    for bp in model.push_function().breakpoints() {
        let t = theta_of(bp);
        let (x1, y1) = at(t, r - 9.0);
        let (x2, y2) = at(t, r + 9.0);
        let _ = writeln!(
            s,
            r##"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="#c33" stroke-width="1.5"/>"##
        );
    }
    let mut total = 0.0;
    for g in ranges {
        total += g.measure();
        let (x1, y1) = at(g.from, r);
        let (x2, y2) = at(g.to, r);
        let large = if g.measure() > PI { 1 } else { 0 };
        let _ = writeln!(
            s,
            r##"<path d="M {x1:.2} {y1:.2} A {r} {r} 0 {large} 0 {x2:.2} {y2:.2}" fill="none" stroke="#2a2" stroke-width="8"/>"##
        );
        let (x, y) = at(angle::normalize(g.aligned), r - 20.0);
        let _ = writeln!(
            s,
            r##"<circle cx="{x:.2}" cy="{y:.2}" r="3" fill="#2a2"/>"##
        );
    }
    let _ = writeln!(
        s,
        r##"<text x="{cx}" y="{:.1}" text-anchor="middle">green: guaranteed ({:.2}° in all); dot: aligned pose; red: unstable equilibria</text>"##,
        cy + r + 50.0,
        total.to_degrees()
    );
}
