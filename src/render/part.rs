//! SVG picture of a part: the polygon, its hull, the CM, the circumscribed disk and the
//! push-stable edges (left), and plots of the radius function `ρ(ψ)` and the width function
//! `w(ψ)` over `ψ ∈ [0°, 360°)` with the push and squeeze steps marked (right): breakpoints
//! as dashed red lines, the stable direction of each step as a green dot.
//!
//! Hand-written SVG, no dependency. The curves are drawn through the exact functions at
//! 721 angles (drawing only; nothing is computed from the samples).

use std::f64::consts::TAU;
use std::fmt::Write;

use crate::analysis::PartAnalysis;
use crate::angle;
use crate::geometry::{polygon::Part, radius::PiecewiseSinusoid};
use crate::mechanics::StepFunction;
use crate::render::escape::escape;
use crate::tol::Tolerances;

const W: f64 = 1000.0;
const H: f64 = 480.0;

/// The SVG document for `part` and its analysis.
pub fn part_svg(part: &Part, analysis: &PartAnalysis, tol: &Tolerances) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {W} {H}" width="{W}" height="{H}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(s, r#"<rect width="{W}" height="{H}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="10" y="20" font-size="15">{} — area {:.3} {u}², a = {:.3} {u}, symmetry {}</text>"#,
        escape(part.name()),
        part.area(),
        part.radius(),
        analysis.symmetry_order,
        u = escape(part.units())
    );
    draw_part(&mut s, part, analysis);
    let rho = part.radius_function();
    let w = part.diameter_function(tol);
    plot(
        &mut s,
        &rho,
        &analysis.push,
        "radius ρ(ψ), push steps",
        450.0,
        40.0,
    );
    plot(
        &mut s,
        &w,
        &analysis.squeeze,
        "width w(ψ), squeeze steps",
        450.0,
        260.0,
    );
    s.push_str("</svg>\n");
    s
}

fn draw_part(s: &mut String, part: &Part, analysis: &PartAnalysis) {
    let (cx, cy, half) = (220.0, 250.0, 190.0);
    let a = part.radius();
    let k = half / a;
    let cm = part.center_of_mass();
    let map = |x: f64, y: f64| (cx + (x - cm.x) * k, cy - (y - cm.y) * k);
    let _ = writeln!(
        s,
        r##"<circle cx="{cx}" cy="{cy}" r="{half}" fill="none" stroke="#999" stroke-dasharray="4 3"/>"##
    );
    let pts: Vec<String> = part
        .vertices()
        .iter()
        .map(|v| {
            let (x, y) = map(v.x, v.y);
            format!("{x:.2},{y:.2}")
        })
        .collect();
    let _ = writeln!(
        s,
        r##"<polygon points="{}" fill="#cde" stroke="#246" stroke-width="1"/>"##,
        pts.join(" ")
    );
    let hull: Vec<String> = part
        .hull()
        .iter()
        .map(|v| format!("{:.2},{:.2}", cx + v.x * k, cy - v.y * k))
        .collect();
    let _ = writeln!(
        s,
        r##"<polygon points="{}" fill="none" stroke="#555" stroke-dasharray="6 3"/>"##,
        hull.join(" ")
    );
    let m = part.hull().len();
    for e in &analysis.stable_edges {
        let (p, q) = (part.hull()[e.hull_edge], part.hull()[(e.hull_edge + 1) % m]);
        let _ = writeln!(
            s,
            r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#1a1" stroke-width="3"/>"##,
            cx + p.x * k,
            cy - p.y * k,
            cx + q.x * k,
            cy - q.y * k
        );
    }
    let _ = writeln!(
        s,
        r##"<path d="M{} {cy} h10 M{cx} {} v10" stroke="#c00" stroke-width="2"/><circle cx="{cx}" cy="{cy}" r="3" fill="#c00"/>"##,
        cx - 5.0,
        cy - 5.0
    );
    let _ = writeln!(
        s,
        r##"<text x="10" y="{}" fill="#333">polygon (blue), hull (dashed), CM (red), disk of radius a (grey), push-stable edges (green)</text>"##,
        H - 8.0
    );
}

fn plot(
    s: &mut String,
    f: &PiecewiseSinusoid,
    steps: &StepFunction,
    title: &str,
    x0: f64,
    y0: f64,
) {
    let (pw, ph) = (520.0, 170.0);
    let n = 720;
    let vals: Vec<f64> = (0..=n).map(|i| f.eval(TAU * i as f64 / n as f64)).collect();
    let hi = vals
        .iter()
        .cloned()
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let sx = |psi: f64| x0 + pw * angle::normalize(psi) / TAU;
    let sy = |v: f64| y0 + ph - ph * v / (1.05 * hi);
    let _ = writeln!(
        s,
        r##"<rect x="{x0}" y="{y0}" width="{pw}" height="{ph}" fill="none" stroke="#333"/><text x="{x0}" y="{}">{}</text>"##,
        y0 - 4.0,
        escape(title)
    );
    for deg in (0..=360).step_by(90) {
        let x = x0 + pw * deg as f64 / 360.0;
        let _ = writeln!(
            s,
            r##"<text x="{x:.1}" y="{}" text-anchor="middle" fill="#555">{deg}°</text>"##,
            y0 + ph + 14.0
        );
    }
    let path: Vec<String> = vals
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let x = x0 + pw * i as f64 / n as f64;
            format!("{}{x:.2} {:.2}", if i == 0 { "M" } else { "L" }, sy(v))
        })
        .collect();
    let _ = writeln!(
        s,
        r##"<path d="{}" fill="none" stroke="#246" stroke-width="1.5"/>"##,
        path.join(" ")
    );
    for st in &steps.steps {
        let x = sx(st.from);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.2}" y1="{y0}" x2="{x:.2}" y2="{}" stroke="#c00" stroke-dasharray="3 3"/>"##,
            y0 + ph
        );
        let _ = writeln!(
            s,
            r##"<circle cx="{:.2}" cy="{:.2}" r="3.5" fill="#1a1"/>"##,
            sx(st.result),
            sy(f.eval(st.result))
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::parse_part;

    #[test]
    fn svg_marks_every_step_and_stable_edge() {
        let p = parse_part(
            r#"Part(name: "r<1>", units: "mm", vertices: [(0, 0), (60, 0), (60, 25), (0, 25)])"#,
            "r",
        )
        .unwrap();
        let tol = Tolerances::default();
        let a = PartAnalysis::new(&p, &tol);
        let svg = part_svg(&p, &a, &tol);
        assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        assert!(svg.contains("r&lt;1&gt;"));
        // 4 push steps + 4 squeeze steps: one green dot each.
        assert_eq!(svg.matches(r##"fill="#1a1""##).count(), 8);
        // 4 stable edges drawn.
        assert_eq!(svg.matches(r##"stroke="#1a1""##).count(), 4);
    }
}
