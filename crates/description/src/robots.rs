//! Built-in robots: URDF files (and DH tables) from `robots/`, embedded in the library so that
//! built-in names work without the repository. See `robots/README.md` for the sources of the
//! numbers.

use crate::dh::DhTable;
use crate::error::{Error, Result};
use crate::urdf::{Loaded, UrdfOptions, read_urdf_str};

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

/// The DH table of the built-in robot `name`, if it has one.
///
/// # Errors
/// [`Error::UnknownRobot`].
pub fn dh_table(name: &str) -> Result<Option<DhTable>> {
    let r = robot(name)?;
    r.dh.map(|text| DhTable::from_json(text, &format!("robots/{}.dh.json", r.name))).transpose()
}
