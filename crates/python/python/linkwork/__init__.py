"""linkwork: robotics in Rust, from Python.

Models (URDF, DH tables, built-in robots), forward and inverse kinematics, Jacobians, rigid-body
dynamics and trajectory generation, with numpy arrays in and out. The functions follow
Pinocchio's names and argument order (``rnea(model, data, q, v, a)``); the camelCase spellings
(``computeFrameJacobian``, ``computeMinverse``, …) are aliases, so that code written for
``pinocchio`` runs after changing its import.

Units are SI (m, rad, kg, s, N, N·m); spatial vectors and Jacobian rows are linear first,
``[v; ω]``; placements are 4x4 homogeneous matrices (``X_WF``: frame F in the world W).
"""

from . import _linkwork
from ._linkwork import *  # noqa: F401,F403 (the extension's public names)
from ._linkwork import __version__  # noqa: F401

# Pinocchio's spellings of the same functions.
forwardKinematics = forward_kinematics  # noqa: F405
updateFramePlacements = update_frame_placements  # noqa: F405
framesForwardKinematics = frames_forward_kinematics  # noqa: F405
computeFrameJacobian = compute_frame_jacobian  # noqa: F405
computeJointJacobians = compute_joint_jacobians  # noqa: F405
getFrameJacobian = get_frame_jacobian  # noqa: F405
getJointJacobian = get_joint_jacobian  # noqa: F405
frameJacobianTimeVariation = frame_jacobian_time_variation  # noqa: F405
computeMinverse = compute_minverse  # noqa: F405
nonLinearEffects = nonlinear_effects  # noqa: F405
computeGeneralizedGravity = compute_generalized_gravity  # noqa: F405
computeCoriolisMatrix = compute_coriolis_matrix  # noqa: F405
centerOfMass = center_of_mass  # noqa: F405
jacobianCenterOfMass = jacobian_center_of_mass  # noqa: F405
computeKineticEnergy = compute_kinetic_energy  # noqa: F405
computePotentialEnergy = compute_potential_energy  # noqa: F405
computeCentroidalMap = compute_centroidal_map  # noqa: F405
computeCentroidalMomentum = compute_centroidal_momentum  # noqa: F405
computeRNEADerivatives = compute_rnea_derivatives  # noqa: F405
computeABADerivatives = compute_aba_derivatives  # noqa: F405
computeGeneralizedGravityDerivatives = compute_generalized_gravity_derivatives  # noqa: F405
computeForwardKinematicsDerivatives = compute_forward_kinematics_derivatives  # noqa: F405
getFrameVelocityDerivatives = get_frame_velocity_derivatives  # noqa: F405
getFrameAccelerationDerivatives = get_frame_acceleration_derivatives  # noqa: F405
computeCentroidalDynamicsDerivatives = compute_centroidal_dynamics_derivatives  # noqa: F405

__all__ = [name for name in dir(_linkwork) if not name.startswith("_")] + [
    "forwardKinematics",
    "updateFramePlacements",
    "framesForwardKinematics",
    "computeFrameJacobian",
    "computeJointJacobians",
    "getFrameJacobian",
    "getJointJacobian",
    "frameJacobianTimeVariation",
    "computeMinverse",
    "nonLinearEffects",
    "computeGeneralizedGravity",
    "computeCoriolisMatrix",
    "centerOfMass",
    "jacobianCenterOfMass",
    "computeKineticEnergy",
    "computePotentialEnergy",
    "computeCentroidalMap",
    "computeCentroidalMomentum",
    "computeRNEADerivatives",
    "computeABADerivatives",
    "computeGeneralizedGravityDerivatives",
    "computeForwardKinematicsDerivatives",
    "getFrameVelocityDerivatives",
    "getFrameAccelerationDerivatives",
    "computeCentroidalDynamicsDerivatives",
]
