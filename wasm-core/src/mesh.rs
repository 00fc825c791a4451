//! Delaunay triangulation of the *source* anchors (spade). The connectivity is built
//! once per anchor set and reused for every frame, so triangles never pop mid-animation.

use crate::error::{CoreError, Result};
use glam::DVec2;
use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};

/// A vertex that remembers which anchor it came from (spade reorders vertices).
struct Vertex {
    pos: Point2<f64>,
    anchor: u32,
}

impl HasPosition for Vertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.pos
    }
}

/// Triangles as triples of anchor indices.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub triangles: Vec<[u32; 3]>,
    /// Per triangle, which of its edges (k → k+1) belong to no other triangle: the mesh's
    /// boundary, where the rasteriser includes pixel centres lying exactly on the edge.
    pub outer: Vec<[bool; 3]>,
}

impl Mesh {
    /// Triangulate `points` (already validated: finite, within the image's margin, no two
    /// closer than 0.5 px).
    pub fn delaunay(points: &[DVec2]) -> Result<Mesh> {
        // spade refuses coordinates closer to zero than about 1.8e-43 (it could not compute
        // with them exactly); such a coordinate is 0 for every pixel, so it is taken as 0.
        let snap = |v: f64| if v.abs() < 1e-30 { 0.0 } else { v };
        let vertices: Vec<Vertex> = points
            .iter()
            .enumerate()
            .map(|(i, p)| Vertex { pos: Point2::new(snap(p.x), snap(p.y)), anchor: i as u32 })
            .collect();
        let tri = DelaunayTriangulation::<Vertex>::bulk_load(vertices)
            .map_err(|_| CoreError::SingularSystem("the anchors' source positions cannot be triangulated (a coordinate is out of the range the mesh can compute with)".into()))?;
        if tri.num_vertices() != points.len() {
            // Cannot happen after validation; spade merges duplicates silently, so say so loudly.
            return Err(CoreError::SingularSystem(format!(
                "triangulation merged {} duplicate anchors",
                points.len() - tri.num_vertices()
            )));
        }
        let triangles = tri
            .inner_faces()
            .map(|f| {
                let [a, b, c] = f.vertices();
                [a.data().anchor, b.data().anchor, c.data().anchor]
            })
            .collect::<Vec<_>>();
        let outer = outer_edges(&triangles);
        Ok(Mesh { triangles, outer })
    }
}

/// For each triangle, which of its edges (k → k+1) belong to no other triangle.
pub fn outer_edges(triangles: &[[u32; 3]]) -> Vec<[bool; 3]> {
    let key = |a: u32, b: u32| if a < b { (a, b) } else { (b, a) };
    let mut count = std::collections::HashMap::with_capacity(triangles.len() * 3);
    for t in triangles {
        for k in 0..3 {
            *count.entry(key(t[k], t[(k + 1) % 3])).or_insert(0u8) += 1;
        }
    }
    triangles.iter().map(|t| std::array::from_fn(|k| count[&key(t[k], t[(k + 1) % 3])] == 1)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_gives_two_triangles_with_anchor_ids() {
        let pts = [DVec2::new(0.0, 0.0), DVec2::new(10.0, 0.0), DVec2::new(10.0, 10.0), DVec2::new(0.0, 10.0)];
        let m = Mesh::delaunay(&pts).unwrap();
        assert_eq!(m.triangles.len(), 2);
        let mut used: Vec<u32> = m.triangles.iter().flatten().copied().collect();
        used.sort();
        used.dedup();
        assert_eq!(used, vec![0, 1, 2, 3]);
    }

    #[test]
    fn collinear_points_give_no_triangles() {
        let pts = [DVec2::new(0.0, 0.0), DVec2::new(1.0, 1.0), DVec2::new(2.0, 2.0)];
        assert!(Mesh::delaunay(&pts).unwrap().triangles.is_empty());
    }

    #[test]
    fn coordinates_next_to_zero_are_zero_not_an_error() {
        let pts = [DVec2::new(1e-320, 0.0), DVec2::new(10.0, -1e-310), DVec2::new(0.0, 10.0), DVec2::new(10.0, 10.0)];
        let m = Mesh::delaunay(&pts).unwrap();
        assert_eq!(m.triangles.len(), 2);
    }
}
