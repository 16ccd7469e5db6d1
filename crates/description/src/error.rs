//! The crate's one error type, and the problems and warnings it reports.

use core::fmt;

/// Result alias of this crate.
pub type Result<T, E = Error> = core::result::Result<T, E>;

/// One thing wrong with a robot description: where (element and, for files, line) and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// The element, e.g. `joint "elbow"` or `link "base" <inertial>`.
    pub element: String,
    /// 1-based line in the file, when the description came from a file.
    pub line: Option<usize>,
    /// What is wrong, e.g. `child link "forearm" does not exist`.
    pub message: String,
}

impl Problem {
    pub(crate) fn new(
        element: impl Into<String>,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        Problem { element: element.into(), line, message: message.into() }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}: {}", self.element, self.message),
            None => write!(f, "{}: {}", self.element, self.message),
        }
    }
}

/// What a [`Warning`] is about. Each kind says, through [`WarningKind::consequence`], what it
/// means for the model and what the reader did about it; [`WarningKind::name`] is a stable
/// snake_case name (JSON output, filters).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum WarningKind {
    /// Principal moments that break the triangle inequality `I₁ + I₂ ≥ I₃`: no rigid body has
    /// them. Kept as written.
    TriangleInequality,
    /// A rotational inertia with a negative eigenvalue. Kept as written.
    IndefiniteInertia,
    /// A moving joint whose subtree has no mass or inertia along its motion (a massless leaf
    /// link): the mass matrix is singular.
    NoInertia,
    /// A mesh file that the resolver did not find.
    MeshNotFound,
    /// `lower > upper` in a `<limit>`: loaded as unlimited, the convention of Bullet's files.
    ReversedLimits,
    /// A `<material>` without a name (or with an empty one).
    UnnamedMaterial,
    /// A second top-level `<material>` with a name already defined: the first is used.
    DuplicateMaterial,
    /// A `<texture>` without a file name: ignored.
    TextureWithoutFile,
    /// A `<color>` whose `rgba` is malformed or outside `[0, 1]`: ignored.
    InvalidColor,
    /// A `<visual>` or `<collision>` whose geometry cannot be used (no or empty `<geometry>`, an
    /// unknown shape, a missing, malformed, zero or negative size, a malformed or zero mesh
    /// scale): the element is dropped.
    GeometryDropped,
    /// An element repeated where one is allowed (two `<origin>`, two `<axis>`, …): the first is
    /// used, as urdfdom does.
    RepeatedElement,
    /// A `<mimic>` on or of a joint that does not move (fixed, floating, planar): ignored.
    MimicIgnored,
    /// A negative `<dynamics damping>` or `friction`: taken as zero in the model.
    NegativeJointDynamics,
    /// A `<robot>` without a name.
    UnnamedRobot,
}

impl WarningKind {
    /// Every kind, in declaration order.
    pub const ALL: [WarningKind; 14] = [
        WarningKind::TriangleInequality,
        WarningKind::IndefiniteInertia,
        WarningKind::NoInertia,
        WarningKind::MeshNotFound,
        WarningKind::ReversedLimits,
        WarningKind::UnnamedMaterial,
        WarningKind::DuplicateMaterial,
        WarningKind::TextureWithoutFile,
        WarningKind::InvalidColor,
        WarningKind::GeometryDropped,
        WarningKind::RepeatedElement,
        WarningKind::MimicIgnored,
        WarningKind::NegativeJointDynamics,
        WarningKind::UnnamedRobot,
    ];

    /// The stable snake_case name, e.g. `"triangle_inequality"`.
    pub fn name(&self) -> &'static str {
        match self {
            WarningKind::TriangleInequality => "triangle_inequality",
            WarningKind::IndefiniteInertia => "indefinite_inertia",
            WarningKind::NoInertia => "no_inertia",
            WarningKind::MeshNotFound => "mesh_not_found",
            WarningKind::ReversedLimits => "reversed_limits",
            WarningKind::UnnamedMaterial => "unnamed_material",
            WarningKind::DuplicateMaterial => "duplicate_material",
            WarningKind::TextureWithoutFile => "texture_without_file",
            WarningKind::InvalidColor => "invalid_color",
            WarningKind::GeometryDropped => "geometry_dropped",
            WarningKind::RepeatedElement => "repeated_element",
            WarningKind::MimicIgnored => "mimic_ignored",
            WarningKind::NegativeJointDynamics => "negative_joint_dynamics",
            WarningKind::UnnamedRobot => "unnamed_robot",
        }
    }

    /// Why it matters and what the reader did, e.g. "the mass matrix may not be positive
    /// definite; the inertia is used as written, as Pinocchio does".
    pub fn consequence(&self) -> &'static str {
        match self {
            WarningKind::TriangleInequality => {
                "no rigid body has these moments; they are used as written, as Pinocchio does"
            }
            WarningKind::IndefiniteInertia => {
                "the mass matrix may not be positive definite; the inertia is used as written, as \
                 Pinocchio does, and forward dynamics report `Singular` where it fails"
            }
            WarningKind::NoInertia => {
                "the mass matrix is singular: forward dynamics and M⁻¹ fail with a `Singular` error"
            }
            WarningKind::MeshNotFound => {
                "kinematics and dynamics do not need it; collision checking and drawing lack the shape"
            }
            WarningKind::ReversedLimits => {
                "the joint is loaded without position limits, the meaning Bullet's files give it"
            }
            WarningKind::UnnamedMaterial => {
                "a material needs a name to be shared; this one applies where it is written only"
            }
            WarningKind::DuplicateMaterial => "the first definition is used, the others ignored",
            WarningKind::TextureWithoutFile => "the texture is ignored (it only affects drawing)",
            WarningKind::InvalidColor => "the colour is ignored (it only affects drawing)",
            WarningKind::GeometryDropped => {
                "the element is dropped: kinematics and dynamics do not need its shape, collision \
                 checking and drawing lack it"
            }
            WarningKind::RepeatedElement => {
                "the first is used, as urdfdom does; the others are ignored"
            }
            WarningKind::MimicIgnored => "the <mimic> is ignored, as Pinocchio ignores it",
            WarningKind::NegativeJointDynamics => {
                "the model uses zero instead: a negative value would feed energy into the joint"
            }
            WarningKind::UnnamedRobot => "the model's name is empty",
        }
    }
}

impl fmt::Display for WarningKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Something dubious that does not stop the model from working: what it is (its
/// [`kind`](Warning::kind)), where (element and, for files, line) and what was found. The model
/// is built as the kind's [consequence](WarningKind::consequence) says; in strict mode
/// ([`UrdfOptions::strict`](crate::urdf::UrdfOptions::strict)) every warning is an error.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Warning {
    /// What kind of warning.
    pub kind: WarningKind,
    /// The element, e.g. `link "antenna" <inertial>`.
    pub element: String,
    /// 1-based line in the file, when the description came from a file.
    pub line: Option<usize>,
    /// What was found, e.g. `principal moments 0.001, 0.001, 0.01 kg·m² violate the triangle
    /// inequality (0.001 + 0.001 < 0.01)`.
    pub message: String,
}

impl Warning {
    pub(crate) fn new(
        kind: WarningKind,
        element: impl Into<String>,
        line: Option<usize>,
        message: impl Into<String>,
    ) -> Self {
        Warning { kind, element: element.into(), line, message: message.into() }
    }

    /// Why it matters and what the reader did ([`WarningKind::consequence`]).
    pub fn consequence(&self) -> &'static str {
        self.kind.consequence()
    }

    /// The warning as the problem strict mode reports: same element, line and message, marked
    /// as a warning.
    pub fn to_problem(&self) -> Problem {
        Problem::new(
            self.element.clone(),
            self.line,
            format!("{} (warning {}: an error in strict mode)", self.message, self.kind),
        )
    }
}

impl fmt::Display for Warning {
    /// `line 7: link "a" <inertial>: what was found — why it matters`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        write!(f, "{}: {} — {}", self.element, self.message, self.consequence())
    }
}

/// Everything that can go wrong when reading, building or querying a robot description.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },

    /// A file named as input is a directory, FIFO, socket or device.
    #[error("{path}: is {kind}, not a regular file; give a file")]
    NotAFile {
        /// The path.
        path: String,
        /// What it is, e.g. `a FIFO (named pipe)`.
        kind: &'static str,
    },

    /// A file named as input is larger than the limit.
    #[error("{path}: {bytes} bytes exceed the input limit of {limit} bytes")]
    FileTooLarge {
        /// The path.
        path: String,
        /// Its size (bytes), or the bytes read before the limit was passed.
        bytes: u64,
        /// The limit (bytes).
        limit: u64,
    },

    /// A mesh file that cannot be used: an unsupported format, unreadable, malformed.
    #[error("mesh {path}: {reason}")]
    Mesh {
        /// The file.
        path: String,
        /// What is wrong (and, for a format, what would do).
        reason: String,
    },

    /// A `.xacro` file (or a URDF still containing xacro macros) was given.
    #[error(
        "{file}: this is a xacro file; expand it into plain URDF first, e.g. \
         `xacro {file} > robot.urdf` (ROS) or `python -m xacro {file} -o robot.urdf` (pip install xacro)"
    )]
    Xacro {
        /// The file.
        file: String,
    },

    /// The text is not well-formed XML.
    #[error("{file}: line {line}, column {column}: malformed XML: {message}")]
    Xml {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What the XML reader found.
        message: String,
    },

    /// The description is not valid: every problem found, each with its element and line.
    #[error("{file}: {}", join(problems))]
    Invalid {
        /// The file (or `<string>`, or the name given to a description built in code).
        file: String,
        /// All the problems found, in document order.
        problems: Vec<Problem>,
    },

    /// A built-in robot name that does not exist.
    #[error("unknown robot \"{name}\"; built-in robots: {known}")]
    UnknownRobot {
        /// The name asked for.
        name: String,
        /// The built-in names, comma-separated.
        known: String,
    },

    /// A joint name the model does not have.
    #[error("the model has no joint \"{0}\"")]
    UnknownJoint(String),

    /// A frame name the model does not have.
    #[error("the model has no frame \"{0}\"")]
    UnknownFrame(String),

    /// A link name the model does not have.
    #[error("the model has no link \"{0}\"")]
    UnknownLink(String),

    /// The model is not a serial chain that a DH table describes (see
    /// [`DhTable::from_model`](crate::dh::DhTable::from_model)).
    #[error("no DH table for this model: {0}")]
    NotDh(String),
    /// A configuration, velocity or other joint-space vector that is not valid for the model.
    #[error("{0}")]
    Configuration(String),

    /// A geometric value that is invalid (from `linkwork-geometry`).
    #[error(transparent)]
    Geometry(#[from] linkwork_geometry::Error),
}

fn join(problems: &[Problem]) -> String {
    match problems {
        [] => "invalid description".to_owned(),
        [one] => one.to_string(),
        many => {
            let list: Vec<String> = many.iter().map(Problem::to_string).collect();
            format!("{} problems: {}", many.len(), list.join("; "))
        }
    }
}

impl Error {
    /// The problems of an [`Error::Invalid`], or the error itself as a single problem.
    pub fn problems(&self) -> Vec<Problem> {
        match self {
            Error::Invalid { problems, .. } => problems.clone(),
            Error::Xml { line, message, .. } => {
                vec![Problem::new("XML", Some(*line), format!("malformed XML: {message}"))]
            }
            other => vec![Problem::new("file", None, other.to_string())],
        }
    }
}
