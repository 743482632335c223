//! SVG picture of a fence alignment: on the left the part in the paper frame (fence moving
//! along +x) at its start and end poses, the fence face, and the COR loci of the
//! circumscribed disk swept over the rotation; on the right the fence advance against the
//! rotation for the exact bound and for every simulated support. Hand-written SVG.

use std::fmt::Write as _;

use crate::math::Vec2;
use crate::render::escape::escape;
use crate::tol::PLOT_EXTENT_FLOOR;

/// At most this many simulated curves are drawn.
pub(crate) const MAX_CURVES: usize = 2000;

/// What the picture shows (paper frame, lengths in the part's units, CM of the start pose at
/// the origin).
#[derive(Debug, Clone, Default)]
pub struct AlignPicture {
    /// Title line.
    pub title: String,
    /// Outline at the start (closed polygon; for the disk, points on the circle).
    pub start_outline: Vec<Vec2>,
    /// Outline at the end.
    pub end_outline: Vec<Vec2>,
    /// Contact at the start.
    pub start_contact: Vec2,
    /// Fence face angle `α` (radians).
    pub alpha: f64,
    /// COR-locus boundaries swept over the rotation (about the start CM).
    pub loci: Vec<Vec<Vec2>>,
    /// The exact bound, `(|rotation| rad, advance)`.
    pub bound: Vec<(f64, f64)>,
    /// Simulated curves, `(|rotation| rad, advance)` each.
    pub simulated: Vec<Vec<(f64, f64)>>,
}

fn poly(o: &mut String, pts: &[(f64, f64)], closed: bool, style: &str) {
    if pts.is_empty() {
        return;
    }
    let d: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
    let tag = if closed { "polygon" } else { "polyline" };
    let _ = writeln!(o, r#"<{tag} points="{}" {style}/>"#, d.join(" "));
}

/// Renders the picture as an SVG document.
pub fn align_svg(p: &AlignPicture) -> String {
    let mut o = String::new();
    let (w, h) = (1200.0, 620.0);
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let _ = writeln!(
        o,
        r#"<text x="20" y="26" font-size="16">{}</text>"#,
        escape(&p.title)
    );
    // Left panel: poses and loci, clipped to a box around the part.
    let a = p
        .start_outline
        .iter()
        .chain(&p.end_outline)
        .map(|v| v.norm())
        .fold(PLOT_EXTENT_FLOOR, f64::max);
    let half = 2.2 * a;
    let (cx, cy, size) = (300.0, 330.0, 540.0);
    let s = size / (2.0 * half);
    let px = |v: Vec2| (cx + v.x * s, cy - v.y * s);
    let _ = writeln!(
        o,
        r##"<clipPath id="left"><rect x="{}" y="{}" width="{size}" height="{size}"/></clipPath><rect x="{}" y="{}" width="{size}" height="{size}" fill="none" stroke="#ccc"/>"##,
        cx - size / 2.0,
        cy - size / 2.0,
        cx - size / 2.0,
        cy - size / 2.0
    );
    let _ = writeln!(o, r#"<g clip-path="url(#left)">"#);
    for (j, l) in p.loci.iter().enumerate() {
        let t = if p.loci.len() > 1 {
            j as f64 / (p.loci.len() - 1) as f64
        } else {
            0.0
        };
        let col = format!(
            "rgb({},{},{})",
            (40.0 + 200.0 * t) as u8,
            80,
            (220.0 - 180.0 * t) as u8
        );
        let pts: Vec<_> = l.iter().map(|v| px(*v)).collect();
        poly(
            &mut o,
            &pts,
            true,
            &format!(r#"fill="none" stroke="{col}" stroke-width="1" opacity="0.7""#),
        );
    }
    // Fence face through the start contact.
    let t = Vec2::new(p.alpha.cos(), p.alpha.sin());
    let (f0, f1) = (
        px(p.start_contact - 3.0 * a * t),
        px(p.start_contact + 3.0 * a * t),
    );
    let _ = writeln!(
        o,
        r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#444" stroke-width="3"/>"##,
        f0.0, f0.1, f1.0, f1.1
    );
    let sp: Vec<_> = p.start_outline.iter().map(|v| px(*v)).collect();
    poly(
        &mut o,
        &sp,
        true,
        r##"fill="#9cf" fill-opacity="0.3" stroke="#06c" stroke-width="2""##,
    );
    let ep: Vec<_> = p.end_outline.iter().map(|v| px(*v)).collect();
    poly(
        &mut o,
        &ep,
        true,
        r##"fill="none" stroke="#c30" stroke-width="2" stroke-dasharray="6,4""##,
    );
    let (ccx, ccy) = px(Vec2::zeros());
    let (kx, ky) = px(p.start_contact);
    let _ = writeln!(
        o,
        r##"<circle cx="{ccx:.1}" cy="{ccy:.1}" r="4" fill="black"/><circle cx="{kx:.1}" cy="{ky:.1}" r="5" fill="#c30"/></g>"##
    );
    let _ = writeln!(
        o,
        r##"<text x="40" y="{}" fill="#06c">start pose (filled)</text><text x="190" y="{}" fill="#c30">end pose about the CM (dashed)</text><text x="40" y="{}">fence face (thick), moving along +x; COR loci of the disk: blue (start) to red (end)</text>"##,
        h - 24.0,
        h - 24.0,
        h - 8.0
    );
    // Right panel: advance vs rotation.
    let (x0, y0, pw, ph) = (640.0, 80.0, 520.0, 460.0);
    let rmax = p
        .bound
        .iter()
        .chain(p.simulated.iter().flatten())
        .map(|q| q.0)
        .fold(PLOT_EXTENT_FLOOR, f64::max);
    let amax = p
        .bound
        .iter()
        .chain(p.simulated.iter().flatten())
        .map(|q| q.1)
        .fold(PLOT_EXTENT_FLOOR, f64::max);
    let q = |(r, x): (f64, f64)| (x0 + r / rmax * pw, y0 + ph - x / amax * ph);
    let _ = writeln!(
        o,
        r##"<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="#888"/><text x="{x0}" y="{}">rotation (0 to {:.2}°)</text><text x="{x0}" y="{}">fence advance (0 to {:.4})</text>"##,
        y0 + ph + 20.0,
        rmax.to_degrees(),
        y0 - 8.0,
        amax
    );
    for c in p.simulated.iter().take(MAX_CURVES) {
        let pts: Vec<_> = c.iter().map(|v| q(*v)).collect();
        poly(
            &mut o,
            &pts,
            false,
            r##"fill="none" stroke="#999" stroke-width="0.6" opacity="0.5""##,
        );
    }
    let pts: Vec<_> = p.bound.iter().map(|v| q(*v)).collect();
    poly(
        &mut o,
        &pts,
        false,
        r##"fill="none" stroke="#c00" stroke-width="2.5""##,
    );
    let _ = writeln!(
        o,
        r##"<text x="{}" y="{}" fill="#c00">exact bound (red)</text><text x="{}" y="{}" fill="#666">{} simulated supports (grey)</text>"##,
        x0 + 10.0,
        y0 + 20.0,
        x0 + 10.0,
        y0 + 38.0,
        p.simulated.len()
    );
    let _ = writeln!(o, "</svg>");
    o
}
