"""Checkers for the course's exercises: specific feedback on an answer, never a crash on a wrong one.

Each checker returns a :class:`Feedback` — true when the answer is right, with a message that says what is
wrong when it is not ("your matrix is the transpose of the expected one", "entry (1, 2) has the wrong sign")::

    >>> from robmod import exercises, orientation as ori
    >>> print(exercises.rotation_matrix(ori.rotz(0.3).T, ori.rotz(0.3), "R_z(0.3)"))
    ✗ R_z(0.3): your matrix is the transpose of the expected one (Rᵀ is the inverse rotation).
"""

from dataclasses import dataclass

import numpy as np

from . import orientation as ori
from . import robots, transforms


@dataclass(frozen=True)
class Feedback:
    """The verdict on an answer: ``ok`` and a message for the student; true when right."""

    ok: bool
    message: str

    def __bool__(self):
        return self.ok

    def __str__(self):
        return ("✓ " if self.ok else "✗ ") + self.message

    def _repr_markdown_(self):
        return f"**{'✓ right' if self.ok else '✗ not yet'}** — {self.message}"


def _right(what):
    return Feedback(True, f"{what}: right.")


def _wrong(what, why):
    return Feedback(False, f"{what}: {why}")


def _as_array(answer, what, shape):
    """The answer as a float array of ``shape``, or the Feedback that says why it is not one."""
    try:
        arr = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return None, _wrong(what, f"expected numbers in an array of shape {shape}; got {type(answer).__name__}")
    if arr.shape != shape:
        return None, _wrong(what, f"right idea needed in shape {shape}; your answer has shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        return None, _wrong(what, "your answer contains nan or inf")
    return arr, None


def matrix(answer, expected, what="the matrix", tol=1e-6):
    """Compare a numeric matrix with the expected one, and name the typical slip: transpose, sign, one entry."""
    expected = np.asarray(expected, dtype=float)
    arr, bad = _as_array(answer, what, expected.shape)
    if bad is not None:
        return bad
    if np.allclose(arr, expected, atol=tol):
        return _right(what)
    if expected.ndim == 2 and expected.shape[0] == expected.shape[1] and np.allclose(arr, expected.T, atol=tol):
        return _wrong(what, "your matrix is the transpose of the expected one.")
    if np.allclose(arr, -expected, atol=tol):
        return _wrong(what, "every entry has the wrong sign.")
    wrong = np.argwhere(~np.isclose(arr, expected, atol=tol))
    flipped = [tuple(int(k) for k in w) for w in wrong if np.isclose(arr[tuple(w)], -expected[tuple(w)], atol=tol)]
    if flipped and len(flipped) == len(wrong):
        where = ", ".join(str(f) for f in flipped)
        return _wrong(what, f"right shape, wrong sign of entr{'y' if len(flipped) == 1 else 'ies'} {where} "
                            "(a sin term, probably).")
    if np.allclose(arr, expected, atol=1e-2):
        return _wrong(what, "close, but not within the tolerance: are you rounding, or using degrees somewhere?")
    first = tuple(int(k) for k in wrong[0])
    return _wrong(what, f"{len(wrong)} entr{'y is' if len(wrong) == 1 else 'ies are'} wrong; the first is {first}: "
                        f"yours {arr[first]:.4g}, expected {expected[first]:.4g}.")


def rotation_matrix(answer, expected, what="R"):
    """Like :func:`matrix`, and first check that the answer is a rotation at all (RᵀR = I, det R = +1)."""
    arr, bad = _as_array(answer, what, (3, 3))
    if bad is not None:
        return bad
    if not ori.is_rotation(arr):
        det = np.linalg.det(arr)
        why = "det R = −1: a reflection, not a rotation" if np.isclose(det, -1) else "RᵀR ≠ I: not orthonormal"
        detail = matrix(arr, expected, what).message.split(": ", 1)[1]
        hint = f" Compared with the expected one: {detail}" if "sign" in detail else ""
        return _wrong(what, f"your matrix is not a rotation ({why}).{hint}")
    feedback = matrix(arr, expected, what)
    if not feedback and "transpose" in feedback.message:
        return _wrong(what, "your matrix is the transpose of the expected one (Rᵀ is the inverse rotation).")
    return feedback


def elementary_rotation(function, axis="z"):
    """Check a student's R_x/R_y/R_z(angle) function at several angles; spot degrees and transposes."""
    reference = {"x": ori.rotx, "y": ori.roty, "z": ori.rotz}[axis]
    what = f"R_{axis}"
    for angle in (0.3, -1.2, 2.5):
        try:
            value = function(angle)
        except Exception as exc:  # a student's function may fail in any way: say how, do not crash
            return _wrong(what, f"calling it with {angle} raised {type(exc).__name__}: {exc}")
        if np.allclose(np.asarray(value, dtype=float), reference(np.radians(angle)), atol=1e-9):
            return _wrong(what, "it treats the angle as degrees: numpy's sin and cos take radians.")
        feedback = rotation_matrix(value, reference(angle), f"{what}({angle})")
        if not feedback:
            return feedback
    return _right(what)


def euler_zyz(R, answer):
    """Check ZYZ angles [φ, ϑ, ψ] of R: either branch is right, as is any 2π shift."""
    arr, bad = _as_array(answer, "the ZYZ angles", (3,))
    if bad is not None:
        return bad
    if np.allclose(ori.euler_zyz_to_rot(arr), R, atol=1e-6):
        return _right("the ZYZ angles")
    if np.allclose(ori.rpy_to_rot(arr), R, atol=1e-6):
        return _wrong("the ZYZ angles", "these are the RPY (Z-Y-X) angles of R, not the ZYZ ones.")
    if np.allclose(ori.euler_zyz_to_rot(arr[::-1]), R, atol=1e-6):
        return _wrong("the ZYZ angles", "φ and ψ are swapped: φ = atan2(r23, r13), ψ = atan2(r32, −r31).")
    return _wrong("the ZYZ angles", "R_z(φ) R_y(ϑ) R_z(ψ) with your angles is not R.")


def quaternion(R, answer):
    """Check a unit quaternion [η, ε] of R (Q and −Q are the same rotation); spot vector-first order."""
    arr, bad = _as_array(answer, "the quaternion", (4,))
    if bad is not None:
        return bad
    if not np.isclose(np.linalg.norm(arr), 1.0, atol=1e-6):
        norm = np.linalg.norm(arr)
        return _wrong("the quaternion", f"a unit quaternion has η² + εᵀε = 1; yours has norm {norm:.4g}.")
    if np.allclose(ori.quat_to_rot(arr), R, atol=1e-6):
        return _right("the quaternion")
    if np.allclose(ori.quat_to_rot(np.roll(arr, 1)), R, atol=1e-6):
        return _wrong("the quaternion", "the scalar part comes first in the book: [η, ε_x, ε_y, ε_z].")
    if np.allclose(ori.quat_to_rot(arr * [1, -1, -1, -1]), R, atol=1e-6):
        return _wrong("the quaternion", "that is the quaternion of Rᵀ (the inverse): check the signs of ε.")
    return _wrong("the quaternion", "R(η, ε) with your quaternion is not R.")


def homogeneous_inverse(A, answer):
    """Check A⁻¹ of a homogeneous transformation; spot the transpose (A⁻¹ ≠ Aᵀ) and a wrong −Rᵀo."""
    arr, bad = _as_array(answer, "A⁻¹", (4, 4))
    if bad is not None:
        return bad
    A = transforms.check(A)
    expected = transforms.inverse(A)
    if np.allclose(arr, expected, atol=1e-9):
        return _right("A⁻¹")
    if np.allclose(arr, A.T, atol=1e-9):
        return _wrong("A⁻¹", "that is Aᵀ: a homogeneous transformation is not orthogonal, A⁻¹ ≠ Aᵀ.")
    if np.allclose(arr[:3, :3], expected[:3, :3], atol=1e-9):
        if np.allclose(arr[:3, 3], -A[:3, 3], atol=1e-9):
            return _wrong("A⁻¹", "the rotation part is right; the translation is −Rᵀo, not −o.")
        return _wrong("A⁻¹", "the rotation part Rᵀ is right; check the translation −Rᵀo.")
    return matrix(arr, expected, "A⁻¹")


def dh_table(rows, name, samples=5):
    """Check a DH table (rows of a, α, d, ϑ, joint) against the catalogue robot ``name``, link by link.

    A row is right when its A_i^{i-1} equals the robot's at random joint values; the first wrong row is named.
    """
    from .arm import Link, SerialArm

    arm = robots.load(name)
    try:
        links = [Link(a=r[0], alpha=r[1], d=r[2], theta=r[3], joint=r[4] if len(r) > 4 else "R") for r in rows]
    except (TypeError, ValueError, IndexError) as exc:
        return _wrong("the DH table", f"each row must be (a, alpha, d, theta, joint): {exc}")
    if len(links) != arm.n:
        return _wrong("the DH table", f"{arm.title} has {arm.n} links; your table has {len(links)} rows.")
    yours = SerialArm(links)
    q = arm.random_q(samples, seed=7)
    A_ref, A_you = arm.dh_matrices(q), yours.dh_matrices(q)
    for i in range(arm.n):
        if yours.links[i].joint != arm.links[i].joint:
            return _wrong("the DH table", f"link {i + arm.first_joint}: the joint is {arm.links[i].joint!r}, "
                                          f"yours is {yours.links[i].joint!r}.")
        if not np.allclose(A_ref[:, i], A_you[:, i], atol=1e-9):
            field = next((f for f in ("a", "alpha", "d", "theta")
                          if not np.isclose(getattr(yours.links[i], f), getattr(arm.links[i], f))), "a value")
            return _wrong("the DH table", f"row {i + arm.first_joint} is wrong: look at {field}.")
    return _right("the DH table")


def joint_torques(tau, J, gamma):
    """Check τ balancing the end-effector wrench γ (τ = Jᵀγ); spot J γ and a sign slip."""
    J, gamma = np.asarray(J, dtype=float), np.asarray(gamma, dtype=float)
    arr, bad = _as_array(tau, "τ", (J.shape[1],))
    if bad is not None:
        return bad
    expected = J.T @ gamma
    if np.allclose(arr, expected, atol=1e-9):
        return _right("τ")
    if np.allclose(arr, -expected, atol=1e-9):
        return _wrong("τ", "wrong sign: the torques that balance γ are +Jᵀγ.")
    return _wrong("τ", "τ = Jᵀ(q) γ (virtual work): the transpose of the Jacobian maps forces to torques.")


def clik_gain(K, m):
    """Check a CLIK gain: an m × m symmetric positive definite matrix, or the error diverges — say why."""
    arr, bad = _as_array(np.diag(K) if np.ndim(K) == 1 else K, "K", (m, m))
    if bad is not None:
        return bad
    if not np.allclose(arr, arr.T):
        return _wrong("K", "K must be symmetric.")
    eig = np.linalg.eigvalsh(arr)
    if np.min(eig) <= 0:
        return _wrong("K", f"your CLIK diverges: the gain matrix must be positive definite (ė = −K e); its smallest "
                           f"eigenvalue is {np.min(eig):.4g}.")
    return _right("K")


def student_versions(out_dir, notebooks=None):
    """Write the student version of each chapter to ``out_dir``: solutions cleared by nbgrader's ClearSolutions
    (standalone, no database), outputs cleared. Returns the paths written. Run: ``python -m robmod.exercises OUT``."""
    from pathlib import Path

    import nbformat
    from nbconvert.preprocessors import ClearOutputPreprocessor
    from nbgrader.preprocessors import ClearSolutions

    root = Path(__file__).resolve().parents[2]
    paths = [Path(p) for p in notebooks] if notebooks else sorted((root / "notebooks").glob("*.ipynb"))
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for path in paths:
        nb = nbformat.read(path, as_version=4)
        nb, _ = ClearSolutions(enforce_metadata=False).preprocess(nb, {})
        nb, _ = ClearOutputPreprocessor().preprocess(nb, {})
        target = out / path.name
        nbformat.write(nb, target)
        written.append(target)
    return written


if __name__ == "__main__":
    import sys

    if len(sys.argv) < 2:
        sys.exit("usage: python -m robmod.exercises OUT_DIR [NOTEBOOK ...]  (default: every chapter in notebooks/)")
    for written in student_versions(sys.argv[1], sys.argv[2:]):
        print(written)
