//! The part model: a simple polygon with a center of mass, its hull about the CM and its
//! circumscribed radius.
//!
//! Area and centroid by the shoelace formula on coordinates shifted to the first vertex
//! (geo's `area.rs` trick, cuts round-off for parts far from the origin):
//! `A = ½ Σ (pᵢ × pᵢ₊₁)`, `C = (1 / 6A) Σ (pᵢ + pᵢ₊₁)(pᵢ × pᵢ₊₁)`.
//!
//! The *part frame* is the frame of the file's coordinates; the hull and every angle of the
//! library are expressed in it, with the origin moved to the CM. The circumscribed radius
//! `a = max |vᵢ − CM|` over hull vertices is the radius of the disk about the CM that the
//! COR-locus bounds use.

use crate::geometry::{
    error::GeometryError, hull, radius, radius::PiecewiseSinusoid, symmetry, validate,
};
use crate::hash::StableHasher;
use crate::math::Vec2;
use crate::tol::Tolerances;

/// A validated part.
///
/// # Examples
///
/// ```
/// use pushplan::{geometry::Part, Tolerances, Vec2};
/// let v = [(0.0, 0.0), (40.0, 0.0), (40.0, 20.0), (0.0, 20.0)];
/// let part = Part::new("rect", "mm", v.iter().map(|&(x, y)| Vec2::new(x, y)).collect(),
///                      None, &Tolerances::default()).unwrap();
/// assert_eq!(part.area(), 800.0);
/// assert_eq!(part.center_of_mass(), Vec2::new(20.0, 10.0));
/// assert!((part.radius() - 500f64.sqrt()).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    name: String,
    units: String,
    vertices: Vec<Vec2>,
    center_of_mass: Vec2,
    center_of_mass_given: bool,
    centroid: Vec2,
    area: f64,
    hull: Vec<Vec2>,
    hull_indices: Vec<usize>,
    radius: f64,
}

use crate::geometry::area::signed_area_and_centroid;

impl Part {
    /// Validates and builds a part. `center_of_mass: None` means the area centroid.
    ///
    /// # Errors
    ///
    /// Every problem [`validate::validate`] finds: one as its own variant, several as
    /// [`GeometryError::Several`].
    pub fn new(
        name: impl Into<String>,
        units: impl Into<String>,
        vertices: Vec<Vec2>,
        center_of_mass: Option<Vec2>,
        tol: &Tolerances,
    ) -> Result<Part, GeometryError> {
        let (mut problems, hull_indices) =
            validate::validate_with_hull(&vertices, center_of_mass, tol);
        match problems.len() {
            0 => {}
            1 => return Err(problems.pop().expect("one problem")),
            _ => return Err(GeometryError::Several { problems }),
        }
        let (signed, centroid) = signed_area_and_centroid(&vertices);
        let cm = center_of_mass.unwrap_or(centroid);
        let hull_indices = hull_indices.unwrap_or_else(|| hull::convex_hull(&vertices, tol));
        let hull: Vec<Vec2> = hull_indices.iter().map(|&i| vertices[i] - cm).collect();
        let radius = hull.iter().map(|v| v.norm()).fold(0.0, f64::max);
        Ok(Part {
            name: name.into(),
            units: units.into(),
            vertices,
            center_of_mass: cm,
            center_of_mass_given: center_of_mass.is_some(),
            centroid,
            area: signed.abs(),
            hull,
            hull_indices,
            radius,
        })
    }

    /// The part's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The length unit of the coordinates (e.g. `mm`).
    pub fn units(&self) -> &str {
        &self.units
    }

    /// The vertices as given (either winding, file coordinates).
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// The vertices as given, translated so that the CM is the origin (the frame of the
    /// support samplers and simulators).
    pub fn vertices_about_cm(&self) -> Vec<Vec2> {
        self.vertices
            .iter()
            .map(|v| v - self.center_of_mass)
            .collect()
    }

    /// The center of mass in file coordinates (given, or the area centroid).
    pub fn center_of_mass(&self) -> Vec2 {
        self.center_of_mass
    }

    /// Whether the CM was given rather than defaulted to the centroid.
    pub fn center_of_mass_given(&self) -> bool {
        self.center_of_mass_given
    }

    /// The area centroid in file coordinates.
    pub fn centroid(&self) -> Vec2 {
        self.centroid
    }

    /// The (positive) area.
    pub fn area(&self) -> f64 {
        self.area
    }

    /// Hull vertices relative to the CM, in the part frame, counter-clockwise, starting at
    /// the lexicographically smallest vertex; collinear vertices dropped. Hull edge `k` runs
    /// from `hull()[k]` to `hull()[(k + 1) % m]`.
    pub fn hull(&self) -> &[Vec2] {
        &self.hull
    }

    /// For each hull vertex, its index in [`Part::vertices`].
    pub fn hull_indices(&self) -> &[usize] {
        &self.hull_indices
    }

    /// Hull vertices with their indices in the given vertex list: `(index, vertex − CM)`.
    pub fn hull_vertices(&self) -> impl Iterator<Item = (usize, Vec2)> + '_ {
        self.hull_indices
            .iter()
            .copied()
            .zip(self.hull.iter().copied())
    }

    /// The circumscribed radius `a` about the CM: the largest hull-vertex distance.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The absolute length tolerance for this part: `tol.length · a`.
    pub fn length_tolerance(&self, tol: &Tolerances) -> f64 {
        tol.length * self.radius
    }

    /// The radius function `ρ(ψ)` about the CM (see [`radius`]).
    pub fn radius_function(&self) -> PiecewiseSinusoid {
        radius::radius_function(&self.hull)
    }

    /// The diameter (width) function `w(ψ) = ρ(ψ) + ρ(ψ + π)` (see [`radius`]).
    pub fn diameter_function(&self, tol: &Tolerances) -> PiecewiseSinusoid {
        radius::diameter_function(&self.radius_function(), tol)
    }

    /// The order of the rotational symmetry of hull + CM (see [`symmetry`]).
    pub fn symmetry_order(&self, tol: &Tolerances) -> usize {
        symmetry::symmetry_order(&self.hull, tol.length * self.radius)
    }

    /// A stable hex digest (FNV-1a, 64 bit) of the canonical geometry: the vertices
    /// counter-clockwise starting at the lexicographically smallest, and the CM if given (a
    /// marker for "the centroid" otherwise). It does
    /// not depend on the file path, the name, the winding or the starting vertex; any
    /// change of a coordinate changes it. Planners store it in strategy files.
    pub fn geometry_hash(&self) -> String {
        let n = self.vertices.len();
        let ccw = signed_area_and_centroid(&self.vertices).0 > 0.0;
        let start = (0..n)
            .min_by(|&i, &j| {
                let (p, q) = (self.vertices[i], self.vertices[j]);
                p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y))
            })
            .unwrap_or(0);
        let mut h = StableHasher::new();
        let mut feed = |x: f64| {
            let x = if x == 0.0 { 0.0 } else { x }; // -0.0 → 0.0
            h.write(&x.to_bits().to_le_bytes());
        };
        for k in 0..n {
            let i = if ccw {
                (start + k) % n
            } else {
                (start + n - k) % n
            };
            feed(self.vertices[i].x);
            feed(self.vertices[i].y);
        }
        if self.center_of_mass_given {
            feed(self.center_of_mass.x);
            feed(self.center_of_mass.y);
        } else {
            // The centroid is a function of the vertices; hashing its bits would make the
            // hash depend on the summation order. Mark "centroid" instead.
            feed(f64::INFINITY);
            feed(f64::INFINITY);
        }
        format!("{:016x}", h.finish())
    }
}

/// Test fixture: a valid part in mm from `(x, y)` vertices, CM at the area centroid.
///
/// # Panics
///
/// When the vertices do not form a valid part (a broken fixture).
#[cfg(test)]
pub(crate) fn test_part(name: &str, v: &[(f64, f64)], tol: &Tolerances) -> Part {
    let vertices = v.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
    Part::new(name, "mm", vertices, None, tol).expect("a valid test part")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<Vec2> {
        v.iter().map(|&(x, y)| Vec2::new(x, y)).collect()
    }

    #[test]
    fn l_bracket_area_and_centroid_by_hand() {
        // 40x10 bar + 10x20 upright: areas 400 and 200, centroids (20,5) and (5,20).
        let v = pts(&[
            (0.0, 0.0),
            (40.0, 0.0),
            (40.0, 10.0),
            (10.0, 10.0),
            (10.0, 30.0),
            (0.0, 30.0),
        ]);
        let p = Part::new("l", "mm", v, None, &Tolerances::default()).unwrap();
        assert_eq!(p.area(), 600.0);
        let c = p.center_of_mass();
        assert!((c.x - 15.0).abs() < 1e-12 && (c.y - 10.0).abs() < 1e-12);
        assert_eq!(p.hull().len(), 5);
    }

    #[test]
    fn hash_ignores_winding_and_start_but_not_coordinates() {
        let tol = Tolerances::default();
        let a = pts(&[(0.0, 0.0), (3.0, 0.0), (0.0, 4.0)]);
        let b = pts(&[(0.0, 4.0), (3.0, 0.0), (0.0, 0.0)]);
        let c = pts(&[(0.0, 0.0), (3.0, 0.0), (0.0, 4.000001)]);
        let h = |v| Part::new("t", "mm", v, None, &tol).unwrap().geometry_hash();
        assert_eq!(h(a.clone()), h(b));
        assert_ne!(h(a), h(c));
    }
}
