"""Type stubs of linkwork's extension module (re-exported by ``linkwork``).

Units are SI; spatial vectors and Jacobian rows are linear first, ``[v; ω]``; placements are 4x4
homogeneous matrices of a frame in the world. ``nq``/``nv`` are the model's configuration and
velocity sizes.
"""

from typing import Callable, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Vector = npt.NDArray[np.float64]
Matrix = npt.NDArray[np.float64]
FrameRef = Union[int, str]

class LinkworkError(Exception):
    """Base class of every linkwork error."""

class DescriptionError(LinkworkError, ValueError):
    """A robot description (a model built in code, a DH table) that is not valid."""

class UrdfError(DescriptionError):
    """A URDF file or text that cannot be read or is invalid (file, line, element)."""

class UnknownNameError(LinkworkError, LookupError):
    """A robot, joint, frame or link name (or index) that does not exist."""

class DimensionError(LinkworkError, ValueError):
    """An array of the wrong length, shape or dtype, or a Data made for another Model."""

class NonFiniteError(LinkworkError, ValueError):
    """A NaN or an infinity where a finite number is needed."""

class GeometryError(LinkworkError, ValueError):
    """A pose, rotation or inertia that is not one (e.g. a rotation that is not orthonormal)."""

class KinematicsError(LinkworkError):
    """An unreachable target, a robot no closed form covers, a singular matrix, bad options."""

class DynamicsError(LinkworkError):
    """A singular mass matrix, an overflow, an invalid input."""

class TrajectoryError(LinkworkError):
    """Infeasible limits or boundary states, bad waypoints or times, an untraversable path."""

class PlanningError(LinkworkError):
    """An invalid planning problem, or no path within the planner's budget."""

class ControlError(LinkworkError):
    """A control loop or hardware interface failure."""

class ReferenceFrame:
    """Where Jacobian columns are taken and in which axes (Pinocchio's ReferenceFrame)."""

    WORLD: "ReferenceFrame"
    LOCAL: "ReferenceFrame"
    LOCAL_WORLD_ALIGNED: "ReferenceFrame"

WORLD: ReferenceFrame
"""At the world origin, world axes (spatial velocity)."""
LOCAL: ReferenceFrame
"""At the frame origin, the frame's axes (body velocity)."""
LOCAL_WORLD_ALIGNED: ReferenceFrame
"""At the frame origin, world axes (the classic geometric Jacobian, RTB's jacob0)."""

Reference = Union[ReferenceFrame, str]

class Model:
    """A robot model, built once; picklable (rebuilt from its URDF or DH text)."""

    @staticmethod
    def builtin(name: str, floating: bool = False) -> "Model":
        """A built-in robot (see builtin_robots()); a free-flyer root when floating."""
    @staticmethod
    def from_urdf(path: str, floating: bool = False, strict: bool = False) -> "Model":
        """The robot of a URDF file; strict makes warnings errors."""
    @staticmethod
    def from_urdf_string(
        text: str, floating: bool = False, strict: bool = False, name: str = "<string>"
    ) -> "Model":
        """The robot of URDF text; name is what messages call it."""
    @staticmethod
    def from_dh(table: Union[str, dict]) -> "Model":
        """The robot of a DH table (JSON text or a dict of the same format)."""
    @staticmethod
    def load(spec: str, floating: bool = False) -> "Model":
        """A built-in name, a URDF file or a DH table file (.json), as on the command line."""
    @property
    def name(self) -> str: ...
    @property
    def nq(self) -> int:
        """Configuration size."""
    @property
    def nv(self) -> int:
        """Velocity size (len of v, a, tau)."""
    @property
    def njoints(self) -> int:
        """Joints, the universe (index 0) included."""
    @property
    def nframes(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def frame_names(self) -> list[str]: ...
    @property
    def idx_qs(self) -> list[int]: ...
    @property
    def idx_vs(self) -> list[int]: ...
    @property
    def parents(self) -> list[int]: ...
    @property
    def lower_limits(self) -> Vector:
        """rad or m, len nq."""
    @property
    def upper_limits(self) -> Vector:
        """rad or m, len nq."""
    @property
    def velocity_limits(self) -> Vector:
        """rad/s or m/s, len nv."""
    @property
    def effort_limits(self) -> Vector:
        """N·m or N, len nv."""
    @property
    def armature(self) -> Vector:
        """kg·m² or kg, len nv."""
    @property
    def gravity(self) -> Vector:
        """m/s², world frame, len 3."""
    @property
    def total_mass(self) -> float:
        """kg."""
    @property
    def floating(self) -> bool: ...
    @property
    def warnings(self) -> list[str]: ...
    @property
    def has_dh_table(self) -> bool: ...
    def frame_index(self, name: str) -> int: ...
    def joint_index(self, name: str) -> int: ...
    def neutral(self) -> Vector:
        """len nq."""
    def random_configuration(self, seed: int = 0) -> Vector:
        """Uniform within the limits, len nq."""
    def within_limits(self, q: ArrayLike) -> bool: ...
    def frame_pose(self, q: ArrayLike, frame: FrameRef) -> Matrix:
        """4x4 world placement of a frame at q."""
    def to_urdf(self) -> str: ...
    def with_gravity(self, g: ArrayLike) -> "Model": ...
    def with_armature(self, armature: ArrayLike) -> "Model": ...
    def data(self) -> "Data": ...

class Data:
    """The buffers every algorithm writes, sized for one model (one per thread)."""

    def __init__(self, model: Model) -> None: ...
    @property
    def tau(self) -> Vector: ...
    @property
    def ddq(self) -> Vector: ...
    @property
    def nle(self) -> Vector: ...
    @property
    def g(self) -> Vector: ...
    @property
    def M(self) -> Matrix: ...
    @property
    def Minv(self) -> Matrix: ...
    @property
    def dtau_dq(self) -> Matrix: ...
    @property
    def dtau_dv(self) -> Matrix: ...
    @property
    def ddq_dq(self) -> Matrix: ...
    @property
    def ddq_dv(self) -> Matrix: ...
    @property
    def dg_dq(self) -> Matrix: ...
    @property
    def com(self) -> Vector: ...
    @property
    def kinetic_energy(self) -> float: ...
    @property
    def potential_energy(self) -> float: ...
    @property
    def oMi(self) -> npt.NDArray[np.float64]:
        """(njoints, 4, 4)."""
    @property
    def oMf(self) -> npt.NDArray[np.float64]:
        """(nframes, 4, 4)."""

def builtin_robots() -> list[Tuple[str, str]]: ...

# Kinematics
def forward_kinematics(
    model: Model, data: Data, q: ArrayLike, v: Optional[ArrayLike] = None, a: Optional[ArrayLike] = None
) -> None: ...
def update_frame_placements(model: Model, data: Data) -> None: ...
def frames_forward_kinematics(model: Model, data: Data, q: ArrayLike) -> None: ...
def frame_placement(model: Model, data: Data, frame: FrameRef) -> Matrix: ...
def compute_frame_placement(model: Model, data: Data, q: ArrayLike, frame: FrameRef) -> Matrix: ...
def compute_frame_jacobian(
    model: Model, data: Data, q: ArrayLike, frame: FrameRef, reference: Optional[Reference] = None
) -> Matrix:
    """6 x nv, rows [v; ω]; reference defaults to LOCAL."""
def compute_joint_jacobians(model: Model, data: Data, q: ArrayLike) -> None: ...
def get_frame_jacobian(model: Model, data: Data, frame: FrameRef, reference: Optional[Reference] = None) -> Matrix: ...
def get_joint_jacobian(model: Model, data: Data, joint: FrameRef, reference: Optional[Reference] = None) -> Matrix: ...
def frame_jacobian_time_variation(
    model: Model, data: Data, q: ArrayLike, v: ArrayLike, frame: FrameRef, reference: Optional[Reference] = None
) -> Matrix: ...
def integrate(model: Model, q: ArrayLike, v: ArrayLike) -> Vector: ...
def difference(model: Model, q0: ArrayLike, q1: ArrayLike) -> Vector: ...
def frame_placements_batch(model: Model, qs: ArrayLike, frame: FrameRef) -> npt.NDArray[np.float64]:
    """(B, 4, 4) for qs of shape (B, nq); releases the GIL."""

class AnalyticIk:
    """Closed-form IK of a 6-joint DH arm: every solution."""

    def __init__(self, model: Model, frame: Optional[FrameRef] = None) -> None: ...
    @property
    def kind(self) -> str: ...
    @property
    def frame(self) -> int: ...
    def solve(self, target: ArrayLike) -> Tuple[Matrix, list[Tuple[int, int, int]], list[bool]]:
        """(solutions (k, 6), (arm, elbow, wrist) flags, within limits)."""
    def nearest(self, target: ArrayLike, q: ArrayLike, within_limits: bool = True) -> Vector: ...

class IkResult:
    q: Vector
    converged: bool
    position_error: float
    orientation_error: float
    iterations: int
    restarts: int

class IkSolver:
    """Numerical IK of one frame (Levenberg-Marquardt by default), with restarts."""

    def __init__(
        self,
        model: Model,
        frame: FrameRef,
        method: str = "lm",
        tolerance: float = 1e-10,
        max_iterations: int = 100,
        max_attempts: int = 100,
        respect_limits: bool = True,
        position_only: bool = False,
        null_space: Optional[str] = None,
        null_space_gain: float = 0.1,
        search: str = "first",
        seed: int = 2026,
    ) -> None: ...
    def solve(self, target: ArrayLike, q0: Optional[ArrayLike] = None) -> IkResult: ...
    def solve_many(
        self, targets: ArrayLike, q0: Optional[ArrayLike] = None, chain: bool = False
    ) -> Tuple[Matrix, list[bool]]:
        """(configurations (B, nq), converged); releases the GIL."""

# Dynamics
def rnea(model: Model, data: Data, q: ArrayLike, v: ArrayLike, a: ArrayLike, f_ext: Optional[ArrayLike] = None) -> Vector: ...
def aba(model: Model, data: Data, q: ArrayLike, v: ArrayLike, tau: ArrayLike, f_ext: Optional[ArrayLike] = None) -> Vector: ...
def forward_dynamics(model: Model, data: Data, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> Vector: ...
def crba(model: Model, data: Data, q: ArrayLike) -> Matrix: ...
def compute_minverse(model: Model, data: Data, q: ArrayLike) -> Matrix: ...
def compute_rnea_derivatives(
    model: Model, data: Data, q: ArrayLike, v: ArrayLike, a: ArrayLike, f_ext: Optional[ArrayLike] = None
) -> Tuple[Matrix, Matrix, Matrix]:
    """(∂τ/∂q, ∂τ/∂v, ∂τ/∂a = M), nv × nv each; ∂τ/∂q w.r.t. the tangent space (q ⊕ δ)."""
def compute_aba_derivatives(
    model: Model, data: Data, q: ArrayLike, v: ArrayLike, tau: ArrayLike, f_ext: Optional[ArrayLike] = None
) -> Tuple[Matrix, Matrix, Matrix]:
    """(∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ = M⁻¹), nv × nv each; ∂q̈/∂q w.r.t. the tangent space."""
def compute_generalized_gravity_derivatives(model: Model, data: Data, q: ArrayLike) -> Matrix:
    """∂g/∂q (nv × nv, tangent space)."""
def compute_forward_kinematics_derivatives(model: Model, data: Data, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> None:
    """The pass read by get_frame_velocity_derivatives and get_frame_acceleration_derivatives."""
def get_frame_velocity_derivatives(
    model: Model, data: Data, frame: FrameRef, reference: Reference
) -> Tuple[Matrix, Matrix]:
    """(∂v/∂q, ∂v/∂v), 6 × nv each, of the frame's spatial velocity in `reference`."""
def get_frame_acceleration_derivatives(
    model: Model, data: Data, frame: FrameRef, reference: Reference
) -> Tuple[Matrix, Matrix, Matrix, Matrix]:
    """(∂v/∂q, ∂a/∂q, ∂a/∂v, ∂a/∂a), 6 × nv each, of the frame's spatial acceleration."""
def center_of_mass_velocity_derivatives(model: Model, data: Data, q: ArrayLike, v: ArrayLike) -> Matrix:
    """∂ċ/∂q (3 × nv, world axes, tangent space)."""
def compute_centroidal_dynamics_derivatives(
    model: Model, data: Data, q: ArrayLike, v: ArrayLike, a: ArrayLike
) -> Tuple[Matrix, Matrix, Matrix, Matrix]:
    """(∂h_G/∂q, ∂ḣ_G/∂q, ∂ḣ_G/∂v, ∂ḣ_G/∂a = A_G), 6 × nv each, about the centre of mass."""
def nonlinear_effects(model: Model, data: Data, q: ArrayLike, v: ArrayLike) -> Vector: ...
def compute_generalized_gravity(model: Model, data: Data, q: ArrayLike) -> Vector: ...
def compute_coriolis_matrix(model: Model, data: Data, q: ArrayLike, v: ArrayLike) -> Matrix: ...
def center_of_mass(
    model: Model, data: Data, q: ArrayLike, v: Optional[ArrayLike] = None, a: Optional[ArrayLike] = None
) -> Vector: ...
def center_of_mass_velocity(data: Data) -> Vector: ...
def center_of_mass_acceleration(data: Data) -> Vector: ...
def jacobian_center_of_mass(model: Model, data: Data, q: ArrayLike) -> Matrix: ...
def compute_kinetic_energy(model: Model, data: Data, q: ArrayLike, v: ArrayLike) -> float: ...
def compute_potential_energy(model: Model, data: Data, q: ArrayLike) -> float: ...
def compute_centroidal_map(model: Model, data: Data, q: ArrayLike) -> Matrix: ...
def compute_centroidal_momentum(model: Model, data: Data, q: ArrayLike, v: ArrayLike) -> Vector: ...
def rnea_batch(model: Model, qs: ArrayLike, vs: ArrayLike, as_: ArrayLike, threads: Optional[int] = None) -> Matrix: ...
def aba_batch(model: Model, qs: ArrayLike, vs: ArrayLike, taus: ArrayLike, threads: Optional[int] = None) -> Matrix: ...
def crba_batch(model: Model, qs: ArrayLike, threads: Optional[int] = None) -> npt.NDArray[np.float64]: ...

# Trajectories
class Trajectory:
    """A joint-space motion over [0, duration]; made by one static constructor per generator."""

    @staticmethod
    def trapezoid(
        q0: ArrayLike, q1: ArrayLike, max_velocity: Union[float, ArrayLike], max_acceleration: Union[float, ArrayLike],
        v0: Optional[ArrayLike] = None, v1: Optional[ArrayLike] = None, sync: str = "time",
    ) -> "Trajectory": ...
    @staticmethod
    def jerk_limited(
        q0: ArrayLike, q1: ArrayLike, max_velocity: Union[float, ArrayLike], max_acceleration: Union[float, ArrayLike],
        max_jerk: Union[float, ArrayLike], v0: Optional[ArrayLike] = None, a0: Optional[ArrayLike] = None,
        v1: Optional[ArrayLike] = None, a1: Optional[ArrayLike] = None, sync: str = "time",
    ) -> "Trajectory": ...
    @staticmethod
    def cubic(q0: ArrayLike, qf: ArrayLike, duration: float, v0: Optional[ArrayLike] = None, vf: Optional[ArrayLike] = None) -> "Trajectory": ...
    @staticmethod
    def quintic(
        q0: ArrayLike, qf: ArrayLike, duration: float, v0: Optional[ArrayLike] = None, vf: Optional[ArrayLike] = None,
        a0: Optional[ArrayLike] = None, af: Optional[ArrayLike] = None,
    ) -> "Trajectory": ...
    @staticmethod
    def cubic_spline(waypoints: ArrayLike, times: ArrayLike, velocities: Union[str, ArrayLike, None] = None) -> "Trajectory": ...
    @staticmethod
    def bspline(points: ArrayLike, times: ArrayLike, order: Optional[int] = None) -> "Trajectory": ...
    @staticmethod
    def time_optimal(
        waypoints: ArrayLike, max_velocity: Union[float, ArrayLike], max_acceleration: Union[float, ArrayLike],
        knots: Optional[ArrayLike] = None, intervals: int = 1000, start_speed: float = 0.0, end_speed: float = 0.0,
        model: Optional[Model] = None, max_torque: Union[float, ArrayLike, None] = None,
    ) -> "Trajectory": ...
    @property
    def dim(self) -> int: ...
    @property
    def duration(self) -> float:
        """s."""
    @property
    def kind(self) -> str: ...
    @property
    def continuity(self) -> str: ...
    @property
    def notes(self) -> list[str]: ...
    def sample(self, t: float, jerk: bool = False) -> Tuple[Vector, ...]:
        """(position, velocity, acceleration[, jerk]) at t (s)."""
    def sample_many(self, ts: ArrayLike, jerk: bool = False) -> Tuple[Matrix, ...]:
        """Each (T, dim); releases the GIL."""

# Planning
class BoxWorld:
    """Axis-aligned boxes in configuration space: a state is valid outside every box."""

    def __init__(self, dimension: int, boxes: Sequence[Tuple[ArrayLike, ArrayLike]] = ...) -> None: ...
    def is_valid(self, q: ArrayLike) -> bool: ...

class RobotWorld:
    """A robot among boxes, checked natively (sphere covers, self-collision)."""

    def __init__(
        self,
        model: Model,
        boxes: Sequence[Tuple[str, Sequence[float], Sequence[float]]] = ...,
        joints: Optional[Sequence[str]] = None,
        self_collision: bool = True,
    ) -> None: ...
    @property
    def dimension(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def warnings(self) -> list[str]: ...
    def bounds(self) -> list[Vector]: ...
    def is_valid(self, q: ArrayLike) -> bool: ...
    def why_invalid(self, q: ArrayLike) -> Optional[str]: ...

class PlanResult:
    solved: bool
    path: Matrix
    length: float
    raw_length: float
    samples: int
    checks: int
    reason: str
    planner: str

Validity = Union[BoxWorld, RobotWorld, Callable[[Vector], bool]]

def plan(
    start: ArrayLike,
    goal: ArrayLike,
    validity: Validity,
    lower: Optional[ArrayLike] = None,
    upper: Optional[ArrayLike] = None,
    planner: str = "rrt-connect",
    seed: int = 0,
    time_limit: Optional[float] = None,
    max_samples: int = 1_000_000,
    range: float = 0.2,
    simplify: bool = True,
    resolution: float = 0.002,
) -> PlanResult: ...
def path_valid(
    path: ArrayLike,
    validity: Validity,
    lower: Optional[ArrayLike] = None,
    upper: Optional[ArrayLike] = None,
    resolution: float = 0.002,
) -> bool: ...

# Control
class Run:
    """A control run, one row per tick."""

    times: Vector
    position: Matrix
    velocity: Matrix
    effort: Matrix
    reference: Matrix
    joints: list[str]
    backend: str
    def rms_error(self) -> Vector: ...

def track(
    model: Model,  # backend: "dynamics", "rapier" or "mock" (the trajectory controller's positions)
    reference: Trajectory,
    controller: str = "computed_torque",
    backend: str = "dynamics",
    rate: float = 1000.0,
    omega: float = 20.0,
    zeta: float = 1.0,
    duration: Optional[float] = None,
    plant: Optional[Model] = None,
) -> Run: ...
def simulate(
    model: Model,
    controller: Callable[[float, Vector, Vector], ArrayLike],
    duration: float,
    rate: float = 1000.0,
    backend: str = "dynamics",
    q0: Optional[ArrayLike] = None,
    v0: Optional[ArrayLike] = None,
) -> Run: ...
