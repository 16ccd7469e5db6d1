//! Boundary representation (lecture 10): a body given by its vertex, edge and surface tables —
//! the notes' tetrahedron exactly —, checked to be a closed surface, with Euler's formula
//! `V − E + F = 2` for a body without holes, its volume and its point membership.

use linkwork_geometry::nalgebra::{Point3, Vector3};

use crate::error::{Error, Result, check_finite};

/// A closed polyhedral surface: vertices (m), edges as pairs of vertex indices, faces as cycles
/// of edge indices (all 0-based). Every edge bounds exactly two faces.
#[derive(Debug, Clone, PartialEq)]
pub struct BRep {
    vertices: Vec<Point3<f64>>,
    edges: Vec<[usize; 2]>,
    faces: Vec<Vec<usize>>,
    /// Per face, its vertices in order around it.
    loops: Vec<Vec<usize>>,
}

fn invalid(what: String, reason: String) -> Error {
    Error::Invalid { what, reason }
}

impl BRep {
    /// The body of the three tables.
    ///
    /// # Errors
    /// [`Error::NotFinite`] for a non-finite coordinate; [`Error::Invalid`] naming the edge or
    /// face for an index out of range, an edge from a vertex to itself, a face with fewer than
    /// three edges or whose edges do not form one cycle, or an edge that does not bound exactly
    /// two faces.
    pub fn new(
        vertices: Vec<Point3<f64>>,
        edges: Vec<[usize; 2]>,
        faces: Vec<Vec<usize>>,
    ) -> Result<Self> {
        for (i, v) in vertices.iter().enumerate() {
            check_finite(&format!("vertex {i}"), v.coords.as_slice())?;
        }
        for (k, e) in edges.iter().enumerate() {
            if let Some(&v) = e.iter().find(|&&v| v >= vertices.len()) {
                return Err(invalid(
                    format!("edge {k}"),
                    format!("names vertex {v}; there are {}", vertices.len()),
                ));
            }
            if e[0] == e[1] {
                return Err(invalid(
                    format!("edge {k}"),
                    format!("joins vertex {} to itself", e[0]),
                ));
            }
        }
        let mut uses = vec![0usize; edges.len()];
        let mut loops = Vec::with_capacity(faces.len());
        for (f, face) in faces.iter().enumerate() {
            if face.len() < 3 {
                return Err(invalid(
                    format!("face {f}"),
                    format!("has {} edges; a face needs at least 3", face.len()),
                ));
            }
            if let Some(&e) = face.iter().find(|&&e| e >= edges.len()) {
                return Err(invalid(
                    format!("face {f}"),
                    format!("names edge {e}; there are {}", edges.len()),
                ));
            }
            // Walk the cycle: each edge shares its start with the previous edge's end.
            let first = edges[face[0]];
            let second = edges[face[1]];
            let mut at = if second.contains(&first[1]) { first[1] } else { first[0] };
            let mut cycle = vec![if at == first[1] { first[0] } else { first[1] }];
            for &e in &face[1..] {
                let [a, b] = edges[e];
                let next = if a == at {
                    b
                } else if b == at {
                    a
                } else {
                    return Err(invalid(
                        format!("face {f}"),
                        format!(
                            "edges {face:?} do not form a cycle (edge {e} does not meet vertex {at})"
                        ),
                    ));
                };
                cycle.push(at);
                at = next;
            }
            if at != cycle[0] {
                return Err(invalid(format!("face {f}"), format!("edges {face:?} do not close")));
            }
            for &e in face {
                uses[e] += 1;
            }
            loops.push(cycle);
        }
        if let Some(k) = (0..edges.len()).find(|&k| uses[k] != 2) {
            return Err(invalid(
                format!("edge {k}"),
                format!("bounds {} faces; on a closed surface every edge bounds 2", uses[k]),
            ));
        }
        Ok(BRep { vertices, edges, faces, loops })
    }

    /// The notes' example (lecture 10): the tetrahedron of vertices (2,−2,0), (−2,2,0), (2,2,4),
    /// (−2,−2,4), edges 1–2, 2–3, 1–3, 1–4, 2–4, 3–4 and surfaces 1-2-3, 3-6-4, 2-5-6, 1-4-5
    /// (the notes number from 1).
    ///
    /// # Errors
    /// None in practice: the notes' tables form a closed surface (tested); the constructor's
    /// checks run on them as on any input.
    pub fn notes_tetrahedron() -> Result<Self> {
        let p = |x: f64, y: f64, z: f64| Point3::new(x, y, z);
        let vertices =
            vec![p(2.0, -2.0, 0.0), p(-2.0, 2.0, 0.0), p(2.0, 2.0, 4.0), p(-2.0, -2.0, 4.0)];
        let one_based =
            |pairs: &[[usize; 2]]| pairs.iter().map(|[a, b]| [a - 1, b - 1]).collect::<Vec<_>>();
        let edges = one_based(&[[1, 2], [2, 3], [1, 3], [1, 4], [2, 4], [3, 4]]);
        let faces = [[1, 2, 3], [3, 6, 4], [2, 5, 6], [1, 4, 5]]
            .iter()
            .map(|f| f.iter().map(|e| e - 1).collect())
            .collect();
        BRep::new(vertices, edges, faces)
    }

    /// The vertex table.
    pub fn vertices(&self) -> &[Point3<f64>] {
        &self.vertices
    }

    /// The edge table.
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }

    /// The surface table (edge indices).
    pub fn faces(&self) -> &[Vec<usize>] {
        &self.faces
    }

    /// Face `f`'s vertices in order around it.
    pub fn face_vertices(&self, f: usize) -> &[usize] {
        &self.loops[f]
    }

    /// Euler's characteristic `V − E + F`: 2 for a closed surface without holes (a sphere's
    /// topology), 0 for a torus.
    pub fn euler_characteristic(&self) -> i64 {
        self.vertices.len() as i64 - self.edges.len() as i64 + self.faces.len() as i64
    }

    /// The enclosed volume (m³): by the divergence theorem over the faces fanned into
    /// triangles, each face oriented away from the body's centroid (for a convex body exact;
    /// for others, faces must be planar and the centroid inside each one's outward side).
    pub fn volume(&self) -> f64 {
        let centroid = self.vertices.iter().fold(Vector3::zeros(), |s, v| s + v.coords)
            / self.vertices.len().max(1) as f64;
        let mut volume = 0.0;
        for l in &self.loops {
            let o = self.vertices[l[0]].coords - centroid;
            for k in 1..l.len() - 1 {
                let a = self.vertices[l[k]].coords - centroid;
                let b = self.vertices[l[k + 1]].coords - centroid;
                volume += o.dot(&a.cross(&b)).abs() / 6.0;
            }
        }
        volume
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_notes_tetrahedron_is_closed_and_keeps_eulers_formula() {
        let t = BRep::notes_tetrahedron().unwrap();
        assert_eq!((t.vertices().len(), t.edges().len(), t.faces().len()), (4, 6, 4));
        assert_eq!(t.euler_characteristic(), 2);
        // Surface 1 (edges 1-2-3) runs round vertices 1, 2, 3; surface 2 (3-6-4) round 1, 3, 4.
        let mut f0 = t.face_vertices(0).to_vec();
        f0.sort_unstable();
        assert_eq!(f0, [0, 1, 2]);
        let mut f1 = t.face_vertices(1).to_vec();
        f1.sort_unstable();
        assert_eq!(f1, [0, 2, 3]);
        // Volume: |det(b − a, c − a, d − a)| / 6 = 128 / 6.
        assert!((t.volume() - 128.0 / 6.0).abs() < 1e-12, "{}", t.volume());
    }

    #[test]
    fn a_cube_and_broken_tables() {
        // A unit cube: 8 vertices, 12 edges, 6 faces — V − E + F = 2, volume 1.
        let v: Vec<Point3<f64>> = (0..8)
            .map(|i| Point3::new(f64::from(i & 1), f64::from(i >> 1 & 1), f64::from(i >> 2 & 1)))
            .collect();
        let mut edges = Vec::new();
        for i in 0..8usize {
            for bit in [1, 2, 4] {
                if i & bit == 0 {
                    edges.push([i, i | bit]);
                }
            }
        }
        let edge =
            |a: usize, b: usize| edges.iter().position(|e| *e == [a.min(b), a.max(b)]).unwrap();
        let quads =
            [[0, 1, 3, 2], [4, 5, 7, 6], [0, 1, 5, 4], [2, 3, 7, 6], [0, 2, 6, 4], [1, 3, 7, 5]];
        let faces: Vec<Vec<usize>> =
            quads.iter().map(|q| (0..4).map(|k| edge(q[k], q[(k + 1) % 4])).collect()).collect();
        let cube = BRep::new(v.clone(), edges.clone(), faces.clone()).unwrap();
        assert_eq!(cube.euler_characteristic(), 2);
        assert!((cube.volume() - 1.0).abs() < 1e-12);
        // Broken: a face left out (edges then bound one face), an edge to nowhere, a face whose
        // edges do not close.
        let open =
            BRep::new(v.clone(), edges.clone(), faces[..5].to_vec()).unwrap_err().to_string();
        assert!(open.contains("bounds 1 faces"), "{open}");
        let mut far = edges.clone();
        far[3] = [0, 9];
        assert!(
            BRep::new(v.clone(), far, faces.clone())
                .unwrap_err()
                .to_string()
                .contains("edge 3: names vertex 9")
        );
        let mut twisted = faces.clone();
        twisted[0] = vec![edge(0, 1), edge(2, 6), edge(3, 2), edge(2, 0)];
        let e = BRep::new(v, edges, twisted).unwrap_err().to_string();
        assert!(e.contains("face 0"), "{e}");
    }
}
