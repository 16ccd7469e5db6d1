//! Built-in robots: URDF files (and DH tables) from `robots/`, embedded in the library so that
//! built-in names work without the repository. See `robots/README.md` for the sources of the
//! numbers.

use crate::dh::DhTable;
use crate::error::{Error, Result};
use std::path::Path;

use crate::model::Model;
use crate::urdf::{Loaded, UrdfOptions, read_urdf_file, read_urdf_str};

/// A built-in robot.
#[derive(Clone, Copy, Debug)]
pub struct Robot {
    /// The name (`"puma560"`, …).
    pub name: &'static str,
    /// One line about it.
    pub summary: &'static str,
    /// Its URDF text.
    pub urdf: &'static str,
    /// Its DH table (JSON), for robots that have one.
    pub dh: Option<&'static str>,
}

macro_rules! robot {
    ($name:literal, $summary:literal) => {
        Robot {
            name: $name,
            summary: $summary,
            urdf: include_str!(concat!("../robots/", $name, ".urdf")),
            dh: None,
        }
    };
    ($name:literal, $summary:literal, dh) => {
        Robot {
            name: $name,
            summary: $summary,
            urdf: include_str!(concat!("../robots/", $name, ".urdf")),
            dh: Some(include_str!(concat!("../robots/", $name, ".dh.json"))),
        }
    };
}

/// Every built-in robot.
pub const ROBOTS: &[Robot] = &[
    robot!("planar2r", "planar 2R arm, links of 1 m (Robotics Toolbox's planar2)", dh),
    robot!("planar3r", "planar 3R arm, links of 1 m (Robotics Toolbox's planar3)", dh),
    robot!("two_link", "the two-link arm of the dynamics lecture: point masses on massless links"),
    robot!(
        "arm2",
        "the control benchmark arm: two uniform rods of 2 kg and 0.5 m in a vertical plane"
    ),
    robot!(
        "quickshot",
        "the notes' 80s toy robot: 4-DoF arm with a 1-DoF gripper (mimic finger)",
        dh
    ),
    robot!(
        "puma560",
        "Unimation PUMA 560: classic DH and the commonly used inertial parameters",
        dh
    ),
    robot!("stanford", "Stanford (Scheinman) arm: prismatic third joint, spherical wrist", dh),
    robot!("scara", "Adept Cobra 600 SCARA", dh),
    robot!("pa10_6c", "Mitsubishi PA10-6C, 6 DoF", dh),
    robot!("pa10_7c", "Mitsubishi PA10-7C, 7 DoF (redundant)", dh),
    robot!("lwr4", "KUKA LWR 4+, 7 DoF, with limits, speeds and efforts", dh),
    robot!("ur5", "Universal Robots UR5 (CB3): official DH, masses and centres of mass", dh),
    robot!("panda", "Franka Emika Panda, 7 DoF (modified DH, limits, speeds, efforts)", dh),
    robot!("biped", "12-DoF biped after the ROBOTIS OP3 legs, for walking (use a free-flyer root)"),
];

/// The built-in robot `name`.
///
/// # Errors
/// [`Error::UnknownRobot`] listing the names.
pub fn robot(name: &str) -> Result<&'static Robot> {
    ROBOTS.iter().find(|r| r.name == name).ok_or_else(|| Error::UnknownRobot {
        name: name.to_owned(),
        known: ROBOTS.iter().map(|r| r.name).collect::<Vec<_>>().join(", "),
    })
}

/// Loads the built-in robot `name` with `options`.
///
/// # Errors
/// [`Error::UnknownRobot`]; the embedded files are checked by the tests, so nothing else.
pub fn load(name: &str, options: &UrdfOptions) -> Result<Loaded> {
    let r = robot(name)?;
    read_urdf_str(r.urdf, &format!("robots/{}.urdf", r.name), options)
}

/// How a robot is named where a user names one (a command line, a program): a built-in robot, a
/// URDF file or a DH table file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Spec<'a> {
    /// A built-in robot's name (see [`ROBOTS`]).
    BuiltIn(&'a str),
    /// A URDF file.
    Urdf(&'a Path),
    /// A DH table in the JSON format of [`DhTable::from_json`].
    DhTable(&'a Path),
}

impl<'a> Spec<'a> {
    /// The one rule: a name ending in `.json` is a DH table; a name with a path separator or an
    /// extension (`robot.urdf`, `./puma560`) is a URDF file; a bare name is a built-in robot when
    /// there is one of that name (a file of the same name in the current directory does not
    /// replace it: write `./NAME` for the file), else a URDF file when one exists, else an
    /// unknown built-in name.
    pub fn parse(spec: &'a str) -> Spec<'a> {
        let path = Path::new(spec);
        let has_separator = spec.contains('/') || spec.contains(std::path::MAIN_SEPARATOR);
        if spec.ends_with(".json") {
            Spec::DhTable(path)
        } else if has_separator
            || path.extension().is_some()
            || (robot(spec).is_err() && path.exists())
        {
            Spec::Urdf(path)
        } else {
            Spec::BuiltIn(spec)
        }
    }
}

/// A robot loaded from what a user named ([`load_spec`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedSpec {
    /// The model and its warnings.
    pub loaded: Loaded,
    /// The name that messages about it use: the file, or `robots/NAME.urdf` for a built-in robot.
    pub source: String,
    /// Its DH table, when it has one: the table it was built from, or a built-in robot's.
    pub dh_table: Option<DhTable>,
}

/// Loads the robot `spec` names (see [`Spec::parse`]) with `options` (root, mesh search roots,
/// strictness — which applies to DH tables as to URDF files).
///
/// # Errors
/// [`Error::UnknownRobot`], [`Error::Io`], and the errors of
/// [`read_urdf_file`] and [`DhTable::from_json`].
pub fn load_spec(spec: &str, options: &UrdfOptions) -> Result<LoadedSpec> {
    match Spec::parse(spec) {
        Spec::DhTable(path) => {
            let text = crate::read_text_file(path, options.file_limit())?;
            let table = DhTable::from_json(&text, spec)?;
            let loaded = Model::with_warnings(table.to_description(), options.root)?;
            let loaded = if options.strict { loaded.deny_warnings(spec)? } else { loaded };
            Ok(LoadedSpec { loaded, source: spec.to_owned(), dh_table: Some(table) })
        }
        Spec::Urdf(path) => Ok(LoadedSpec {
            loaded: read_urdf_file(path, options)?,
            source: spec.to_owned(),
            dh_table: None,
        }),
        Spec::BuiltIn(name) => Ok(LoadedSpec {
            loaded: load(name, options)?,
            source: format!("robots/{name}.urdf"),
            dh_table: dh_table(name)?,
        }),
    }
}

/// The DH table of the built-in robot `name`, if it has one.
///
/// # Errors
/// [`Error::UnknownRobot`].
pub fn dh_table(name: &str) -> Result<Option<DhTable>> {
    let r = robot(name)?;
    r.dh.map(|text| DhTable::from_json(text, &format!("robots/{}.dh.json", r.name))).transpose()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_built_in_name_wins_over_a_file_of_that_name_unless_the_path_says_file() {
        // Regression (issue 14): a file named like a built-in robot in the current directory
        // silently replaced the built-in.
        let dir = std::env::temp_dir().join(format!("linkwork-spec-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("puma560");
        std::fs::write(&file, "<robot name=\"impostor\"><link name=\"a\"/></robot>").unwrap();
        assert_eq!(Spec::parse("puma560"), Spec::BuiltIn("puma560"));
        let path = file.to_str().unwrap();
        assert_eq!(Spec::parse(path), Spec::Urdf(Path::new(path)));
        assert_eq!(Spec::parse("./puma560"), Spec::Urdf(Path::new("./puma560")));
        assert_eq!(Spec::parse("arm.urdf"), Spec::Urdf(Path::new("arm.urdf")));
        assert_eq!(Spec::parse("arm.json"), Spec::DhTable(Path::new("arm.json")));
        assert_eq!(Spec::parse("nonesuch"), Spec::BuiltIn("nonesuch"));
        assert!(matches!(
            load_spec("nonesuch", &UrdfOptions::default()),
            Err(Error::UnknownRobot { .. })
        ));
        let loaded = load_spec(path, &UrdfOptions::default()).unwrap();
        assert_eq!(loaded.loaded.model.name(), "impostor");
    }

    #[test]
    fn input_files_above_the_limit_or_not_regular_are_refused() {
        let options = UrdfOptions { max_file_bytes: Some(10), ..UrdfOptions::default() };
        let dir = std::env::temp_dir().join(format!("linkwork-limit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("arm.urdf");
        std::fs::write(&file, "<robot name=\"r\"><link name=\"a\"/></robot>").unwrap();
        let e = load_spec(file.to_str().unwrap(), &options).unwrap_err();
        assert!(matches!(e, Error::FileTooLarge { limit: 10, .. }), "{e}");
        let e = load_spec(dir.to_str().unwrap(), &UrdfOptions::default()).unwrap_err();
        assert!(matches!(e, Error::NotAFile { .. }), "{e}");
    }
}
