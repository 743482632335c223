//! The pieces of a DXF outline joined end to end into closed loops, and the checks of the
//! loops against each other.

use std::collections::HashMap;
use std::path::Path;

use crate::geometry::contains::locate_point;
use crate::io::dxf::entities::Piece;
use crate::io::{error::PartFileError, error::PartProblem};
use crate::math::Vec2;

pub(super) fn invalid(path: &Path, field: String, message: String) -> PartFileError {
    PartFileError::Invalid {
        path: path.to_path_buf(),
        problems: vec![PartProblem::new(field, message)],
    }
}

/// A closed loop and, per edge `i` (from point `i` to `i + 1`), the handle it came from.
#[derive(Debug, Clone)]
pub(super) struct Loop {
    pub(super) points: Vec<Vec2>,
    pub(super) handles: Vec<String>,
    /// The first entity of the loop (for messages even when it has no edge).
    pub(super) origin: String,
}

pub(super) fn signed_area(p: &[Vec2]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a.x * b.y - a.y * b.x
        })
        .sum::<f64>()
        / 2.0
}

pub(super) fn centroid(p: &[Vec2]) -> Vec2 {
    crate::geometry::area::signed_area_and_centroid(p).1
}

/// Joins the open pieces end to end into loops. `eps`: the join distance.
pub(super) fn join(pieces: Vec<Piece>, eps: f64, path: &Path) -> Result<Vec<Loop>, PartFileError> {
    let mut loops = Vec::new();
    let mut open: Vec<Piece> = Vec::new();
    for p in pieces {
        if p.closed {
            let n = p.points.len();
            loops.push(Loop {
                handles: vec![p.handle.clone(); n],
                points: p.points,
                origin: p.handle,
            });
        } else if p.points.len() >= 2 {
            open.push(p);
        }
    }
    // Ends on a grid of cell `eps`: a lookup looks at the 3×3 cells around a point.
    let cell = |q: Vec2| ((q.x / eps).floor() as i64, (q.y / eps).floor() as i64);
    let mut grid: HashMap<(i64, i64), Vec<(usize, bool)>> = HashMap::new();
    for (i, p) in open.iter().enumerate() {
        for (at_end, q) in [
            (false, p.points[0]),
            (true, *p.points.last().expect("2 points")),
        ] {
            grid.entry(cell(q)).or_default().push((i, at_end));
        }
    }
    let near = |q: Vec2, used: &[bool], skip: usize| -> Vec<(usize, bool)> {
        let (cx, cy) = cell(q);
        let mut out = Vec::new();
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(v) = grid.get(&(cx + dx, cy + dy)) {
                    for &(i, at_end) in v {
                        if i == skip || used[i] {
                            continue;
                        }
                        let e = if at_end {
                            *open[i].points.last().expect("2 points")
                        } else {
                            open[i].points[0]
                        };
                        if (e - q).norm() <= eps {
                            out.push((i, at_end));
                        }
                    }
                }
            }
        }
        out
    };
    let mut used = vec![false; open.len()];
    for start in 0..open.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut points = open[start].points.clone();
        let mut handles = vec![open[start].handle.clone(); points.len() - 1];
        let first = points[0];
        let mut last_piece = start;
        loop {
            let end = *points.last().expect("points");
            if points.len() > 2 && (end - first).norm() <= eps {
                points.pop();
                break; // closed
            }
            let cands = near(end, &used, last_piece);
            match cands.len() {
                0 => {
                    let p = &open[last_piece];
                    return Err(invalid(
                        path,
                        format!("entity {} ({})", p.handle, p.what),
                        format!(
                            "open contour: its end at ({}, {}) meets no other entity's end \
                             (a closed outline is needed; gaps up to {eps:e} are joined)",
                            end.x, end.y
                        ),
                    ));
                }
                1 => {}
                _ => {
                    let names: Vec<String> = std::iter::once(last_piece)
                        .chain(cands.iter().map(|c| c.0))
                        .map(|i| format!("{} ({})", open[i].handle, open[i].what))
                        .collect();
                    return Err(invalid(
                        path,
                        format!("entity {}", open[last_piece].handle),
                        format!(
                            "the outline branches at ({}, {}): entities {} meet there",
                            end.x,
                            end.y,
                            names.join(", ")
                        ),
                    ));
                }
            }
            let (j, at_end) = cands[0];
            used[j] = true;
            let mut next = open[j].points.clone();
            if at_end {
                next.reverse();
            }
            handles.extend(std::iter::repeat_n(open[j].handle.clone(), next.len() - 1));
            points.extend(next.into_iter().skip(1));
            last_piece = j;
        }
        handles.truncate(points.len());
        while handles.len() < points.len() {
            handles.push(open[last_piece].handle.clone());
        }
        loops.push(Loop {
            points,
            handles,
            origin: open[start].handle.clone(),
        });
    }
    // Drop repeated consecutive points (a closing vertex given twice, zero-length lines).
    for l in &mut loops {
        let mut pts = Vec::with_capacity(l.points.len());
        let mut hs = Vec::with_capacity(l.points.len());
        for (i, &p) in l.points.iter().enumerate() {
            if pts.last().is_some_and(|&q: &Vec2| (p - q).norm() <= eps) {
                continue;
            }
            pts.push(p);
            hs.push(l.handles[i].clone());
        }
        while pts.len() > 1 && (pts[pts.len() - 1] - pts[0]).norm() <= eps {
            pts.pop();
            hs.pop();
        }
        l.points = pts;
        l.handles = hs;
    }
    Ok(loops)
}

/// Whether segments `ab` and `cd` intersect (touching counts).
pub(super) fn segments_meet(a: Vec2, b: Vec2, c: Vec2, d: Vec2) -> bool {
    let orient = |p: Vec2, q: Vec2, r: Vec2| {
        let v = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
        if v > 0.0 {
            1
        } else if v < 0.0 {
            -1
        } else {
            0
        }
    };
    let on = |p: Vec2, q: Vec2, r: Vec2| {
        r.x >= p.x.min(q.x) && r.x <= p.x.max(q.x) && r.y >= p.y.min(q.y) && r.y <= p.y.max(q.y)
    };
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0 && !(o1 == 0 && o2 == 0) {
        return true;
    }
    (o1 == 0 && on(a, b, c))
        || (o2 == 0 && on(a, b, d))
        || (o3 == 0 && on(c, d, a))
        || (o4 == 0 && on(c, d, b))
}

/// The first pair of edges of `loops` that meet, other than neighbours of one loop:
/// `(loop, edge)` twice. A sweep over x.
pub(super) fn find_crossing(loops: &[Loop]) -> Option<((usize, usize), (usize, usize))> {
    let mut segs: Vec<(f64, f64, usize, usize)> = Vec::new();
    for (li, l) in loops.iter().enumerate() {
        let n = l.points.len();
        for i in 0..n {
            let (a, b) = (l.points[i], l.points[(i + 1) % n]);
            segs.push((a.x.min(b.x), a.x.max(b.x), li, i));
        }
    }
    segs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let seg = |li: usize, i: usize| {
        let l = &loops[li];
        (l.points[i], l.points[(i + 1) % l.points.len()])
    };
    let mut active: Vec<usize> = Vec::new();
    for k in 0..segs.len() {
        let (x0, _, li, i) = segs[k];
        active.retain(|&j| segs[j].1 >= x0);
        let (a, b) = seg(li, i);
        for &j in &active {
            let (_, _, lj, jj) = segs[j];
            if li == lj {
                let n = loops[li].points.len();
                if jj == i || (jj + 1) % n == i || (i + 1) % n == jj {
                    continue;
                }
            }
            let (c, d) = seg(lj, jj);
            let (ylo, yhi) = (a.y.min(b.y), a.y.max(b.y));
            if c.y.max(d.y) < ylo || c.y.min(d.y) > yhi {
                continue;
            }
            if segments_meet(a, b, c, d) {
                return Some(((lj, jj), (li, i)));
            }
        }
        active.push(k);
    }
    None
}

/// Whether `p` lies in the closed polygon `poly` (a point on its boundary counts as
/// inside: a loop touching another is nested in it).
pub(super) fn inside(p: Vec2, poly: &[Vec2]) -> bool {
    locate_point(poly, p, 0.0).in_closed()
}
