"""Agreement with Pinocchio (the `pin` wheel) in the same process, to 1e-9: forward kinematics,
frame placements, Jacobians in the three references, RNEA (with external forces), CRBA, ABA,
M⁻¹, gravity, non-linear effects, Coriolis, centre of mass, energies, centroidal momentum and
the derivatives of RNEA, ABA and gravity, on vendor URDFs (example-robot-data) and the built-in robots' files, fixed and free-flyer roots."""

import numpy as np
import pinocchio as pin
import pytest

import linkwork as lw
from conftest import ROBOTS

STATES = 3


def load(name):
    path, floating = ROBOTS[name]
    ours = lw.Model.from_urdf(str(path), floating=floating)
    if floating:
        theirs = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    else:
        theirs = pin.buildModelFromUrdf(str(path))
    return ours, theirs


def states(model, seed):
    rng = np.random.default_rng(seed)
    for k in range(STATES):
        q = model.random_configuration(seed=seed * 100 + k)
        v = rng.uniform(-2.0, 2.0, model.nv)
        a = rng.uniform(-5.0, 5.0, model.nv)
        tau = rng.uniform(-10.0, 10.0, model.nv)
        yield q, v, a, tau


def symmetric(upper):
    """Pinocchio fills the upper triangle of M and M⁻¹ only."""
    return np.triu(upper) + np.triu(upper, 1).T


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_same_joints(name):
    ours, theirs = load(name)
    assert (ours.nq, ours.nv, ours.njoints) == (theirs.nq, theirs.nv, theirs.njoints)
    assert ours.joint_names == list(theirs.names)
    assert ours.idx_qs == list(theirs.idx_qs)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_kinematics(name, compared):
    ours, theirs = load(name)
    d, pd = ours.data(), theirs.createData()
    # Frames that have one name in each model (a link and a joint may share one).
    ours_names = ours.frame_names
    shared = [
        f.name
        for f in theirs.frames
        if ours_names.count(f.name) == 1 and sum(g.name == f.name for g in theirs.frames) == 1
    ]
    assert len(shared) >= ours.njoints - 1
    for q, v, a, _ in states(ours, 1):
        lw.forward_kinematics(ours, d, q)
        lw.update_frame_placements(ours, d)
        pin.forwardKinematics(theirs, pd, q)
        pin.updateFramePlacements(theirs, pd)
        oMi = d.oMi
        for i in range(1, ours.njoints):
            compared.close(oMi[i], pd.oMi[i].homogeneous, f"{name} oMi[{i}]")
        oMf = d.oMf
        for frame in shared:
            compared.close(oMf[ours.frame_index(frame)], pd.oMf[theirs.getFrameId(frame)].homogeneous, f"{name} oMf[{frame}]")
        # Jacobians, every joint, every reference.
        lw.compute_joint_jacobians(ours, d, q)
        pin.computeJointJacobians(theirs, pd, q)
        for i in range(1, ours.njoints):
            for r_ours, r_pin in [
                (lw.WORLD, pin.WORLD),
                (lw.LOCAL, pin.LOCAL),
                (lw.LOCAL_WORLD_ALIGNED, pin.LOCAL_WORLD_ALIGNED),
            ]:
                compared.close(
                    lw.get_joint_jacobian(ours, d, i, r_ours),
                    pin.getJointJacobian(theirs, pd, i, r_pin),
                    f"{name} J joint {i} {r_ours}",
                )
        last = shared[-1]
        compared.close(
            lw.compute_frame_jacobian(ours, d, q, last, lw.LOCAL_WORLD_ALIGNED),
            pin.computeFrameJacobian(theirs, pd, q, theirs.getFrameId(last), pin.LOCAL_WORLD_ALIGNED),
            f"{name} frame Jacobian {last}",
        )
        compared.close(
            lw.frame_jacobian_time_variation(ours, d, q, v, last, lw.LOCAL),
            pin.frameJacobianTimeVariation(theirs, pd, q, v, theirs.getFrameId(last), pin.LOCAL),
            f"{name} dJ/dt {last}",
        )
        compared.close(lw.integrate(ours, q, v * 0.1), pin.integrate(theirs, q, v * 0.1), f"{name} integrate")
    assert compared.entries > 100


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_dynamics(name, compared):
    ours, theirs = load(name)
    d, pd = ours.data(), theirs.createData()
    for q, v, a, tau in states(ours, 2):
        compared.close(lw.rnea(ours, d, q, v, a), pin.rnea(theirs, pd, q, v, a), f"{name} rnea")
        compared.close(lw.crba(ours, d, q), symmetric(pin.crba(theirs, pd, q)), f"{name} crba")
        compared.close(lw.aba(ours, d, q, v, tau), pin.aba(theirs, pd, q, v, tau), f"{name} aba")
        compared.close(
            lw.forward_dynamics(ours, d, q, v, tau), pin.aba(theirs, pd, q, v, tau), f"{name} fd"
        )
        compared.close(
            lw.compute_minverse(ours, d, q), symmetric(pin.computeMinverse(theirs, pd, q)), f"{name} Minv"
        )
        compared.close(
            lw.compute_generalized_gravity(ours, d, q),
            pin.computeGeneralizedGravity(theirs, pd, q),
            f"{name} g",
        )
        compared.close(lw.nonlinear_effects(ours, d, q, v), pin.nonLinearEffects(theirs, pd, q, v), f"{name} nle")
        compared.close(
            lw.compute_coriolis_matrix(ours, d, q, v),
            pin.computeCoriolisMatrix(theirs, pd, q, v),
            f"{name} C",
        )
        lw.center_of_mass(ours, d, q, v, a)
        pin.centerOfMass(theirs, pd, q, v, a)
        compared.close(d.com, pd.com[0], f"{name} com")
        compared.close(lw.center_of_mass_velocity(d), pd.vcom[0], f"{name} vcom")
        compared.close(lw.center_of_mass_acceleration(d), pd.acom[0], f"{name} acom")
        compared.close(
            lw.jacobian_center_of_mass(ours, d, q), pin.jacobianCenterOfMass(theirs, pd, q), f"{name} Jcom"
        )
        compared.close(
            lw.compute_kinetic_energy(ours, d, q, v), pin.computeKineticEnergy(theirs, pd, q, v), f"{name} T"
        )
        compared.close(
            lw.compute_potential_energy(ours, d, q), pin.computePotentialEnergy(theirs, pd, q), f"{name} V"
        )
        compared.close(
            lw.compute_centroidal_map(ours, d, q), pin.computeCentroidalMap(theirs, pd, q), f"{name} Ag"
        )
        compared.close(
            lw.compute_centroidal_momentum(ours, d, q, v),
            pin.computeCentroidalMomentum(theirs, pd, q, v).vector,
            f"{name} hg",
        )
    assert compared.entries > 100


@pytest.mark.parametrize("name", ["ur5", "talos_floating"])
def test_external_forces(name, compared):
    ours, theirs = load(name)
    d, pd = ours.data(), theirs.createData()
    rng = np.random.default_rng(3)
    for q, v, a, tau in states(ours, 3):
        f = rng.uniform(-20.0, 20.0, (ours.njoints, 6))
        fext = pin.StdVec_Force()
        for row in f:
            fext.append(pin.Force(row[:3], row[3:]))
        compared.close(lw.rnea(ours, d, q, v, a, f), pin.rnea(theirs, pd, q, v, a, fext), f"{name} rnea f_ext")
        compared.close(lw.aba(ours, d, q, v, tau, f), pin.aba(theirs, pd, q, v, tau, fext), f"{name} aba f_ext")
    assert compared.entries > 0


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_derivatives(name, compared):
    """computeRNEADerivatives, computeABADerivatives (with and without external wrenches) and
    computeGeneralizedGravityDerivatives, every entry, relative to each matrix's largest."""
    ours, theirs = load(name)
    d, pd = ours.data(), theirs.createData()
    # Before any call the matrices have their shape (zeros), as Pinocchio's Data.
    for m in (d.dtau_dq, d.dtau_dv, d.ddq_dq, d.ddq_dv, d.dg_dq):
        assert m.shape == (ours.nv, ours.nv) and not m.any()
    rng = np.random.default_rng(4)
    for q, v, a, tau in states(ours, 4):
        f = rng.uniform(-20.0, 20.0, (ours.njoints, 6))
        fext = pin.StdVec_Force()
        for row in f:
            fext.append(pin.Force(row[:3], row[3:]))

        def close(got, want, what):
            # Compared relative to the matrix's largest entry (at least 1), NaN-aware.
            compared.close(got, want, f"{name} {what}")

        for extra, pextra, tag in [((), (), ""), ((f,), (fext,), " f_ext")]:
            got = lw.compute_rnea_derivatives(ours, d, q, v, a, *extra)
            want = pin.computeRNEADerivatives(theirs, pd, q, v, a, *pextra)
            close(got[0], want[0], "dtau_dq" + tag)
            close(got[1], want[1], "dtau_dv" + tag)
            close(got[2], symmetric(pd.M), "dtau_da" + tag)
            close(d.dtau_dq, want[0], "data.dtau_dq" + tag)
            got = lw.compute_aba_derivatives(ours, d, q, v, tau, *extra)
            want = pin.computeABADerivatives(theirs, pd, q, v, tau, *pextra)
            close(got[0], want[0], "ddq_dq" + tag)
            close(got[1], want[1], "ddq_dv" + tag)
            close(got[2], symmetric(want[2]), "ddq_dtau" + tag)
            close(d.ddq_dv, want[1], "data.ddq_dv" + tag)
        close(
            lw.compute_generalized_gravity_derivatives(ours, d, q),
            pin.computeGeneralizedGravityDerivatives(theirs, pd, q),
            "dg_dq",
        )
    assert compared.entries > 100


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_kinematics_and_centroidal_derivatives(name, compared):
    """computeForwardKinematicsDerivatives with getFrameVelocityDerivatives and
    getFrameAccelerationDerivatives of the last frame in the three references,
    getCenterOfMassVelocityDerivatives and computeCentroidalDynamicsDerivatives."""
    ours, theirs = load(name)
    d, pd = ours.data(), theirs.createData()
    frame = theirs.frames[theirs.nframes - 1].name
    pframe = theirs.getFrameId(frame)
    for q, v, a, _ in states(ours, 3):
        lw.computeForwardKinematicsDerivatives(ours, d, q, v, a)
        pin.computeForwardKinematicsDerivatives(theirs, pd, q, v, a)
        for ref, pref in [("local", pin.LOCAL), (lw.ReferenceFrame.WORLD, pin.WORLD),
                          ("local_world_aligned", pin.LOCAL_WORLD_ALIGNED)]:
            got = lw.get_frame_velocity_derivatives(ours, d, frame, ref)
            want = pin.getFrameVelocityDerivatives(theirs, pd, pframe, pref)
            for k, what in enumerate(["dv_dq", "dv_dv"]):
                compared.close(got[k], want[k], f"{name} {ref} {what}")
            got = lw.getFrameAccelerationDerivatives(ours, d, frame, ref)
            want = pin.getFrameAccelerationDerivatives(theirs, pd, pframe, pref)
            for k, what in enumerate(["v_dq", "a_dq", "a_dv", "a_da"]):
                compared.close(got[k], want[k], f"{name} {ref} {what}")
        pin.centerOfMass(theirs, pd, q, v)
        compared.close(lw.center_of_mass_velocity_derivatives(ours, d, q, v),
                       pin.getCenterOfMassVelocityDerivatives(theirs, pd), f"{name} dvcom_dq")
        got = lw.computeCentroidalDynamicsDerivatives(ours, d, q, v, a)
        want = pin.computeCentroidalDynamicsDerivatives(theirs, pd, q, v, a)
        for k, what in enumerate(["dh_dq", "dhdot_dq", "dhdot_dv", "dhdot_da"]):
            compared.close(got[k], want[k], f"{name} {what}")
    assert compared.entries > 100


def test_pinocchio_placements_are_accepted_as_targets():
    ours, theirs = load("ur5")
    d, pd = ours.data(), theirs.createData()
    q = ours.random_configuration(seed=5)
    pin.framesForwardKinematics(theirs, pd, q)
    target = pd.oMf[theirs.getFrameId("tool0")]  # a pinocchio.SE3
    result = lw.IkSolver(ours, "tool0").solve(target)
    assert result.converged
    reached = lw.compute_frame_placement(ours, d, result.q, "tool0")
    assert np.abs(reached - target.homogeneous).max() < 1e-9


def test_pinocchio_spellings_are_the_same_functions():
    assert lw.computeMinverse is lw.compute_minverse
    assert lw.computeFrameJacobian is lw.compute_frame_jacobian
    assert lw.nonLinearEffects is lw.nonlinear_effects
