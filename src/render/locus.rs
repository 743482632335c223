//! SVG picture of a COR locus (the paper's figures 2-3 and 5-6): the disk, the CM, the
//! contact and the pushed edge, the push direction, the locus boundary, its tip and `r_min`,
//! and sampled CORs as dots, with axes in units of the disk radius and a legend, readable
//! without the paper. Hand-written SVG, no dependency.

use std::fmt::Write as _;

use crate::angle;
use crate::math::Vec2;
use crate::mechanics::locus::{LocusBoundary, PushGeometry};
use crate::tol::Tolerances;
use crate::tol::TICK_AT_ZERO;

/// At most this many sampled CORs are drawn (the rest would only grow the file).
pub const MAX_DOTS: usize = 20_000;

/// Renders the locus of `geometry` as an SVG document. `boundary` is `None` for translation
/// (the locus is at infinity: the picture then says so). `samples` are drawn as dots (at most
/// [`MAX_DOTS`]); samples more than 3 disk radii beyond the picture are skipped.
pub fn locus_svg(
    geometry: &PushGeometry,
    boundary: Option<&LocusBoundary>,
    samples: &[Vec2],
    tol: &Tolerances,
) -> String {
    let a = geometry.a();
    let c = geometry.c();
    // Extent: disk, contact, boundary.
    let mut lo = Vec2::new(-a, -a);
    let mut hi = Vec2::new(a, a);
    let mut grow = |p: &Vec2| {
        lo = lo.inf(p);
        hi = hi.sup(p);
    };
    grow(&c);
    if let Some(b) = boundary {
        for p in b.points() {
            grow(p);
        }
    }
    let pad = 0.15 * (hi - lo).max();
    lo -= Vec2::new(pad, pad);
    hi += Vec2::new(pad, pad);
    let width = 820.0;
    let margin = 60.0;
    let s = (width - 2.0 * margin) / (hi.x - lo.x).max(hi.y - lo.y);
    // Wide enough for the title and the labels right of the plot.
    let w = ((hi.x - lo.x) * s + 2.0 * margin).max(1080.0);
    let h = (hi.y - lo.y) * s + 2.0 * margin + 70.0;
    let px =
        |p: Vec2| -> (f64, f64) { (margin + (p.x - lo.x) * s, margin + 70.0 + (hi.y - p.y) * s) };
    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.0}" height="{h:.0}" viewBox="0 0 {w:.0} {h:.0}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(o, r#"<rect width="100%" height="100%" fill="white"/>"#);
    // Title and legend.
    let rot = geometry.rotation(tol).as_str();
    let _ = writeln!(
        o,
        r#"<text x="{margin}" y="24" font-size="16">COR locus of a pushed disk (Peshkin &amp; Sanderson 1985): a = {a}, c = ({:.4}, {:.4}), edge angle α = {:.2}°, rotation {rot}</text>"#,
        c.x,
        c.y,
        geometry.alpha().to_degrees()
    );
    let _ = writeln!(
        o,
        r#"<text x="{margin}" y="46">every center of rotation (COR) of the disk for any support distribution lies inside the blue boundary;</text>
<text x="{margin}" y="64">gray dots: CORs of random supports; the pusher moves along +x</text>"#
    );
    // Grid / axes in units of a.
    let (x0, y0) = px(Vec2::zeros());
    let (xl, _) = px(Vec2::new(lo.x, 0.0));
    let (xr, _) = px(Vec2::new(hi.x, 0.0));
    let (_, yt) = px(Vec2::new(0.0, hi.y));
    let (_, yb) = px(Vec2::new(0.0, lo.y));
    let _ = writeln!(
        o,
        "<line x1=\"{xl:.1}\" y1=\"{y0:.1}\" x2=\"{xr:.1}\" y2=\"{y0:.1}\" stroke=\"#999\"/>"
    );
    let _ = writeln!(
        o,
        "<line x1=\"{x0:.1}\" y1=\"{yt:.1}\" x2=\"{x0:.1}\" y2=\"{yb:.1}\" stroke=\"#999\"/>"
    );
    let _ = writeln!(
        o,
        "<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\" fill=\"#555\">x (push →)</text>",
        xr - 4.0,
        y0 - 6.0
    );
    let _ = writeln!(
        o,
        "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#555\">y</text>",
        x0 + 6.0,
        yt + 12.0
    );
    let step = nice_step((hi.x - lo.x).max(hi.y - lo.y) / 8.0);
    let mut t = (lo.x / step).ceil() * step;
    while t <= hi.x {
        if t.abs() > TICK_AT_ZERO * step {
            let (x, y) = px(Vec2::new(t, 0.0));
            let _ = writeln!(
                o,
                "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#999\"/><text x=\"{x:.1}\" y=\"{:.1}\" text-anchor=\"middle\" font-size=\"11\" fill=\"#555\">{}</text>",
                y - 4.0,
                y + 4.0,
                y + 16.0,
                fmt_tick(t)
            );
        }
        t += step;
    }
    let mut t = (lo.y / step).ceil() * step;
    while t <= hi.y {
        if t.abs() > TICK_AT_ZERO * step {
            let (x, y) = px(Vec2::new(0.0, t));
            let _ = writeln!(
                o,
                "<line x1=\"{:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#999\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" fill=\"#555\">{}</text>",
                x - 4.0,
                x + 4.0,
                x + 6.0,
                y + 4.0,
                fmt_tick(t)
            );
        }
        t += step;
    }
    // Disk.
    let _ = writeln!(
        o,
        "<circle cx=\"{x0:.1}\" cy=\"{y0:.1}\" r=\"{:.1}\" fill=\"#f4f4f4\" stroke=\"#333\" stroke-dasharray=\"5,4\"/>",
        a * s
    );
    let (dx, dy) = px(Vec2::new(
        a * std::f64::consts::FRAC_1_SQRT_2,
        a * std::f64::consts::FRAC_1_SQRT_2,
    ));
    let _ = writeln!(
        o,
        "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#333\">disk, radius a</text>",
        dx + 4.0,
        dy - 4.0
    );
    // Samples.
    let lim_lo = lo - Vec2::new(3.0 * a, 3.0 * a);
    let lim_hi = hi + Vec2::new(3.0 * a, 3.0 * a);
    for p in samples.iter().take(MAX_DOTS) {
        if p.x < lim_lo.x || p.y < lim_lo.y || p.x > lim_hi.x || p.y > lim_hi.y {
            continue;
        }
        let (x, y) = px(*p);
        let _ = writeln!(
            o,
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"1.1\" fill=\"#888\" fill-opacity=\"0.6\"/>"
        );
    }
    // Boundary, tip, r_min.
    match boundary {
        Some(b) => {
            let mut d = String::new();
            for (i, p) in b.points().iter().enumerate() {
                let (x, y) = px(*p);
                let _ = write!(d, "{}{x:.2},{y:.2} ", if i == 0 { "M" } else { "L" });
            }
            d.push('Z');
            let _ = writeln!(
                o,
                "<path d=\"{d}\" fill=\"none\" stroke=\"#1f5fbf\" stroke-width=\"2\"/>"
            );
            if let (Some(tip), Some(rmin)) = (geometry.tip_point(tol), geometry.r_min_point(tol)) {
                let on_boundary = geometry.lever(tol).is_some_and(|k| k < a);
                if on_boundary {
                    mark(&mut o, px(tip), "#c0392b", "tip r_tip = a²/(α·c)");
                }
                mark(&mut o, px(rmin), "#27ae60", "r_min");
            }
        }
        None => {
            let _ = writeln!(
                o,
                "<text x=\"{margin}\" y=\"64\" fill=\"#c0392b\">α·c = 0: pure translation, the whole COR locus is at infinity</text>"
            );
        }
    }
    // CM, contact, edge, push arrow.
    mark(&mut o, (x0, y0), "#000", "CM");
    let u = angle::unit(geometry.alpha());
    let (e1x, e1y) = px(c - 0.6 * a * u);
    let (e2x, e2y) = px(c + 0.6 * a * u);
    let _ = writeln!(
        o,
        "<line x1=\"{e1x:.1}\" y1=\"{e1y:.1}\" x2=\"{e2x:.1}\" y2=\"{e2y:.1}\" stroke=\"#8e44ad\" stroke-width=\"3\"/>"
    );
    let (cx, cy) = px(c);
    let _ = writeln!(
        o,
        "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#8e44ad\">pushed edge (angle α)</text>",
        e2x + 4.0,
        e2y
    );
    let al = 0.35 * a * s;
    let _ = writeln!(
        o,
        "<line x1=\"{:.1}\" y1=\"{cy:.1}\" x2=\"{:.1}\" y2=\"{cy:.1}\" stroke=\"#e67e22\" stroke-width=\"2\"/><polygon points=\"{:.1},{cy:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"#e67e22\"/>",
        cx - al - 8.0,
        cx - 8.0,
        cx - 2.0,
        cx - 10.0,
        cy - 4.0,
        cx - 10.0,
        cy + 4.0
    );
    mark(&mut o, (cx, cy), "#e67e22", "contact c (pusher)");
    o.push_str("</svg>\n");
    o
}

fn mark(o: &mut String, (x, y): (f64, f64), color: &str, label: &str) {
    let _ = writeln!(
        o,
        "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"4\" fill=\"{color}\"/><text x=\"{:.1}\" y=\"{:.1}\" fill=\"{color}\">{label}</text>",
        x + 6.0,
        y - 6.0
    );
}

fn nice_step(raw: f64) -> f64 {
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let f = if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    };
    f * p
}

fn fmt_tick(t: f64) -> String {
    let s = format!("{t:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svg_has_the_pieces_and_no_nan() {
        let tol = Tolerances::default();
        let g = PushGeometry::new(1.0, Vec2::new(-0.3, 0.4), 1.2).unwrap();
        let b = g.boundary(64, &tol).unwrap();
        let svg = locus_svg(&g, Some(&b), &[Vec2::new(0.1, -0.5)], &tol);
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
        for needle in [
            "<path d=\"M",
            "CM",
            "contact c",
            "r_min",
            "tip",
            "pushed edge",
        ] {
            assert!(svg.contains(needle), "missing {needle}");
        }
        assert!(!svg.contains("NaN"));
        let t = PushGeometry::new(1.0, Vec2::new(0.5, 0.0), std::f64::consts::FRAC_PI_2).unwrap();
        let svg = locus_svg(&t, None, &[], &tol);
        assert!(svg.contains("pure translation") && !svg.contains("NaN"));
    }
}
