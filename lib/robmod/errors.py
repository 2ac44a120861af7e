"""The warnings and exceptions robmod raises, so that a notebook can catch exactly the one it means."""


class RepresentationSingularityWarning(UserWarning):
    """A conversion met a representation singularity (ZYZ at ϑ = 0, π; RPY at ϑ = ±π/2; angle/axis at
    sin ϑ = 0): the returned angles are one valid solution out of infinitely many.

    Turn it into an error with ``warnings.simplefilter("error", RepresentationSingularityWarning)``.
    """


class KinematicSingularityWarning(UserWarning):
    """A configuration at (or within tolerance of) a kinematic singularity: the answer returned is valid
    but not unique (an IK solution at the shoulder singularity) or ill-conditioned (huge joint velocities)."""


class SingularityError(ValueError):
    """No valid answer exists at this configuration: J⁻¹ or J† at a kinematic singularity, or the analytical
    Jacobian where T(φ) is singular, or a B(q) that cannot be inverted. The message names the configuration; DLS
    is the way through. A run stopped by one carries what it computed up to there as ``err.result`` (else None)."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


class DivergenceError(ValueError):
    """A simulation stopped because it blew up (an Euler step too long for the gain, a non-finite value, a path
    the arm cannot follow). The message says why; ``err.result`` holds what was computed up to the last good step."""

    def __init__(self, message, result=None):
        super().__init__(message)
        self.result = result


class ConvergenceWarning(UserWarning):
    """A run went on, but not as it should: an unstable gain for the Euler step at some configuration, or an
    orientation error past the range where the chosen representation of it makes sense."""
