"""Hypothesis strategies shared by the tests: angles, unit vectors, rotations, configurations."""

import numpy as np
from hypothesis import strategies as st

angles = st.floats(-np.pi, np.pi, allow_nan=False)
unit = st.tuples(*[st.floats(-1, 1) for _ in range(4)]).filter(lambda v: np.linalg.norm(v) > 0.1)


@st.composite
def quaternions(draw):
    """A unit quaternion [η, ε] with η ≥ 0."""
    q = np.array(draw(unit))
    q /= np.linalg.norm(q)
    return q if q[0] >= 0 else -q


@st.composite
def axes(draw):
    """A unit 3-vector."""
    v = np.array(draw(st.tuples(*[st.floats(-1, 1) for _ in range(3)]).filter(lambda v: np.linalg.norm(v) > 0.1)))
    return v / np.linalg.norm(v)


@st.composite
def rotations(draw):
    """A rotation matrix from a unit quaternion (uniform enough for property tests)."""
    from robmod import orientation as ori

    return ori.quat_to_rot(draw(quaternions()))


def configurations(arm):
    """Configurations of ``arm`` within its limits (±π for revolute joints without limits)."""
    lim = arm.qlim
    lim[np.isnan(lim[:, 0])] = (-np.pi, np.pi)
    return st.tuples(*[st.floats(lo, hi) for lo, hi in lim]).map(np.array)
