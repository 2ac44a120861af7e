"""robmod's robots in the libraries robotics people already trust, for cross-checks and benchmarks.

``pinocchio_model(arm)`` builds a Pinocchio model from the same robot file — the DH table and the [dynamics]
section, not a second copy of the numbers — so that comparing the two checks robmod's kinematics and
dynamics. Pinocchio (PyPI ``pin``) is not a dependency of the course: it is imported here, on demand.
"""

import numpy as np

from . import dynamics
from .arm import dh_matrix


def _dh_constant(link):
    """The constant part of A_i after the joint motion: Rz(ϑ₀) Tz(d₀) Tx(a) Rx(α) (4×4), by the one DH formula."""
    return np.array(dh_matrix(link.a, link.d, np.cos(link.theta), np.sin(link.theta), np.cos(link.alpha),
                              np.sin(link.alpha)), dtype=float)


def pinocchio_model(arm, with_dynamics=None):
    """A ``pinocchio.Model`` of ``arm``: joint i turns (or slides) about the z axis of DH frame i−1, the links'
    inertias and the motor masses come from the robot file; the end-effector is the frame ``"tool"``.

    Rotor inertias are not modelled (Pinocchio's armature lacks the rotor–link coupling of the book's
    model): compare with robot files loaded with ``Im_i = 0``. ``with_dynamics`` defaults to whether the
    robot file has a [dynamics] section.
    """
    import pinocchio as pin

    if with_dynamics is not None and not isinstance(with_dynamics, bool):
        raise TypeError(f"with_dynamics must be True, False or None (from the robot file); got {with_dynamics!r:.60}")
    with_dynamics = (arm.file_table("dynamics") is not None) if with_dynamics is None else with_dynamics
    phys = dynamics.physical(arm) if with_dynamics else None
    model = pin.Model()
    if phys is not None:
        model.gravity = pin.Motion(np.asarray(phys.gravity, dtype=float), np.zeros(3))
    parent, placement = 0, arm.base
    for i, link in enumerate(arm.links):
        joint = pin.JointModelRZ() if link.revolute else pin.JointModelPZ()
        jid = model.addJoint(parent, joint, pin.SE3(placement[:3, :3], placement[:3, 3]), f"joint{i + 1}")
        M = _dh_constant(link)
        if phys is not None:
            R, p = M[:3, :3], M[:3, 3]
            body = pin.Inertia(float(phys.mass[i]), R @ phys.com[i] + p, R @ phys.inertia[i] @ R.T)
            model.appendBodyToJoint(jid, body, pin.SE3.Identity())
            if i + 1 < arm.n and phys.motor_mass[i + 1] > 0:  # the motor of joint i+1, at the origin of frame i
                motor = pin.Inertia(float(phys.motor_mass[i + 1]), p, np.zeros((3, 3)))
                model.appendBodyToJoint(jid, motor, pin.SE3.Identity())
        parent, placement = jid, M
    tool = placement @ arm.tool
    model.addFrame(pin.Frame("tool", parent, pin.SE3(tool[:3, :3], tool[:3, 3]), pin.FrameType.OP_FRAME))
    return model
