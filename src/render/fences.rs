//! SVG top view of a fence design: the belt and its rails to scale, the fences, and the part
//! for a few entry orientations at first contact (grey), flush against each fence as it
//! reaches the tip (blue) and turned by the full exit bound as it leaves (orange); each
//! fence is numbered at its tip and described under the belt (rail, angle, position,
//! length, guaranteed distance, margin and exit windows).
//!
//! The positions are constructions, not a simulation: first contact is where the part,
//! carried along `+y` from the middle of the lane (or of the previous fence's hand-over),
//! first touches the fence line; the flush and leaving poses put the CM's foot on the tip
//! (the start of the exit turn) and turn the part about the tip by `0` and by the exit
//! bound. Hand-written SVG, no dependency.

use std::fmt::Write;

use crate::angle;
use crate::fences::{FenceDesign, Side};
use crate::geometry::polygon::Part;
use crate::math::{rotate, Vec2};
use crate::render::escape::escape;
use crate::tol::Tolerances;

/// The SVG document of `design` for `part`.
pub fn design_svg(part: &Part, design: &FenceDesign, tol: &Tolerances) -> String {
    let w = design.belt_width;
    let d = design.part_diameter;
    let y0 = -2.0 * d;
    let y1 = design.belt_length;
    let px = 900.0;
    let scale = (px / (y1 - y0)).min(500.0 / w);
    let (mx, my) = (40.0, 60.0);
    let width = 2.0 * mx + w * scale + 260.0;
    let height = 2.0 * my + (y1 - y0) * scale;
    // Belt y runs left to right on the page (downstream to the right), x runs down the page.
    let map = |p: Vec2| (mx + (p.y - y0) * scale, my + p.x * scale);
    let mut s = String::new();
    let (pw, ph) = (
        mx + (y1 - y0) * scale + mx + 40.0,
        my + w * scale + 24.0 + 32.0 * design.fences.len() as f64 + 40.0,
    );
    let _ = (width, height);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {pw:.1} {ph:.1}" width="{pw:.0}" height="{ph:.0}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="{pw:.1}" height="{ph:.1}" fill="white"/>"#
    );
    let _ = writeln!(
        s,
        r#"<text x="{mx}" y="20" font-size="14">{} on a belt {} {u} wide: {} fences, belt {:.1} {u}; motion →</text>"#,
        escape(&design.part),
        design.belt_width,
        design.fences.len(),
        design.belt_length,
        u = escape(&design.units)
    );
    // Belt and rails.
    let (a0, b0) = map(Vec2::new(0.0, y0));
    let (a1, b1) = map(Vec2::new(w, y1));
    let _ = writeln!(
        s,
        r##"<rect x="{a0:.2}" y="{b0:.2}" width="{:.2}" height="{:.2}" fill="#f4f4f4"/>"##,
        a1 - a0,
        b1 - b0
    );
    for x in [0.0, w] {
        let (p, q) = (map(Vec2::new(x, y0)), map(Vec2::new(x, y1)));
        let _ = writeln!(
            s,
            r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#333" stroke-width="3"/>"##,
            p.0, p.1, q.0, q.1
        );
    }
    let (e0, e1) = (
        map(Vec2::new(design.entry.0, y0)),
        map(Vec2::new(design.entry.1, y0)),
    );
    let _ = writeln!(
        s,
        r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#2a2" stroke-width="5"/><text x="{:.2}" y="{:.2}" fill="#2a2">entry lane</text>"##,
        e0.0,
        e0.1,
        e1.0,
        e1.1,
        e0.0 + 4.0,
        e1.1 + 12.0
    );
    let hull = part.hull();
    let poly = |s: &mut String, cm: Vec2, th: f64, color: &str, op: f64| {
        let pts: Vec<String> = hull
            .iter()
            .map(|h| {
                let (x, y) = map(cm + rotate(*h, th));
                format!("{x:.2},{y:.2}")
            })
            .collect();
        let _ = writeln!(
            s,
            r#"<polygon points="{}" fill="{color}" fill-opacity="{op}" stroke="{color}" stroke-width="1"/>"#,
            pts.join(" ")
        );
    };
    let f = crate::mechanics::push::push_function(part, tol);
    // A few entry orientations: the middle of the first three steps' classes.
    let first_phi = design.fences[0].push_angle_deg.to_radians();
    let mut entries: Vec<f64> = f
        .steps
        .iter()
        .take(3)
        .map(|st| first_phi + std::f64::consts::PI - 0.5 * (st.from + st.to))
        .collect();
    entries.dedup();
    let mut xs: Vec<f64> = entries
        .iter()
        .map(|_| 0.5 * (design.entry.0 + design.entry.1))
        .collect();
    let mut thetas = entries.clone();
    for (i, fence) in design.fences.iter().enumerate() {
        let b = fence.angle_deg.to_radians();
        let (sb, cb) = b.sin_cos();
        let (anchor, t, n) = match fence.side {
            Side::Left => (
                Vec2::new(0.0, fence.position),
                Vec2::new(sb, cb),
                Vec2::new(cb, -sb),
            ),
            Side::Right => (
                Vec2::new(w, fence.position),
                Vec2::new(-sb, cb),
                Vec2::new(-cb, -sb),
            ),
        };
        let tip = anchor + t * fence.length;
        let (p, q) = (map(anchor), map(tip));
        let _ = writeln!(
            s,
            r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="#000" stroke-width="3"/>"##,
            p.0, p.1, q.0, q.1
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}" font-size="13" font-weight="bold">{}</text>"#,
            q.0 - 4.0,
            q.1 + if fence.side == Side::Left {
                -10.0
            } else {
                22.0
            },
            i + 1
        );
        // The windows of one period (the others are congruent).
        let per = design.period_deg;
        let one: Vec<&(f64, f64)> = fence
            .exit_window_deg
            .iter()
            .filter(|w| w.0 < per - 1e-9)
            .collect();
        let windows: Vec<String> = one
            .iter()
            .map(|w| format!("{:.1}°..{:.1}°", w.0, w.1))
            .collect();
        let line0 = my + w * scale + 24.0 + 32.0 * i as f64;
        let _ = writeln!(
            s,
            r#"<text x="{mx}" y="{line0:.2}">fence {}: {} rail, {:.2}° to the motion, at {:.1} {u} along the belt, length {:.1} {u}, aligned within {:.1} {u} of belt travel</text>"#,
            i + 1,
            fence.side.name(),
            fence.angle_deg,
            fence.position,
            fence.length,
            fence.guaranteed_distance,
            u = escape(&design.units)
        );
        let _ = writeln!(
            s,
            r#"<text x="{:.2}" y="{:.2}">{}leaves the tip at θ in {}{}</text>"#,
            mx + 14.0,
            line0 + 14.0,
            fence
                .margin_deg
                .map(|m| format!("the windows entering it keep {m:.2}° from its breakpoints; "))
                .unwrap_or_default(),
            escape(&windows.join(", ")),
            if per < 360.0 - 1e-9 {
                format!(" (modulo the part's period {per:.1}°)")
            } else {
                String::new()
            }
        );
        let phi = fence.push_angle_deg.to_radians();
        for (k, th) in thetas.iter_mut().enumerate() {
            // First contact from x = xs[k].
            let heights: Vec<f64> = hull.iter().map(|h| n.dot(&rotate(*h, *th))).collect();
            let mh = heights.iter().copied().fold(f64::INFINITY, f64::min);
            let cx = xs[k];
            let y = anchor.y + (-mh - n.x * (cx - anchor.x)) / n.y;
            poly(&mut s, Vec2::new(cx, y), *th, "#888", 0.15);
            // Flush, the CM's foot at the tip.
            let psi = angle::normalize(phi + std::f64::consts::PI - *th);
            let Some(r) = f.eval(psi, tol.angle) else {
                continue;
            };
            let flush = angle::normalize(phi + std::f64::consts::PI - r);
            let rho = part.radius_function().eval(r);
            let cm_flush = tip + n * rho;
            poly(&mut s, cm_flush, flush, "#1f5fbf", 0.25);
            let turn = fence.exit_turn_bound_deg.to_radians() * fence.side.exit_sense();
            let cm_out = tip + rotate(cm_flush - tip, turn);
            poly(&mut s, cm_out, flush + turn, "#e08000", 0.2);
            *th = flush;
            xs[k] = tip.x;
        }
    }
    let _ = writeln!(
        s,
        r##"<text x="{mx}" y="{:.2}">grey: first contact; blue: flush, CM's foot at the tip; orange: turned by the exit bound. Exact replay and belt simulation: {} passes, {} failures.</text>"##,
        ph - 20.0,
        design.verification.simulation.passes,
        design.verification.simulation.failures
    );
    s.push_str("</svg>\n");
    s
}
