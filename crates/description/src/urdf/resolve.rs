//! Finding mesh files: `package://`, `file://`, absolute and relative paths, with our own search
//! roots (urdf-rs's `expand_package_path` calls `rospack` and fails where ROS is not installed).

use std::path::{Path, PathBuf};

/// The existing file `filename` refers to, if any.
///
/// - `package://PKG/REST`: `ROOT/PKG/REST` for each search root, or `ROOT/REST` when the root
///   directory itself is named `PKG`; then the same for the URDF's directory and each of its
///   ancestors (so a package's `urdf/` finds its `meshes/`, and a workspace its packages);
/// - `file://PATH` and absolute paths: the path itself;
/// - relative paths: from `base_dir` (the URDF's directory), then from each root.
pub(crate) fn resolve_mesh(
    filename: &str,
    base_dir: Option<&Path>,
    roots: &[PathBuf],
) -> Option<PathBuf> {
    let existing = |p: PathBuf| p.is_file().then_some(p);
    if let Some(rest) = filename.strip_prefix("package://") {
        let (package, inner) = rest.split_once('/')?;
        let ancestors = base_dir.into_iter().flat_map(Path::ancestors);
        return roots.iter().map(PathBuf::as_path).chain(ancestors).find_map(|root| {
            let named = root.file_name().is_some_and(|n| n == package);
            existing(root.join(package).join(inner))
                .or_else(|| if named { existing(root.join(inner)) } else { None })
        });
    }
    let path = filename.strip_prefix("file://").unwrap_or(filename);
    let path = Path::new(path);
    if path.is_absolute() {
        return existing(path.to_path_buf());
    }
    base_dir
        .and_then(|b| existing(b.join(path)))
        .or_else(|| roots.iter().find_map(|r| existing(r.join(path))))
}

/// What `filename` (absolute, `file://` or relative to `base_dir`) is when it exists but is not
/// a regular file (a directory, a device, a FIFO), for the message of a mesh that is not used.
pub(crate) fn not_a_file(filename: &str, base_dir: Option<&Path>) -> Option<&'static str> {
    if filename.starts_with("package://") {
        return None;
    }
    let path = Path::new(filename.strip_prefix("file://").unwrap_or(filename));
    let path = match base_dir {
        Some(b) if path.is_relative() => b.join(path),
        _ => path.to_path_buf(),
    };
    let metadata = std::fs::metadata(path).ok()?;
    (!metadata.is_file()).then(|| crate::file::file_kind(&metadata))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_relative_and_absolute_paths() {
        let dir = std::env::temp_dir().join(format!("linkwork-resolve-{}", std::process::id()));
        let pkg = dir.join("my_robot");
        std::fs::create_dir_all(pkg.join("meshes")).unwrap();
        std::fs::write(pkg.join("meshes/arm.stl"), b"solid").unwrap();
        let roots = [dir.clone()];
        let want = Some(pkg.join("meshes/arm.stl"));
        assert_eq!(resolve_mesh("package://my_robot/meshes/arm.stl", None, &roots), want);
        assert_eq!(
            resolve_mesh("package://my_robot/meshes/arm.stl", None, std::slice::from_ref(&pkg)),
            want
        );
        assert_eq!(resolve_mesh("package://other/meshes/arm.stl", None, &roots), None);
        assert_eq!(resolve_mesh("package://nopath", None, &roots), None);
        assert_eq!(resolve_mesh("meshes/arm.stl", Some(&pkg), &[]), want);
        let abs = pkg.join("meshes/arm.stl").display().to_string();
        assert_eq!(resolve_mesh(&abs, None, &[]), want);
        assert_eq!(resolve_mesh(&format!("file://{abs}"), None, &[]), want);
        assert_eq!(resolve_mesh("meshes/missing.stl", Some(&pkg), &roots), None);
        // Without roots, from the URDF's directory up: the package itself, or its parent.
        let urdf_dir = pkg.join("urdf");
        std::fs::create_dir_all(&urdf_dir).unwrap();
        assert_eq!(resolve_mesh("package://my_robot/meshes/arm.stl", Some(&urdf_dir), &[]), want);
        assert_eq!(resolve_mesh("package://my_robot/meshes/arm.stl", Some(&dir), &[]), want);
        assert_eq!(resolve_mesh("package://my_robot/meshes/gone.stl", Some(&urdf_dir), &[]), None);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
