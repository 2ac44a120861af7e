"""Fresh virtual environments for the install tests (tests/test_package.py, tests/test_binder.py).

Each environment is made once per test session (functools.cache) and removed at exit. Builds run in a copy of the
checkout, so nothing is written into it (no build/, no egg-info), and every check runs from a directory outside it,
so that ``import robmod`` can only find the installed package, never lib/.
"""

import atexit
import functools
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TIMEOUT = 1800  # seconds for one pip call: a full course environment is ~3 minutes with a cold cache
IGNORED = shutil.ignore_patterns(".git", ".venv*", "build", "dist", "__pycache__", "*.egg-info", ".ipynb_checkpoints",
                                 ".hypothesis", ".pytest_cache")


@functools.cache
def workdir():
    path = Path(tempfile.mkdtemp(prefix="robmod-install-"))
    atexit.register(shutil.rmtree, path, ignore_errors=True)
    return path


def run(cmd, cwd=None, timeout=TIMEOUT):
    """Run a command; on failure, the error shows its output."""
    done = subprocess.run([str(c) for c in cmd], cwd=cwd, capture_output=True, text=True, timeout=timeout)
    if done.returncode:
        raise AssertionError(f"{' '.join(map(str, cmd))} failed ({done.returncode}):\n{done.stdout[-4000:]}\n"
                             f"{done.stderr[-4000:]}")
    return done.stdout


def pinned_python():
    """The interpreter for the Python that runtime.txt pins (``python-3.11``), or None where there is none."""
    version = re.fullmatch(r"python-(\d+\.\d+)", (ROOT / "runtime.txt").read_text(encoding="utf-8").strip()).group(1)
    if f"{sys.version_info.major}.{sys.version_info.minor}" == version:
        return sys.executable
    return shutil.which(f"python{version}")


@functools.cache
def checkout_copy():
    """A copy of the checkout's files (no .git, virtual environments or build products)."""
    dest = workdir() / "checkout"
    shutil.copytree(ROOT, dest, ignore=IGNORED)
    return dest


def venv(name, python=sys.executable):
    """A new, empty virtual environment; returns its python."""
    path = workdir() / name
    run([python, "-m", "venv", path])
    py = path / "bin" / "python"
    if not py.exists():  # Windows
        py = path / "Scripts" / "python.exe"
    return py


def outside():
    """A directory outside the checkout (and outside lib/), for running checks against an installed robmod."""
    path = workdir() / "outside"
    path.mkdir(exist_ok=True)
    return path


@functools.cache
def wheel():
    """robmod's wheel, built from the copy of the checkout: ``pip wheel --no-deps``."""
    dest = workdir() / "wheel"
    run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", dest, checkout_copy()])
    (found,) = dest.glob("robmod-*.whl")
    return found


@functools.cache
def minimal_env():
    """A fresh environment with only the wheel and what it declares (numpy)."""
    py = venv("minimal")
    run([py, "-m", "pip", "install", "-q", wheel()])
    return py


@functools.cache
def locked_env():
    """A fresh environment from environment.lock.txt (exact versions), then the wheel, non-editable."""
    py = venv("locked")
    run([py, "-m", "pip", "install", "-q", "-r", ROOT / "environment.lock.txt"])
    run([py, "-m", "pip", "install", "-q", "--no-deps", wheel()])
    return py


@functools.cache
def repo2docker_env():
    """repo2docker's steps without Docker: a fresh environment on the Python of runtime.txt, then, in the
    repository, ``pip install -r requirements.txt`` and a plain ``pip install .`` (which replaces the editable
    robmod of environment.txt with an installed one). Returns its python and the repository it was built from."""
    repo = checkout_copy()
    py = venv("repo2docker", pinned_python())
    run([py, "-m", "pip", "install", "-q", "-r", "requirements.txt"], cwd=repo)
    run([py, "-m", "pip", "install", "-q", "."], cwd=repo)
    return py, repo


def library_tests():
    """The library's tests: the test modules that neither read the checkout (notebooks, README, CI files) nor
    install things themselves."""
    return sorted(p.name for p in (ROOT / "tests").glob("test_*.py")
                  if not {"parents[1]", "fresh_env"} & set(re.findall(r"parents\[1\]|fresh_env", p.read_text("utf-8"))))
