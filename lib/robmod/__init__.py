"""robmod: the library behind the robot-modelling course (Siciliano et al., *Robotics*, Springer 2009).

Submodules load on first use, so ``import robmod`` stays light: sympy and matplotlib are imported only
by the modules that need them (``symbolic``, ``plot``, ``widgets``)::

    >>> from robmod import robots, orientation as ori
    >>> arm = robots.load("three_link_planar")
    >>> arm.fkine([0, 0, 0])[:3, 3]
    array([1.5, 0. , 0. ])
"""

import importlib

__version__ = "0.1.0"

_SUBMODULES = ("arm", "clik", "differential", "dynamics", "errors", "exercises", "ik", "objectives", "orientation",
               "peers", "plot", "robots", "statics", "symbolic", "trajectory", "transforms", "widgets")
__all__ = list(_SUBMODULES)


def __getattr__(name):
    """Import a submodule on first access (PEP 562), e.g. ``robmod.orientation``."""
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'robmod' has no attribute {name!r}")
