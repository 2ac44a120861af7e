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
    Jacobian where T(φ) is singular. The message names the configuration; DLS is the way through."""
