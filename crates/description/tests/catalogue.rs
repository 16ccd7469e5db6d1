//! The URDF catalogue (`tests/fixtures/urdf_catalogue.toml`): one fault per case, each sorted into
//! an error (refused in both modes with a one-line typed error that names the file, element and
//! fault), a warning (loads with that warning, which names its element and line; refused in
//! strict mode) or clean. Each case is also measured against Pinocchio 4.1
//! (`urdf_catalogue_pinocchio.json`, `cargo xtask oracle description`): where both load, the
//! models agree; and the decision table of the README lists every case with both verdicts.
#![allow(missing_docs, clippy::unwrap_used)]

use std::collections::BTreeMap;

use linkwork_description::urdf::{UrdfOptions, check_urdf_str, read_urdf_str};
use linkwork_description::{Error, Loaded, WarningKind};
use linkwork_testkit::{fixture, num};
use serde::Deserialize;
use serde_json::Value;

#[derive(Deserialize)]
struct Catalogue {
    case: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    name: String,
    class: String,
    kind: Option<String>,
    source: Option<String>,
    #[serde(default)]
    expect: Vec<String>,
    urdf: String,
}

impl Case {
    fn source(&self) -> &str {
        self.source.as_deref().unwrap_or("r.urdf")
    }

    /// The text, with the catalogue's abbreviations expanded (as `urdf_catalogue.py` does).
    fn text(&self) -> String {
        const INERTIAL: &str = r#"<inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>"#;
        const LIMIT: &str = r#"<limit lower="-1" upper="1" effort="10" velocity="2"/>"#;
        self.urdf.replace("@I@", INERTIAL).replace("@L@", LIMIT)
    }

    fn read(&self, strict: bool) -> Result<Loaded, Error> {
        read_urdf_str(
            &self.text(),
            self.source(),
            &UrdfOptions { strict, ..UrdfOptions::default() },
        )
    }
}

fn catalogue() -> Vec<Case> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/urdf_catalogue.toml");
    let cases = toml::from_str::<Catalogue>(&std::fs::read_to_string(path).unwrap()).unwrap().case;
    assert!(cases.len() >= 70, "{} cases", cases.len());
    cases
}

fn kind_named(name: &str) -> WarningKind {
    *WarningKind::ALL.iter().find(|k| k.name() == name).unwrap_or_else(|| panic!("kind {name}"))
}

/// A refusal: one line, starting with the file, containing every fragment.
fn assert_refused(case: &Case, err: &Error, strict: bool) {
    let message = err.to_string();
    assert!(
        matches!(err, Error::Xml { .. } | Error::Invalid { .. } | Error::Xacro { .. }),
        "{}: {err:?}",
        case.name
    );
    for fragment in &case.expect {
        assert!(
            message.contains(fragment.as_str()),
            "{} (strict {strict}): \"{fragment}\" not in: {message}",
            case.name
        );
    }
    assert!(message.starts_with(case.source()), "{}: the file is not named: {message}", case.name);
    assert_eq!(message.lines().count(), 1, "{}", case.name);
}

#[test]
fn every_case_is_an_error_a_warning_or_clean_as_the_catalogue_says() {
    let (mut errors, mut warnings, mut clean) = (0, 0, 0);
    let mut kinds = std::collections::BTreeSet::new();
    for case in &catalogue() {
        let report = check_urdf_str(&case.text(), case.source(), None, &UrdfOptions::default());
        match case.class.as_str() {
            "error" => {
                for strict in [false, true] {
                    let err =
                        case.read(strict).err().unwrap_or_else(|| panic!("{} loads", case.name));
                    assert_refused(case, &err, strict);
                }
                assert!(!report.problems.is_empty() && report.model.is_none(), "{}", case.name);
                errors += 1;
            }
            "warning" => {
                let kind = kind_named(case.kind.as_deref().unwrap());
                let loaded = case.read(false).unwrap_or_else(|e| panic!("{}: {e}", case.name));
                let matching: Vec<String> = loaded
                    .warnings
                    .iter()
                    .filter(|w| w.kind == kind)
                    .map(|w| w.to_string())
                    .filter(|text| case.expect.iter().all(|f| text.contains(f.as_str())))
                    .collect();
                assert_eq!(
                    matching.len(),
                    1,
                    "{}: no single {kind} warning with {:?} in {:#?}",
                    case.name,
                    case.expect,
                    loaded.warnings
                );
                // It names its element and line and says why it matters.
                assert!(matching[0].starts_with("line "), "{}: {}", case.name, matching[0]);
                assert!(matching[0].ends_with(kind.consequence()), "{}", case.name);
                // The only warnings are the case's own.
                assert!(
                    loaded.warnings.iter().all(|w| w.kind == kind),
                    "{}: {:#?}",
                    case.name,
                    loaded.warnings
                );
                let err = case
                    .read(true)
                    .err()
                    .unwrap_or_else(|| panic!("{}: strict mode loads", case.name));
                assert_refused(case, &err, true);
                assert!(err.to_string().contains("an error in strict mode"), "{}", case.name);
                assert_eq!(report.warnings, loaded.warnings, "{}", case.name);
                assert_eq!(report.model.as_ref(), Some(&loaded.model), "{}", case.name);
                kinds.insert(kind);
                warnings += 1;
            }
            "clean" => {
                for strict in [false, true] {
                    let loaded = case.read(strict).unwrap_or_else(|e| panic!("{}: {e}", case.name));
                    assert!(loaded.warnings.is_empty(), "{}: {:#?}", case.name, loaded.warnings);
                }
                clean += 1;
            }
            other => panic!("{}: unknown class {other}", case.name),
        }
    }
    assert!(
        errors >= 40 && warnings >= 30 && clean >= 1,
        "{errors} errors, {warnings} warnings, {clean} clean"
    );
    // Every kind of warning has a case.
    assert_eq!(kinds.len(), WarningKind::ALL.len(), "kinds with a case: {kinds:?}");
}

/// Pinocchio's verdict per case.
fn pinocchio() -> BTreeMap<String, Value> {
    let data = fixture("description", "urdf_catalogue_pinocchio.json");
    data["cases"].as_object().unwrap().iter().map(|(k, v)| (k.clone(), v.clone())).collect()
}

#[test]
fn where_pinocchio_and_linkwork_both_load_a_case_they_build_the_same_model() {
    let pin = pinocchio();
    let cases = catalogue();
    assert_eq!(
        pin.len(),
        cases.len(),
        "the fixture is out of date: run cargo xtask oracle description"
    );
    let mut both = 0;
    for case in &cases {
        let p = &pin[&case.name];
        let Ok(loaded) = case.read(false) else { continue };
        if !p["loads"].as_bool().unwrap() {
            continue;
        }
        let model = loaded.model;
        let names: Vec<&str> = model.joints().iter().map(|j| j.name.as_str()).collect();
        let want: Vec<&str> =
            p["joints"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
        assert_eq!(names, want, "{}", case.name);
        assert_eq!(
            (model.nq(), model.nv()),
            (p["nq"].as_u64().unwrap() as usize, p["nv"].as_u64().unwrap() as usize),
            "{}",
            case.name
        );
        for (j, (m, t)) in model
            .joints()
            .iter()
            .zip(p["masses"].as_array().unwrap().iter().zip(p["translations"].as_array().unwrap()))
        {
            assert_eq!(j.inertia.mass(), num(m), "{}: joint {} mass", case.name, j.name);
            let t: Vec<f64> = t.as_array().unwrap().iter().map(num).collect();
            assert_eq!(
                j.placement.translation.as_slice(),
                t.as_slice(),
                "{}: joint {} placement",
                case.name,
                j.name
            );
        }
        let (lower, upper): (Vec<f64>, Vec<f64>) = (
            p["lower"].as_array().unwrap().iter().map(num).collect(),
            p["upper"].as_array().unwrap().iter().map(num).collect(),
        );
        if case.kind.as_deref() == Some("reversed_limits") {
            // The one difference by decision: Pinocchio keeps lower > upper, linkwork unlimits.
            assert!(lower[0] > upper[0], "{}", case.name);
            assert_eq!(
                (model.lower_limits()[0], model.upper_limits()[0]),
                (f64::NEG_INFINITY, f64::INFINITY)
            );
        } else {
            assert_eq!(model.lower_limits(), lower.as_slice(), "{}", case.name);
            assert_eq!(model.upper_limits(), upper.as_slice(), "{}", case.name);
        }
        both += 1;
    }
    assert!(both >= 30, "{both} cases loaded by both");
}

#[test]
fn the_readme_decision_table_lists_every_case_with_both_verdicts() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    let pin = pinocchio();
    let mut missing = Vec::new();
    for case in &catalogue() {
        let ours = match case.class.as_str() {
            "error" => "error".to_owned(),
            "warning" => format!("warning `{}`", case.kind.as_deref().unwrap()),
            _ => "loads".to_owned(),
        };
        let theirs = if pin[&case.name]["loads"].as_bool().unwrap() { "loads" } else { "refuses" };
        let row = format!("| {} | {ours} | {theirs} |", case.name);
        // Markdown escapes `<` and `[` so that rustdoc reads no tags or links.
        let unescaped =
            |l: &str| l.trim().replace("\\<", "<").replace("\\[", "[").replace("\\]", "]");
        if !readme.lines().any(|l| unescaped(l).starts_with(&row)) {
            missing.push(row);
        }
    }
    assert!(missing.is_empty(), "rows missing from README.md:\n{}", missing.join("\n"));
}
