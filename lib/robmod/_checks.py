"""Input checks shared by every module: each names what was expected and what came; and robmod's warnings."""

import sys
import warnings
from pathlib import Path

import numpy as np

_PACKAGE = str(Path(__file__).resolve().parent)

ROTATION_TOL = 1e-6


def vectors(x, size, name):
    """``x`` as a float array whose last axis has length ``size``; ValueError naming the shape otherwise."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim == 0 or arr.shape[-1] != size:
        raise ValueError(f"{name} must have shape (..., {size}); got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite; it contains inf or nan")
    return arr


def matrices(x, shape, name):
    """``x`` as a float array ending in ``shape`` (e.g. (3, 3)); ValueError naming the shape otherwise."""
    arr = np.asarray(x, dtype=float)
    if arr.ndim < len(shape) or arr.shape[-len(shape):] != shape:
        dims = ", ".join(str(s) for s in shape)
        raise ValueError(f"{name} must have shape (..., {dims}); got shape {arr.shape}")
    return arr


def rotation_defect(R):
    """Largest |RᵀR − I| entry and det R for a stack of 3×3 matrices (the two things a rotation fixes)."""
    gram = np.swapaxes(R, -1, -2) @ R - np.eye(3)
    return np.abs(gram).max(axis=(-1, -2)), np.linalg.det(R)


def rotations(R, name="R", tol=ROTATION_TOL):
    """``R`` as a float (..., 3, 3) array of rotation matrices (RᵀR = I, det R = +1 within ``tol``)."""
    arr = matrices(R, (3, 3), name)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a rotation matrix; it contains inf or nan")
    defect, det = rotation_defect(arr)
    bad = (defect > tol) | (np.abs(det - 1.0) > tol)
    if np.any(bad):
        i = np.unravel_index(np.argmax(bad), bad.shape) if bad.ndim else ()
        where = f" (first at index {tuple(int(k) for k in i)})" if bad.ndim else ""
        raise ValueError(
            f"{name} must be a rotation matrix (RᵀR = I, det R = +1); got max|RᵀR − I| = "
            f"{float(np.asarray(defect)[i]):.3g}, det R = {float(np.asarray(det)[i]):.6g}{where}"
        )
    return arr


def choice(value, options, name):
    """``value`` if it is one of ``options``; a ValueError that lists them otherwise."""
    if value not in options:
        listed = ", ".join(repr(o) for o in options)
        raise ValueError(f"{name} must be one of {listed}; got {value!r}")
    return value


def fields(table, allowed, required, where):
    """Check a table of a robot file: no unknown field, every required one present (errors name ``where``)."""
    unknown = set(table) - set(allowed)
    if unknown:
        raise ValueError(f"{where}: unknown field(s) {sorted(unknown)}; allowed: {sorted(allowed)}")
    for field in required:
        if field not in table:
            raise ValueError(f"{where}: missing field {field!r}")


def warn(message, category):
    """Issue a warning attributed to the first caller outside robmod (the notebook cell or script line)."""
    level, frame = 2, sys._getframe(1)
    while frame is not None and str(Path(frame.f_code.co_filename).resolve()).startswith(_PACKAGE):
        level, frame = level + 1, frame.f_back
    warnings.warn(message, category, stacklevel=level)
