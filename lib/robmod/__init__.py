"""robmod: the library behind the robot-modelling course (Siciliano et al., *Robotics*, Springer 2009).

Submodules load on first use, so ``import robmod`` stays light: sympy and matplotlib are imported only
by the modules that need them (``symbolic``, ``plot``, ``widgets``)::

    >>> from robmod import robots, orientation as ori
    >>> arm = robots.load("three_link_planar")
    >>> arm.fkine([0, 0, 0])[:3, 3]
    array([1.5, 0. , 0. ])
"""

import importlib
import re

from numpy import __version__ as _numpy_version

__version__ = "0.1.0"
NUMPY_REQUIRED = (2, 0)  # as pyproject.toml's dependencies: numpy>=2.0


def _check_numpy(version):
    """None if numpy ``version`` (e.g. '2.1.3') is at least :data:`NUMPY_REQUIRED`; an ImportError saying so if not."""
    m = re.match(r"(\d+)\.(\d+)", version)
    if not m or (int(m.group(1)), int(m.group(2))) < NUMPY_REQUIRED:
        need = ".".join(map(str, NUMPY_REQUIRED))
        raise ImportError(f"robmod needs numpy >= {need}; numpy {version} is installed. Upgrade it: "
                          f"pip install 'numpy>={need}'")


_check_numpy(_numpy_version)

_SUBMODULES = ("arm", "clik", "differential", "dynamics", "errors", "exercises", "grading", "ik", "objectives",
               "orientation", "peers", "plot", "robots", "statics", "symbolic", "trajectory", "transforms", "widgets")
__all__ = list(_SUBMODULES)


def __getattr__(name):
    """Import a submodule on first access (PEP 562), e.g. ``robmod.orientation``."""
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'robmod' has no attribute {name!r}")
