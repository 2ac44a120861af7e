"""transforms: homogeneous transformations, their inverse through Rᵀ, points, composition (book 2.7)."""

import numpy as np
import pytest
from hypothesis import given
from strategies import axes, rotations

from robmod import orientation as ori
from robmod import transforms as tf


@given(rotations(), axes(), axes())
def test_homogeneous_maps_points_like_R_p_plus_o(R, o, p):
    A = tf.homogeneous(R, o)
    assert np.allclose(tf.apply(A, p), R @ p + o)
    assert np.allclose((A @ np.r_[p, 1.0])[:3], R @ p + o)


@given(rotations(), axes())
def test_inverse_is_not_the_transpose_but_undoes_A(R, o):
    A = tf.homogeneous(R, o)
    Ainv = tf.inverse(A)
    assert np.allclose(Ainv @ A, np.eye(4)) and np.allclose(A @ Ainv, np.eye(4))
    assert np.allclose(Ainv[:3, :3], R.T) and np.allclose(Ainv[:3, 3], -R.T @ o)
    assert not np.allclose(Ainv, A.T)  # o ≠ 0: A⁻¹ ≠ Aᵀ


@given(rotations(), rotations(), axes(), axes())
def test_compose_current_and_fixed(R1, R2, o1, o2):
    A1, A2 = tf.homogeneous(R1, o1), tf.homogeneous(R2, o2)
    assert np.allclose(tf.compose(A1, A2), A1 @ A2)
    assert np.allclose(tf.compose(A1, A2, frame="fixed"), A2 @ A1)


def test_batched():
    R = ori.rotz(np.linspace(0, 1, 10))
    p = np.arange(30.0).reshape(10, 3)
    A = tf.homogeneous(R, p)
    assert A.shape == (10, 4, 4)
    assert np.allclose(tf.inverse(A)[4], tf.inverse(A[4]))
    assert np.allclose(tf.apply(A, p)[7], tf.apply(A[7], p[7]))
    assert tf.homogeneous(p=[1, 2, 3]).shape == (4, 4)


def test_bad_input():
    with pytest.raises(ValueError, match=r"last row \[0, 0, 0, 1\]"):
        tf.inverse(np.ones((4, 4)))
    with pytest.raises(ValueError, match="the rotation part of A must be a rotation matrix"):
        tf.inverse(np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match=r"A must have shape \(\.\.\., 4, 4\); got shape \(3, 3\)"):
        tf.inverse(np.eye(3))
    with pytest.raises(ValueError, match=r"points must have shape \(\.\.\., 3\); got shape \(2,\)"):
        tf.apply(np.eye(4), [1.0, 2.0])
    with pytest.raises(ValueError, match="at least one"):
        tf.compose()


def test_a_nan_in_the_translation_is_refused():
    """Issue 11: only the rotation part was checked, so a nan translation passed through inverse and apply."""
    A = tf.homogeneous(ori.rotz(0.3), [1.0, 0.0, 0.0])
    A[1, 3] = np.nan
    for fn in (tf.inverse, tf.check, lambda A: tf.apply(A, [0.0, 0.0, 0.0])):
        with pytest.raises(ValueError, match=r"A must be finite; it contains inf or nan \(first at index \(1, 3\)"):
            fn(A)
    with pytest.raises(ValueError, match="p must be finite"):
        tf.homogeneous(np.eye(3), [np.inf, 0.0, 0.0])


@pytest.mark.parametrize("call, error, message", [
    (lambda: tf.homogeneous(ori.rotz(np.zeros(2)), np.zeros((3, 3))), ValueError, r"R \(2, 3\), p \(3, 3\)"),
    (lambda: tf.apply(np.eye(4), "origin"), TypeError, "points must be an array"),
    (lambda: tf.apply(np.tile(np.eye(4), (2, 1, 1)), np.zeros((3, 3))), ValueError, "A .*points"),
    (lambda: tf.inverse(np.eye(4) + 1j), ValueError, "A must be real"),
    (lambda: tf.compose(np.eye(4), None), TypeError, "A2 must be"),
])
def test_bad_input_is_refused_by_name(call, error, message):
    with pytest.raises(error, match=message):
        call()
