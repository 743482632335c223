//! SVG top view of a fence design: the belt and its rails to scale, the fences (the straight
//! section and the curved tail in one stroke, a dot at the tail's end), and the part for a
//! few entry orientations at first contact (grey), flush against each fence at the end of
//! its straight section (blue), flush at its tail's end (violet), and turned by the full exit
//! bound as it leaves the fence's end (orange); a red wedge at each fence's end, a part
//! diameter long, spans its exit window (the directions the held edge may point in as the
//! part leaves: narrow after a tail). Each fence is numbered at the end of its straight section and described
//! under the belt (rail, angle, position, length, guaranteed distance, its tail or that it
//! is straight, margin and exit windows), the last with the window the part leaves the
//! design in.
//!
//! The positions are constructions, not a simulation (`fence_pose.rs`): first contact
//! is where the part, carried along `+y` from the middle of the lane (or of the previous
//! fence's end), first touches the fence line; the flush poses put the CM's foot on the
//! end of the straight section and, for a tailed fence, on the tail's end with the edge
//! tangent to the tail there; the leaving pose turns the last flush pose about the fence's
//! end (tip or tail end) by the exit bound. Hand-written SVG, no dependency.

use std::fmt::Write;

use crate::angle;
use crate::fences::{Fence, FenceDesign, Side};
use crate::geometry::polygon::Part;
use crate::math::Vec2;
use crate::render::escape::escape;
use crate::render::fence_pose::{wedge, FencePoses, Outline, Pose};
use crate::tol::Tolerances;

/// Height of a text line, pixels.
const LINE: f64 = 14.0;

/// A generous average width of a character of the 11 px text, pixels: the page is as wide
/// as its longest line.
const CHAR_WIDTH: f64 = 6.4;

/// Indent of a fence's lines after its first, pixels.
const INDENT: f64 = 14.0;

/// The SVG document of `design` for `part`.
pub fn design_svg(part: &Part, design: &FenceDesign, tol: &Tolerances) -> String {
    let w = design.belt_width;
    let d = design.part_diameter;
    let y0 = -2.0 * d;
    let y1 = design.belt_length;
    let scale = (900.0 / (y1 - y0)).min(500.0 / w);
    let (mx, my) = (40.0, 60.0);
    // Belt y runs left to right on the page (downstream to the right), x runs down the page.
    let map = |p: Vec2| (mx + (p.y - y0) * scale, my + p.x * scale);
    let n_fences = design.fences.len();
    let outlines: Vec<Outline> = design.fences.iter().map(|f| Outline::of(f, w)).collect();
    // The text under the belt: (x, y, line, bold).
    let mut text: Vec<(f64, f64, String, bool)> = Vec::new();
    let mut y = my + w * scale + 24.0;
    for (i, (fence, outline)) in design.fences.iter().zip(&outlines).enumerate() {
        for (k, (line, bold)) in fence_lines(design, fence, outline, i)
            .into_iter()
            .enumerate()
        {
            let x = if k == 0 { mx } else { mx + INDENT };
            text.push((x, y, line, bold));
            y += LINE;
        }
        y += 6.0;
    }
    y += LINE;
    for line in [
        "grey: first contact; blue: flush, the CM's foot at the end of the straight section; \
         violet: flush at the tail's end (the dot), the edge tangent to the tail there;"
            .to_string(),
        "orange: turned about the fence's end (tip or tail end) by the exit bound; red wedge: \
         the exit window, the directions the held edge may leave the fence's end in."
            .to_string(),
        format!(
            "Exact replay and belt simulation: {} passes, {} failures.",
            design.verification.simulation.passes, design.verification.simulation.failures
        ),
    ] {
        text.push((mx, y, line, false));
        y += LINE;
    }
    let longest = text
        .iter()
        .map(|(x, _, l, _)| x + CHAR_WIDTH * l.chars().count() as f64)
        .fold(0.0, f64::max);
    let (pw, ph) = (
        (mx + (y1 - y0) * scale + mx + 40.0).max(longest + mx),
        y + 24.0,
    );
    let units = escape(&design.units);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {pw:.1} {ph:.1}" width="{pw:.0}" height="{ph:.0}" font-family="sans-serif" font-size="11">"#
    );
    let _ = writeln!(
        s,
        r#"<rect width="{pw:.1}" height="{ph:.1}" fill="white"/>"#
    );
    let tailed = design.fences.iter().filter(|f| f.tail.is_some()).count();
    let _ = writeln!(
        s,
        r#"<text x="{mx}" y="20" font-size="14">{} on a belt {} {units} wide: {n_fences} fence{} ({tailed} tailed), belt {:.1} {units}; motion →</text>"#,
        escape(&design.part),
        design.belt_width,
        if n_fences == 1 { "" } else { "s" },
        design.belt_length,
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
    let points = |pts: &[Vec2]| -> String {
        pts.iter()
            .map(|p| {
                let (x, y) = map(*p);
                format!("{x:.2},{y:.2}")
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    let poly = |s: &mut String, pose: &Pose, color: &str, op: f64| {
        let _ = writeln!(
            s,
            r#"<polygon points="{}" fill="{color}" fill-opacity="{op}" stroke="{color}" stroke-width="1"/>"#,
            points(&pose.hull(part))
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
    for (i, (fence, outline)) in design.fences.iter().zip(&outlines).enumerate() {
        // The straight section and the tail, one stroke.
        let mut stroke = vec![outline.anchor, outline.tip];
        stroke.extend(outline.tail.iter().skip(1));
        let _ = writeln!(
            s,
            r##"<polyline points="{}" fill="none" stroke="#000" stroke-width="3" stroke-linejoin="round"/>"##,
            points(&stroke)
        );
        let q = map(outline.tip);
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
        let phi = fence.push_angle_deg.to_radians();
        let n = crate::render::fence_pose::part_normal(fence.side, fence.angle_deg.to_radians());
        let hull = part.hull();
        for (k, th) in thetas.iter_mut().enumerate() {
            // First contact from x = xs[k].
            let mh = hull
                .iter()
                .map(|h| n.dot(&crate::math::rotate(*h, *th)))
                .fold(f64::INFINITY, f64::min);
            let cx = xs[k];
            let a = outline.anchor;
            let y = a.y + (-mh - n.x * (cx - a.x)) / n.y;
            poly(
                &mut s,
                &Pose {
                    cm: Vec2::new(cx, y),
                    theta: *th,
                },
                "#888",
                0.15,
            );
            let psi = angle::normalize(phi + std::f64::consts::PI - *th);
            let Some(r) = f.eval(psi, tol.angle) else {
                continue;
            };
            let poses = FencePoses::new(part, fence, outline, r);
            poly(&mut s, &poses.flush, "#1f5fbf", 0.25);
            if let Some(p) = &poses.flush_at_end {
                poly(&mut s, p, "#7b3fc4", 0.25);
            }
            poly(&mut s, &poses.leaving, "#e08000", 0.2);
            *th = poses.exit_theta();
            xs[k] = outline.end.x;
        }
        exit_wedge(&mut s, design, fence, outline, &map);
        // The tail's end, over the parts.
        if outline.tailed() {
            let e = map(outline.end);
            let _ = writeln!(
                s,
                r##"<circle cx="{:.2}" cy="{:.2}" r="4" fill="#000" stroke="white" stroke-width="1"/>"##,
                e.0, e.1
            );
        }
    }
    for (x, y, line, bold) in &text {
        let _ = writeln!(
            s,
            r#"<text x="{x:.2}" y="{y:.2}"{}>{}</text>"#,
            if *bold { r#" font-weight="bold""# } else { "" },
            escape(line)
        );
    }
    s.push_str("</svg>\n");
    s
}

/// The exit window's wedge at the end of `fence`, with its width.
fn exit_wedge(
    s: &mut String,
    design: &FenceDesign,
    fence: &Fence,
    outline: &Outline,
    map: &impl Fn(Vec2) -> (f64, f64),
) {
    let Some(width) = fence.exit_window_deg.first().map(|w| w.1 - w.0) else {
        return;
    };
    let pts = wedge(
        fence.side,
        outline.end,
        outline.end_angle,
        design.angle_tolerance_deg.to_radians(),
        width.to_radians(),
        design.part_diameter,
    );
    let text: Vec<String> = pts
        .iter()
        .map(|p| {
            let (x, y) = map(*p);
            format!("{x:.2},{y:.2}")
        })
        .collect();
    let _ = writeln!(
        s,
        r##"<polygon points="{}" fill="#d02020" fill-opacity="0.35" stroke="#d02020" stroke-width="1"/>"##,
        text.join(" ")
    );
    let mid = pts[1 + (pts.len() - 1) / 2];
    let far = outline.end + (mid - outline.end) * 1.15;
    let (x, y) = map(far);
    let _ = writeln!(
        s,
        r##"<text x="{x:.2}" y="{:.2}" fill="#d02020" stroke="white" stroke-width="3" paint-order="stroke">{width:.1}°</text>"##,
        y + 4.0
    );
}

/// The lines under the belt describing fence `i` (drawn as `outline`), with whether each
/// is bold.
fn fence_lines(
    design: &FenceDesign,
    fence: &Fence,
    outline: &Outline,
    i: usize,
) -> Vec<(String, bool)> {
    let u = &design.units;
    let mut out = Vec::new();
    out.push((
        format!(
            "fence {}: {} rail, {:.2}° to the motion, at {:.1} {u} along the belt, {} {:.1} {u}, \
             aligned within {:.1} {u} of belt travel",
            i + 1,
            fence.side.name(),
            fence.angle_deg,
            fence.position,
            if outline.tailed() {
                "straight section"
            } else {
                "length"
            },
            fence.length,
            fence.guaranteed_distance,
        ),
        false,
    ));
    let (end, shape) = match &fence.tail {
        Some(t) => (
            "tail's end",
            format!(
                "tailed: a curved tail {:.1} {u} long, {:.1} {u} across and {:.1} {u} along the \
                 belt, ending at {:.2}° to the motion; the part leaves its end turning by less \
                 than {:.2}°",
                t.length, t.across, t.along, t.end_angle_deg, fence.exit_turn_bound_deg
            ),
        ),
        None => (
            "tip",
            format!(
                "straight: the part leaves the tip turning by less than {:.2}°",
                fence.exit_turn_bound_deg
            ),
        ),
    };
    out.push((shape, false));
    // The windows of one period (the others are congruent).
    let per = design.period_deg;
    let windows: Vec<String> = fence
        .exit_window_deg
        .iter()
        .filter(|w| w.0 < per - 1e-9)
        .map(|w| format!("{:.1}°..{:.1}°", w.0, w.1))
        .collect();
    let modulo = if per < 360.0 - 1e-9 {
        format!(" (modulo the part's period {per:.1}°)")
    } else {
        String::new()
    };
    out.push((
        format!(
            "{}leaves the {end} at θ in {}{modulo}",
            fence
                .margin_deg
                .map(|m| format!("the windows entering it keep {m:.2}° from its breakpoints; "))
                .unwrap_or_default(),
            windows.join(", "),
        ),
        false,
    ));
    if i + 1 == design.fences.len() {
        let finals: Vec<String> = design
            .final_orientations_deg
            .iter()
            .map(|t| format!("{t:.2}°"))
            .collect();
        out.push((
            format!(
                "the part leaves the design in a window {:.2}° wide: within {:.2}° of {}",
                design.final_window_deg,
                0.5 * design.final_window_deg,
                finals.join(" or "),
            ),
            true,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::action::robust::PartTolerances;
    use crate::fences::sim::SimEvidence;
    use crate::fences::tail::{design_tail, TailSpec, TAIL_PIECES};
    use crate::fences::{design, straight_end, Belt, DesignOptions, FenceEvidence};
    use crate::testing::rect;

    /// Panics unless `svg` is one `<svg>` element whose tags all close, in order, with
    /// quoted attributes, no stray `<` or `&` in text, and no number in an attribute that
    /// is NaN or infinite.
    fn assert_well_formed(svg: &str) {
        let mut open: Vec<&str> = Vec::new();
        let mut rest = svg;
        let mut roots = 0;
        while let Some(i) = rest.find('<') {
            let text = &rest[..i];
            for (k, _) in text.match_indices('&') {
                let ent = &text[k..];
                assert!(
                    ["&amp;", "&lt;", "&gt;", "&quot;", "&apos;"]
                        .iter()
                        .any(|e| ent.starts_with(e)),
                    "a bare & in {text:?}"
                );
            }
            assert!(
                !open.is_empty() || text.trim().is_empty(),
                "text outside the root"
            );
            let j = rest[i..].find('>').expect("an unclosed tag") + i;
            let tag = &rest[i + 1..j];
            assert!(!tag.contains('<'), "a '<' inside the tag {tag:?}");
            assert_eq!(
                tag.matches('"').count() % 2,
                0,
                "unbalanced quotes in {tag:?}"
            );
            for value in tag.split('"').skip(1).step_by(2) {
                for token in value.split(|c: char| c.is_whitespace() || c == ',') {
                    if let Ok(x) = token.parse::<f64>() {
                        assert!(x.is_finite(), "{token} in {tag:?}");
                    }
                }
            }
            if let Some(name) = tag.strip_prefix('/') {
                assert_eq!(open.pop(), Some(name.trim()), "mismatched </{name}>");
            } else {
                let name = tag
                    .split(|c: char| c.is_whitespace() || c == '/')
                    .next()
                    .unwrap();
                assert!(!name.is_empty(), "an empty tag name");
                if open.is_empty() {
                    roots += 1;
                    assert_eq!(name, "svg");
                }
                if !tag.ends_with('/') {
                    open.push(name);
                }
            }
            rest = &rest[j + 1..];
        }
        assert!(open.is_empty(), "unclosed: {open:?}");
        assert!(rest.trim().is_empty());
        assert_eq!(roots, 1);
    }

    #[test]
    fn the_checker_accepts_well_formed_svg_and_refuses_the_rest() {
        assert_well_formed(r#"<svg a="1"><g><text x="2">a &amp; b</text></g><rect/></svg>"#);
        for bad in [
            "<svg><g></svg>",
            "<svg></g>",
            r#"<svg><rect x="NaN"/></svg>"#,
            r#"<svg><polygon points="1,inf"/></svg>"#,
            "<svg><text>a & b</text></svg>",
            "<svg/><svg/>",
        ] {
            let caught = std::panic::catch_unwind(|| assert_well_formed(bad)).is_err();
            assert!(caught, "{bad}");
        }
    }

    /// The point lists of the elements `<tag points="...">` of `svg`.
    fn point_lists(svg: &str, tag: &str) -> Vec<Vec<(f64, f64)>> {
        let head = format!("<{tag} points=\"");
        svg.match_indices(&head)
            .map(|(i, _)| {
                let body = &svg[i + head.len()..];
                let body = &body[..body.find('"').unwrap()];
                body.split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').unwrap();
                        (x.parse().unwrap(), y.parse().unwrap())
                    })
                    .collect()
            })
            .collect()
    }

    /// A two-fence design for `rect` built by hand: a tailed left fence (its tail from
    /// [`design_tail`]) and a straight right one, with windows as the replay states them.
    fn hand_built() -> (Part, FenceDesign) {
        let part = rect();
        let tol = Tolerances::default();
        let (beta, end, eps) = (32.5f64, 1.0f64, 0.5f64);
        let pt = PartTolerances::default_for(&part);
        let spec = TailSpec {
            beta: beta.to_radians(),
            end: end.to_radians(),
            angle_tolerance: eps.to_radians(),
            part_tolerances: pt,
            pieces: TAIL_PIECES,
        };
        let shape = design_tail(&part, &[0, 1, 2, 3], Side::Left, &spec, &tol).unwrap();
        let fence = |side: Side, beta: f64, position: f64, length: f64| Fence {
            side,
            angle_deg: beta,
            push_angle_deg: side.push_angle(beta.to_radians()).to_degrees(),
            position,
            length,
            guaranteed_distance: 250.0,
            exit_turn_bound_deg: beta,
            exit_window_deg: Vec::new(),
            margin_deg: None,
            tail: None,
        };
        let width = 800.0;
        let mut first = fence(Side::Left, beta, 0.0, 900.0);
        first.tail = Some(shape.to_tail(straight_end(&first, width)));
        first.exit_turn_bound_deg = end;
        first.exit_window_deg = vec![(88.5, 90.0), (178.5, 180.0), (268.5, 270.0), (358.5, 360.0)];
        let (_, along) = shape.extent();
        let mut second = fence(Side::Right, 60.0, 900.0 + along + 200.0, 400.0);
        second.exit_window_deg = vec![(30.0, 90.5), (210.0, 270.5)];
        second.margin_deg = Some(5.0);
        let belt_length = second.position + 400.0 * 0.5 + 60.0;
        let d = FenceDesign {
            kind: crate::action::kind::FileKind::Fences,
            part: "rect <&>".into(),
            geometry_hash: part.geometry_hash(),
            units: "mm".into(),
            belt_width: width,
            min_angle_deg: 5.0,
            max_angle_deg: 60.0,
            tail_end_deg: Some(end),
            entry: (60.0, 400.0),
            angle_tolerance_deg: eps,
            cm_tolerance: pt.cm,
            vertex_tolerance: pt.vertex,
            angle_allowance_deg: 0.0,
            symmetry_slack_deg: 0.0,
            start_margin_deg: 1.0,
            part_radius: part.radius(),
            part_diameter: 2.0 * part.radius(),
            fences: vec![first, second],
            belt_length,
            final_orientations_deg: vec![60.25, 240.25],
            final_window_deg: 60.5,
            period_deg: 180.0,
            verification: FenceEvidence {
                replay_verified: true,
                classes_checked: 4,
                min_margin_deg: Some(5.0),
                simulation: SimEvidence::default(),
            },
        };
        (part, d)
    }

    #[test]
    fn a_tailed_and_a_straight_fence_are_drawn_and_described() {
        let (part, d) = hand_built();
        let svg = design_svg(&part, &d, &Tolerances::default());
        assert_well_formed(&svg);
        assert!(svg.contains("rect &lt;&amp;&gt;"));
        // One stroke per fence: the tailed one through every sample of its tail.
        let strokes = point_lists(&svg, "polyline");
        assert_eq!(strokes.len(), 2);
        assert_eq!(strokes[0].len(), 2 + TAIL_PIECES * 4);
        assert_eq!(strokes[1].len(), 2);
        // The tail's end is marked, where the stroke ends.
        assert_eq!(svg.matches("<circle").count(), 1);
        let last = strokes[0].last().unwrap();
        assert!(svg.contains(&format!(r#"<circle cx="{:.2}" cy="{:.2}""#, last.0, last.1)));
        // Both wedges, with their widths.
        assert_eq!(svg.matches(r##"fill="#d02020" fill-opacity"##).count(), 2);
        assert!(svg.contains(">1.5°</text>") && svg.contains(">60.5°</text>"));
        assert!(svg.contains("tailed: a curved tail"));
        assert!(svg.contains("ending at 1.00° to the motion"));
        assert!(svg.contains("leaves the tail's end at θ in 88.5°..90.0°, 178.5°..180.0°"));
        assert!(svg.contains("straight: the part leaves the tip turning by less than 60.00°"));
        assert!(svg.contains(
            "leaves the design in a window 60.50° wide: within 30.25° of 60.25° or 240.25°"
        ));
        // Flush at the straight end and at the tail's end, and leaving, for the tailed fence.
        assert!(svg.contains(r##"fill="#7b3fc4""##));
        for poly in point_lists(&svg, "polygon") {
            assert!(poly.iter().all(|p| p.0.is_finite() && p.1.is_finite()));
        }
    }

    #[test]
    fn a_designed_design_draws() {
        // The belt simulation is skipped: the picture does not depend on it.
        let part = rect();
        let opts = DesignOptions {
            sim_passes: 0,
            ..DesignOptions::default()
        };
        let d = design(&part, &Belt::new(800.0), &opts).unwrap();
        let svg = design_svg(&part, &d, &opts.tolerances);
        assert_well_formed(&svg);
        let tailed = d.fences.iter().filter(|f| f.tail.is_some()).count();
        assert_eq!(svg.matches("<circle").count(), tailed);
        assert_eq!(svg.matches("<polyline").count(), d.fences.len());
        assert!(svg.contains(&format!(
            "leaves the design in a window {:.2}° wide",
            d.final_window_deg
        )));
    }
}
