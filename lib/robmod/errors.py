"""The warnings and exceptions robmod raises, so that a notebook can catch exactly the one it means."""


class RepresentationSingularityWarning(UserWarning):
    """A conversion met a representation singularity (ZYZ at ϑ = 0, π; RPY at ϑ = ±π/2; angle/axis at
    sin ϑ = 0): the returned angles are one valid solution out of infinitely many.

    Turn it into an error with ``warnings.simplefilter("error", RepresentationSingularityWarning)``.
    """
