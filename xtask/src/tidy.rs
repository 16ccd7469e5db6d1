//! `cargo xtask tidy`: the rules of ARCHITECTURE.md, checked from `cargo metadata`, the
//! manifests and the sources. Also run as a test (`cargo test -p xtask`), so `cargo test
//! --workspace` (and `cargo xtask ci`) fails when a rule breaks.

use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use serde_json::Value;

/// The crate graph, bottom first: a crate may depend only on crates before it.
pub(crate) const LAYERS: &[&str] = &[
    "linkwork-geometry",
    "linkwork-description",
    "linkwork-kinematics",
    "linkwork-dynamics",
    "linkwork-trajectory",
    "linkwork-control",
    "linkwork-planning",
    "linkwork-sim",
    "linkwork-locomotion",
    "linkwork",
    "linkwork-cli",
    "linkwork-python",
];

/// Tooling outside the layering: may depend on any workspace crate, needs no README.
const TOOLS: &[&str] = &["xtask"];

/// Test support outside the layering: any crate may use it as a dev-dependency (only), and it
/// depends on no workspace crate.
const DEV_SUPPORT: &[&str] = &["linkwork-testkit"];

/// External crates that only some workspace crates may use (any dependency kind), and why.
const EXTERNAL: &[(&str, &[&str], &str)] = &[
    ("rapier3d-f64", &["linkwork-sim"], "only sim touches rapier"),
    ("rapier3d", &["linkwork-sim"], "only sim touches rapier"),
    ("parry3d-f64", &["linkwork-planning", "linkwork-sim"], "only planning and sim touch parry"),
    ("parry3d", &["linkwork-planning", "linkwork-sim"], "only planning and sim touch parry"),
    (
        "glamx",
        &["linkwork-planning", "linkwork-sim"],
        "glam types are converted at the planning/sim boundary",
    ),
    ("urdf-rs", &["linkwork-description"], "only description reads robot files"),
    ("clap", &["linkwork-cli", "xtask"], "only the binaries parse command lines"),
    ("pyo3", &["linkwork-python"], "only the Python bindings touch Python's C API"),
    ("numpy", &["linkwork-python"], "only the Python bindings touch numpy arrays"),
];

/// External crates that only these workspace crates may use as normal dependencies (dev- and
/// build-dependencies are free).
const EXTERNAL_NORMAL: &[(&str, &[&str], &str)] = &[
    ("anyhow", &["linkwork-cli", "xtask"], "libraries return their typed Error"),
    ("criterion", &[], "benchmarks are dev-dependencies"),
];

/// Crates whose library code may read or write files.
const FILE_ACCESS: &[&str] = &["linkwork-description", "linkwork-cli", "linkwork-testkit", "xtask"];

/// Longest source file, in lines.
const MAX_LINES: usize = 800;

/// A workspace member as tidy sees it.
#[derive(Clone, Debug)]
pub(crate) struct Package {
    pub(crate) name: String,
    pub(crate) dir: PathBuf,
    /// `(dependency name, kind)` with kind "normal", "dev" or "build".
    pub(crate) deps: Vec<(String, String)>,
    /// The features it declares (without `default`).
    pub(crate) features: Vec<String>,
    /// `(target kind, source file)`, e.g. `("lib", …/src/lib.rs)`.
    pub(crate) targets: Vec<(String, PathBuf)>,
}

fn metadata(root: &Path) -> Result<Value> {
    let out = Command::new(crate::cargo())
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
        .current_dir(root)
        .output()
        .context("cannot run cargo metadata")?;
    if !out.status.success() {
        bail!("cargo metadata failed: {}", String::from_utf8_lossy(&out.stderr));
    }
    serde_json::from_slice(&out.stdout).context("cargo metadata printed invalid JSON")
}

/// The workspace members of the workspace at `root`.
pub(crate) fn packages(root: &Path) -> Result<Vec<Package>> {
    let meta = metadata(root)?;
    let members: Vec<&str> = meta["workspace_members"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
        .collect();
    let mut out = Vec::new();
    for p in meta["packages"].as_array().into_iter().flatten() {
        if !members.contains(&p["id"].as_str().unwrap_or_default()) {
            continue;
        }
        let manifest = PathBuf::from(p["manifest_path"].as_str().unwrap_or_default());
        let deps = p["dependencies"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|d| {
                let name = d["name"].as_str().unwrap_or_default().to_owned();
                let kind = d["kind"].as_str().unwrap_or("normal").to_owned();
                (name, kind)
            })
            .collect();
        let targets = p["targets"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|t| {
                let kind = t["kind"][0].as_str().unwrap_or_default().to_owned();
                (kind, PathBuf::from(t["src_path"].as_str().unwrap_or_default()))
            })
            .collect();
        out.push(Package {
            name: p["name"].as_str().unwrap_or_default().to_owned(),
            dir: manifest.parent().map(Path::to_path_buf).unwrap_or_default(),
            deps,
            features: p["features"]
                .as_object()
                .into_iter()
                .flat_map(|f| f.keys())
                .filter(|f| *f != "default")
                .cloned()
                .collect(),
            targets,
        });
    }
    out.sort_by(|a, b| a.name.cmp(&b.name));
    Ok(out)
}

/// Names of the members with `publish = false` (internal tools and test support).
pub(crate) fn unpublished_packages(root: &Path) -> Result<Vec<String>> {
    let meta = metadata(root)?;
    let members: Vec<&str> = meta["workspace_members"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
        .collect();
    let mut out: Vec<String> = meta["packages"]
        .as_array()
        .into_iter()
        .flatten()
        .filter(|p| members.contains(&p["id"].as_str().unwrap_or_default()))
        // `publish = false` appears as an empty list of allowed registries.
        .filter(|p| p["publish"].as_array().is_some_and(Vec::is_empty))
        .filter_map(|p| p["name"].as_str().map(str::to_owned))
        .collect();
    out.sort();
    Ok(out)
}

/// Names of the members with a feature CI builds: their tests without default features check
/// something the workspace-wide run (every feature CI builds, unified) does not.
pub(crate) fn packages_with_features(root: &Path) -> Result<Vec<String>> {
    Ok(packages(root)?
        .into_iter()
        .filter(|p| p.features.iter().any(|f| !CI_SKIPPED_FEATURES.contains(&f.as_str())))
        .map(|p| p.name)
        .collect())
}

/// Features CI does not build: each pulls in a dependency tree that would cost more build time
/// than the rest of the workspace (rerun: a few hundred crates). `cargo xtask rerun` builds and
/// checks it (ARCHITECTURE.md, "Features CI leaves out").
pub(crate) const CI_SKIPPED_FEATURES: &[&str] = &["rerun"];

/// CI's "all features": every feature but [`CI_SKIPPED_FEATURES`] — of every member as
/// `package/feature` for `cargo … --workspace --features` (`only` = `None`), or of one member
/// by name for `cargo … -p PACKAGE --features`.
pub(crate) fn ci_features(root: &Path, only: Option<&str>) -> Result<String> {
    let mut out = Vec::new();
    for p in packages(root)? {
        if only.is_some_and(|o| o != p.name) {
            continue;
        }
        for f in &p.features {
            if !CI_SKIPPED_FEATURES.contains(&f.as_str()) {
                out.push(if only.is_some() { f.clone() } else { format!("{}/{f}", p.name) });
            }
        }
    }
    Ok(out.join(","))
}

/// Every rule, on the workspace at `root`; an empty list means tidy.
pub(crate) fn check(root: &Path) -> Result<Vec<String>> {
    let packages = packages(root)?;
    let mut problems = check_edges(&packages);
    problems.extend(check_external(&packages));
    for p in &packages {
        problems.extend(check_manifest(root, p)?);
        problems.extend(check_readme(root, p)?);
        problems.extend(check_sources(root, p)?);
    }
    Ok(problems)
}

/// Prints the problems and fails if there are any.
pub(crate) fn report(problems: &[String]) -> Result<()> {
    if problems.is_empty() {
        println!("tidy: ok");
        return Ok(());
    }
    for p in problems {
        println!("tidy: {p}");
    }
    bail!("tidy found {} problem(s)", problems.len())
}

/// Internal edges must point down the layer list.
pub(crate) fn check_edges(packages: &[Package]) -> Vec<String> {
    let workspace: Vec<&str> = packages.iter().map(|p| p.name.as_str()).collect();
    let layer = |n: &str| LAYERS.iter().position(|l| *l == n);
    let mut problems = Vec::new();
    for p in packages {
        if TOOLS.contains(&p.name.as_str()) {
            continue;
        }
        if DEV_SUPPORT.contains(&p.name.as_str()) {
            for (d, kind) in &p.deps {
                if workspace.contains(&d.as_str()) {
                    problems.push(format!(
                        "forbidden {kind} dependency `{}` → `{d}`: test support depends on no workspace crate",
                        p.name
                    ));
                }
            }
            continue;
        }
        let Some(lp) = layer(&p.name) else {
            problems.push(format!(
                "workspace crate `{}` is not in the crate graph: add it to LAYERS (xtask/src/tidy.rs) and ARCHITECTURE.md",
                p.name
            ));
            continue;
        };
        for (d, kind) in &p.deps {
            if !workspace.contains(&d.as_str()) || d == &p.name {
                continue;
            }
            if DEV_SUPPORT.contains(&d.as_str()) {
                if kind != "dev" {
                    problems.push(format!(
                        "forbidden {kind} dependency `{}` → `{d}`: test support is a dev-dependency only",
                        p.name
                    ));
                }
                continue;
            }
            match layer(d) {
                Some(ld) if ld < lp => {}
                _ => {
                    let why = if lp == 0 {
                        format!(
                            "{} is the bottom of the crate graph and depends on no workspace crate",
                            p.name
                        )
                    } else {
                        format!(
                            "a crate depends only on crates below it: {}",
                            LAYERS[..lp].join(", ")
                        )
                    };
                    problems
                        .push(format!("forbidden {kind} dependency `{}` → `{d}`: {why}", p.name));
                }
            }
        }
    }
    problems
}

/// Restricted external crates stay in the crates that own them.
pub(crate) fn check_external(packages: &[Package]) -> Vec<String> {
    let mut problems = Vec::new();
    for p in packages {
        for (d, kind) in &p.deps {
            for (ext, allowed, why) in EXTERNAL {
                if d == ext && !allowed.contains(&p.name.as_str()) {
                    problems
                        .push(format!("forbidden {kind} dependency `{}` → `{d}`: {why}", p.name));
                }
            }
            for (ext, allowed, why) in EXTERNAL_NORMAL {
                if d == ext && kind == "normal" && !allowed.contains(&p.name.as_str()) {
                    problems.push(format!("forbidden dependency `{}` → `{d}`: {why}", p.name));
                }
            }
        }
    }
    problems
}

fn relative(root: &Path, path: &Path) -> String {
    path.strip_prefix(root).unwrap_or(path).display().to_string()
}

/// Every dependency comes from `[workspace.dependencies]`; lints come from the workspace.
fn check_manifest(root: &Path, p: &Package) -> Result<Vec<String>> {
    let path = p.dir.join("Cargo.toml");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("cannot read {}", path.display()))?;
    let manifest: toml::Table =
        text.parse().with_context(|| format!("{} is not valid TOML", path.display()))?;
    let mut tables: Vec<(String, &toml::Table)> = Vec::new();
    for section in ["dependencies", "dev-dependencies", "build-dependencies"] {
        if let Some(t) = manifest.get(section).and_then(toml::Value::as_table) {
            tables.push((section.to_owned(), t));
        }
    }
    if let Some(targets) = manifest.get("target").and_then(toml::Value::as_table) {
        for (cfg, t) in targets {
            for section in ["dependencies", "dev-dependencies", "build-dependencies"] {
                if let Some(deps) = t.get(section).and_then(toml::Value::as_table) {
                    tables.push((format!("target.{cfg}.{section}"), deps));
                }
            }
        }
    }
    let file = relative(root, &path);
    let mut problems = Vec::new();
    for (section, deps) in tables {
        for (name, spec) in deps {
            let inherits = spec.get("workspace").and_then(toml::Value::as_bool) == Some(true);
            if !inherits {
                problems.push(format!(
                    "{file}: [{section}] `{name}` must use `workspace = true` (versions live in the root [workspace.dependencies])"
                ));
            }
        }
    }
    let lints =
        manifest.get("lints").and_then(|l| l.get("workspace")).and_then(toml::Value::as_bool);
    if lints != Some(true) {
        problems.push(format!("{file}: needs `[lints] workspace = true`"));
    }
    Ok(problems)
}

/// Each crate has a README.md that is its crate documentation.
fn check_readme(root: &Path, p: &Package) -> Result<Vec<String>> {
    if TOOLS.contains(&p.name.as_str()) {
        return Ok(Vec::new());
    }
    let mut problems = Vec::new();
    let readme = p.dir.join("README.md");
    if !readme.is_file() {
        problems.push(format!(
            "{}: missing README.md (it is the crate's documentation)",
            relative(root, &p.dir)
        ));
    }
    let root_file = p
        .targets
        .iter()
        .find(|(k, _)| k == "lib")
        .or_else(|| p.targets.iter().find(|(k, _)| k == "bin"))
        .map(|(_, f)| f.clone());
    if let Some(f) = root_file {
        let text =
            std::fs::read_to_string(&f).with_context(|| format!("cannot read {}", f.display()))?;
        if !text.contains("#![doc = include_str!(\"../README.md\")]") {
            problems.push(format!(
                "{}: must start with #![doc = include_str!(\"../README.md\")] so the README is the crate doc and its examples run",
                relative(root, &f)
            ));
        }
    }
    Ok(problems)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    for entry in std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))? {
        let path = entry?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if path.is_dir() {
            if name != "target" && name != "fixtures" && !name.starts_with('.') {
                rust_files(&path, out)?;
            }
        } else if name.ends_with(".rs") {
            out.push(path);
        }
    }
    Ok(())
}

/// No stubs or debugging leftovers, files access only where allowed, files of reasonable length.
fn check_sources(root: &Path, p: &Package) -> Result<Vec<String>> {
    // Spelled so that this file does not match its own patterns.
    let stubs: Vec<String> =
        ["todo", "unimplemented", "dbg"].iter().map(|m| format!("{m}!(")).collect();
    let ignore_bare = format!("#[{}]", "ignore");
    let fs_patterns = ["std::fs", "fs::read", "fs::write", "File::open", "File::create"];
    let mut files = Vec::new();
    rust_files(&p.dir, &mut files)?;
    files.sort();
    let mut problems = Vec::new();
    for f in files {
        let text =
            std::fs::read_to_string(&f).with_context(|| format!("cannot read {}", f.display()))?;
        let rel = relative(root, &f);
        let in_src = f.strip_prefix(&p.dir).is_ok_and(|r| r.starts_with("src"));
        for (i, line) in text.lines().enumerate() {
            for s in &stubs {
                if line.contains(s.as_str()) {
                    problems.push(format!("{rel}:{}: `{s}…)` left in the code", i + 1));
                }
            }
            if line.contains(&ignore_bare) {
                problems.push(format!(
                    "{rel}:{}: an ignored test needs its reason: {ignore_bare} → ignore = \"why\"",
                    i + 1
                ));
            }
            if in_src && !FILE_ACCESS.contains(&p.name.as_str()) {
                for pat in fs_patterns {
                    if line.contains(pat) {
                        problems.push(format!(
                            "{rel}:{}: `{pat}`: only {} read or write files",
                            i + 1,
                            FILE_ACCESS.join(", ")
                        ));
                    }
                }
            }
        }
        let n = text.lines().count();
        if n > MAX_LINES {
            problems.push(format!("{rel}: {n} lines; split it (at most {MAX_LINES}, aim for 600)"));
        }
    }
    Ok(problems)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn package(name: &str, deps: &[(&str, &str)]) -> Package {
        Package {
            name: name.to_owned(),
            dir: PathBuf::new(),
            deps: deps.iter().map(|(d, k)| ((*d).to_owned(), (*k).to_owned())).collect(),
            features: Vec::new(),
            targets: Vec::new(),
        }
    }

    #[test]
    fn ci_builds_every_feature_but_the_skipped_ones() {
        let root = crate::workspace_root();
        let all = ci_features(&root, None).unwrap();
        let all: Vec<&str> = all.split(',').collect();
        // Positive controls: features that exist and that CI must build.
        for f in ["linkwork-geometry/serde", "linkwork/sim", "linkwork/serde"] {
            assert!(all.contains(&f), "{f} missing from {all:?}");
        }
        // The skipped feature exists (so the exclusion is not vacuous) and is left out.
        let sim = packages(&root).unwrap().into_iter().find(|p| p.name == "linkwork-sim").unwrap();
        assert!(sim.features.iter().any(|f| f == "rerun"), "{:?}", sim.features);
        assert!(all.iter().all(|f| !f.ends_with("/rerun")), "{all:?}");
        assert_eq!(ci_features(&root, Some("linkwork-geometry")).unwrap(), "serde");
        assert_eq!(ci_features(&root, Some("linkwork-sim")).unwrap(), "");
        // Its only feature skipped, linkwork-sim's tests without default features would repeat
        // the workspace's.
        let with = packages_with_features(&root).unwrap();
        assert!(
            with.iter().any(|p| p == "linkwork-geometry")
                && !with.iter().any(|p| p == "linkwork-sim")
        );
    }

    #[test]
    fn only_the_tools_the_test_support_and_the_wheel_are_unpublished() {
        // linkwork-python is published as a Python wheel (maturin), not on crates.io.
        let unpublished = unpublished_packages(&crate::workspace_root()).unwrap();
        assert_eq!(unpublished, ["linkwork-python", "linkwork-testkit", "xtask"]);
    }

    #[test]
    fn the_workspace_is_tidy() {
        let problems = check(&crate::workspace_root()).unwrap();
        assert!(problems.is_empty(), "tidy problems:\n{}", problems.join("\n"));
    }

    #[test]
    fn edges_must_point_down_the_crate_graph() {
        let ok = [
            package("linkwork-geometry", &[("nalgebra", "normal")]),
            package("linkwork-description", &[("linkwork-geometry", "normal")]),
            package("linkwork-cli", &[("linkwork-description", "normal"), ("anyhow", "normal")]),
            package("xtask", &[("linkwork-cli", "normal")]),
        ];
        assert!(check_edges(&ok).is_empty());
        assert!(check_external(&ok).is_empty());

        let up = [
            package("linkwork-geometry", &[("linkwork-description", "normal")]),
            package("linkwork-description", &[]),
        ];
        let problems = check_edges(&up);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(
            problems[0].contains("`linkwork-geometry` → `linkwork-description`"),
            "{problems:?}"
        );
        assert!(problems[0].contains("bottom of the crate graph"), "{problems:?}");

        let support = [
            package("linkwork-testkit", &[("nalgebra", "normal")]),
            package("linkwork-dynamics", &[("linkwork-testkit", "dev")]),
            package("linkwork-kinematics", &[("linkwork-testkit", "normal")]),
        ];
        let problems = check_edges(&support);
        assert_eq!(problems.len(), 1, "{problems:?}");
        assert!(
            problems[0].contains(
                "`linkwork-kinematics` → `linkwork-testkit`: test support is a dev-dependency only"
            ),
            "{problems:?}"
        );
        let problems = check_edges(&[
            package("linkwork-testkit", &[("linkwork-geometry", "normal")]),
            package("linkwork-geometry", &[]),
        ]);
        assert!(problems[0].contains("test support depends on no workspace crate"), "{problems:?}");

        let sideways = [
            package("linkwork-kinematics", &[("linkwork-dynamics", "dev")]),
            package("linkwork-dynamics", &[]),
            package("linkwork-mystery", &[]),
        ];
        let problems = check_edges(&sideways);
        assert!(
            problems.iter().any(|p| p
                .contains("forbidden dev dependency `linkwork-kinematics` → `linkwork-dynamics`")),
            "{problems:?}"
        );
        assert!(
            problems.iter().any(|p| p.contains("`linkwork-mystery` is not in the crate graph")),
            "{problems:?}"
        );
    }

    #[test]
    fn restricted_external_crates_stay_home() {
        let bad = [
            package(
                "linkwork-kinematics",
                &[("rapier3d-f64", "normal"), ("anyhow", "normal"), ("criterion", "dev")],
            ),
            package("linkwork-dynamics", &[("parry3d-f64", "dev"), ("anyhow", "dev")]),
            package("linkwork-sim", &[("rapier3d-f64", "normal"), ("parry3d-f64", "normal")]),
        ];
        let problems = check_external(&bad);
        assert_eq!(problems.len(), 3, "{problems:?}");
        assert!(problems.iter().any(|p| {
            p.contains("`linkwork-kinematics` → `rapier3d-f64`: only sim touches rapier")
        }));
        assert!(problems.iter().any(|p| p.contains("`linkwork-kinematics` → `anyhow`")));
        assert!(problems.iter().any(|p| p.contains("`linkwork-dynamics` → `parry3d-f64`")));
    }

    /// A throw-away workspace on disk, checked end to end through `cargo metadata`.
    struct TempWorkspace(PathBuf);

    impl TempWorkspace {
        fn new(tag: &str) -> Self {
            let dir =
                std::env::temp_dir().join(format!("linkwork-tidy-{tag}-{}", std::process::id()));
            let _ = std::fs::remove_dir_all(&dir);
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(
                dir.join("Cargo.toml"),
                "[workspace]\nresolver = \"3\"\nmembers = [\"crates/*\"]\n\n[workspace.dependencies]\n\
                 linkwork-geometry = { path = \"crates/geometry\" }\n\
                 linkwork-description = { path = \"crates/description\" }\n\
                 rapier3d-f64 = \"0.36\"\n\n[workspace.lints.rust]\nunsafe_code = \"deny\"\n",
            )
            .unwrap();
            TempWorkspace(dir)
        }

        fn add_crate(&self, dir: &str, name: &str, deps: &str, source: &str) {
            let d = self.0.join("crates").join(dir);
            std::fs::create_dir_all(d.join("src")).unwrap();
            std::fs::write(
                d.join("Cargo.toml"),
                format!("[package]\nname = \"{name}\"\nversion = \"0.1.0\"\nedition = \"2024\"\n\n[dependencies]\n{deps}\n\n[lints]\nworkspace = true\n"),
            )
            .unwrap();
            std::fs::write(d.join("README.md"), format!("# {name}\n")).unwrap();
            std::fs::write(
                d.join("src/lib.rs"),
                format!("#![doc = include_str!(\"../README.md\")]\n{source}"),
            )
            .unwrap();
        }
    }

    impl Drop for TempWorkspace {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }

    #[test]
    fn tidy_fails_on_a_real_workspace_with_a_forbidden_edge() {
        let ws = TempWorkspace::new("edge");
        ws.add_crate("geometry", "linkwork-geometry", "linkwork-description.workspace = true", "");
        ws.add_crate("description", "linkwork-description", "rapier3d-f64.workspace = true", "");
        let problems = check(&ws.0).unwrap();
        assert!(
            problems.iter().any(|p| p.contains(
                "forbidden normal dependency `linkwork-geometry` → `linkwork-description`"
            )),
            "{problems:?}"
        );
        assert!(
            problems
                .iter()
                .any(|p| p
                    .contains("`linkwork-description` → `rapier3d-f64`: only sim touches rapier")),
            "{problems:?}"
        );
        assert!(report(&problems).is_err());
    }

    #[test]
    fn tidy_fails_on_manifest_readme_and_source_rules() {
        let ws = TempWorkspace::new("rules");
        let stub = format!(
            "pub fn f() {{ {}!() }}\npub fn g() {{ let _ = std::fs::read(\"x\"); }}\n#[{}]\nfn t() {{}}\n",
            "todo", "ignore"
        );
        ws.add_crate("geometry", "linkwork-geometry", "nalgebra = \"0.35\"", &stub);
        let lib = ws.0.join("crates/geometry/src/lib.rs");
        let text = std::fs::read_to_string(&lib)
            .unwrap()
            .replace("#![doc = include_str!(\"../README.md\")]\n", "");
        std::fs::write(&lib, text).unwrap();
        let problems = check(&ws.0).unwrap();
        let has = |s: &str| problems.iter().any(|p| p.contains(s));
        assert!(has("`nalgebra` must use `workspace = true`"), "{problems:?}");
        assert!(has("must start with #![doc = include_str!"), "{problems:?}");
        assert!(has("left in the code"), "{problems:?}");
        assert!(has("`std::fs`: only"), "{problems:?}");
        assert!(has("an ignored test needs its reason"), "{problems:?}");
    }
}
