//! Mesh files named by URDF `<mesh>` elements: the vertices of STL (binary and ASCII) and
//! Wavefront OBJ files, scaled — what collision needs of a mesh (its convex hull, its bounding
//! box, spheres covering it). COLLADA (`.dae`) and other formats are refused with a message
//! that says so.

use std::path::Path;

use linkwork_geometry::Vector3;

use crate::error::{Error, Result};

/// The most vertices a mesh may have (10⁷; a collision mesh has thousands).
pub const MAX_MESH_VERTICES: usize = 10_000_000;

fn mesh_error(path: &Path, reason: impl Into<String>) -> Error {
    Error::Mesh { path: path.display().to_string(), reason: reason.into() }
}

/// The vertices (m, in the mesh frame, each coordinate × `scale`) of the STL or OBJ file at
/// `path`, by its extension (case-insensitive).
///
/// # Errors
/// [`Error::Mesh`] naming the file for an unsupported format (`.dae`: "use STL or OBJ"), a
/// malformed or truncated file (the line or triangle), a non-finite
/// coordinate or scale, no vertices, or more than [`MAX_MESH_VERTICES`]; the errors of
/// [`read_file_bytes`](crate::read_file_bytes) (at most 256 MiB) for a file that cannot be read.
pub fn read_mesh_vertices(path: &Path, scale: Option<[f64; 3]>) -> Result<Vec<Vector3<f64>>> {
    let scale = scale.unwrap_or([1.0; 3]);
    if let Some(s) = scale.iter().find(|s| !s.is_finite()) {
        return Err(mesh_error(path, format!("the scale {s} is not finite")));
    }
    let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let bytes = match ext.as_str() {
        "stl" | "obj" => crate::file::read_file_bytes(path, crate::file::DEFAULT_MAX_FILE_BYTES)?,
        "dae" => {
            return Err(mesh_error(
                path,
                "COLLADA (.dae) meshes are not supported: use STL or OBJ",
            ));
        }
        other => {
            return Err(mesh_error(
                path,
                format!("unsupported mesh format \"{other}\": use STL or OBJ"),
            ));
        }
    };
    let points =
        if ext == "obj" { obj_vertices(path, &bytes)? } else { stl_vertices(path, &bytes)? };
    if points.is_empty() {
        return Err(mesh_error(path, "has no vertices"));
    }
    let s = Vector3::from(scale);
    let mut out = Vec::with_capacity(points.len());
    for (i, p) in points.into_iter().enumerate() {
        if !p.iter().all(|x| x.is_finite()) {
            return Err(mesh_error(path, format!("vertex {i} is not finite: {p:?}")));
        }
        out.push(p.component_mul(&s));
    }
    Ok(out)
}

/// Binary STL: an 80-byte header, a u32 triangle count, 50 bytes per triangle. ASCII STL starts
/// with `solid` and has `vertex x y z` lines (a binary file may start with `solid` too: the size
/// decides).
fn stl_vertices(path: &Path, bytes: &[u8]) -> Result<Vec<Vector3<f64>>> {
    if bytes.len() >= 84 {
        let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as usize;
        if count.checked_mul(50).and_then(|b| b.checked_add(84)) == Some(bytes.len()) {
            if count.saturating_mul(3) > MAX_MESH_VERTICES {
                return Err(mesh_error(path, format!("{count} triangles are too many")));
            }
            let mut out = Vec::with_capacity(3 * count);
            for t in 0..count {
                let base = 84 + 50 * t + 12;
                for v in 0..3 {
                    let at = base + 12 * v;
                    let f = |k: usize| {
                        let o = at + 4 * k;
                        f64::from(f32::from_le_bytes([
                            bytes[o],
                            bytes[o + 1],
                            bytes[o + 2],
                            bytes[o + 3],
                        ]))
                    };
                    out.push(Vector3::new(f(0), f(1), f(2)));
                }
            }
            return Ok(out);
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        mesh_error(
            path,
            "is neither a binary STL (its size does not match its triangle count) nor text",
        )
    })?;
    if !text.trim_start().starts_with("solid") {
        return Err(mesh_error(path, "is not an STL file (binary size mismatch, no \"solid\")"));
    }
    keyword_vertices(path, text, "vertex")
}

/// OBJ: the `v x y z [w]` lines.
fn obj_vertices(path: &Path, bytes: &[u8]) -> Result<Vec<Vector3<f64>>> {
    keyword_vertices(path, &String::from_utf8_lossy(bytes), "v")
}

/// The `KEYWORD x y z …` lines of a text mesh (ASCII STL's `vertex`, OBJ's `v`).
fn keyword_vertices(path: &Path, text: &str, keyword: &str) -> Result<Vec<Vector3<f64>>> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() != Some(keyword) {
            continue;
        }
        out.push(parse_xyz(path, n + 1, words)?);
        if out.len() > MAX_MESH_VERTICES {
            return Err(mesh_error(path, "has too many vertices"));
        }
    }
    Ok(out)
}

fn parse_xyz<'a>(
    path: &Path,
    line: usize,
    mut words: impl Iterator<Item = &'a str>,
) -> Result<Vector3<f64>> {
    let mut xyz = [0.0; 3];
    for x in &mut xyz {
        let word = words.next().ok_or_else(|| {
            mesh_error(path, format!("line {line}: a vertex needs 3 coordinates"))
        })?;
        *x = word
            .parse::<f64>()
            .map_err(|_| mesh_error(path, format!("line {line}: \"{word}\" is not a number")))?;
    }
    Ok(Vector3::from(xyz))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fixture(name: &str) -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/meshes").join(name)
    }

    #[test]
    fn stl_and_obj_vertices_are_read_and_scaled() {
        let cube = read_mesh_vertices(&fixture("cube_binary.stl"), Some([2.0, 1.0, 1.0])).unwrap();
        assert_eq!(cube.len(), 36);
        assert!(cube.iter().all(|p| p.x.abs() == 1.0 && p.y.abs() == 0.5 && p.z.abs() == 0.5));
        let tetra = read_mesh_vertices(&fixture("tetra_ascii.stl"), None).unwrap();
        assert_eq!(tetra.len(), 12);
        assert!(tetra.iter().any(|p| (p.z - 0.3).abs() < 1e-12));
        let wedge = read_mesh_vertices(&fixture("wedge.obj"), None).unwrap();
        assert_eq!(wedge.len(), 6);
        assert_eq!(wedge[4], Vector3::new(1.0, 0.0, 1.0));
    }

    #[test]
    fn other_formats_and_broken_files_are_named() {
        let e = read_mesh_vertices(&fixture("model.dae"), None).unwrap_err().to_string();
        assert!(e.contains("model.dae") && e.contains("use STL or OBJ"), "{e}");
        let e = read_mesh_vertices(&fixture("broken.obj"), None).unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("3 coordinates"), "{e}");
        let e = read_mesh_vertices(&fixture("missing.stl"), None).unwrap_err().to_string();
        assert!(e.contains("missing.stl"), "{e}");
        let e = read_mesh_vertices(&fixture("wedge.obj"), Some([f64::NAN, 1.0, 1.0]));
        assert!(e.unwrap_err().to_string().contains("not finite"));
    }
}
