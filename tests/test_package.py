"""The package carries its robots: robmod's wheel, installed non-editable into fresh virtual environments and used
from outside the checkout, has the whole catalogue, and the library's tests pass against it (not against lib/).

Also the lock file: every package of environment.txt is pinned in environment.lock.txt within its range, and the
locked environment installs (the library's tests run in it).
"""

import json
import re
import shutil
import zipfile

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

import fresh_env
from fresh_env import ROOT, run

CATALOGUE = sorted(p.stem for p in (ROOT / "data" / "robots").glob("*.toml"))
PROBE = """
import json, robmod
from robmod import robots
T = robots.load("puma560").fkine([0] * 6)
print(json.dumps({"file": robmod.__file__, "names": robots.names(), "p": T[:3, 3].tolist(),
                  "path": str(robots.path_of("puma560"))}))
"""


def probe(python):
    return json.loads(run([python, "-c", PROBE], cwd=fresh_env.outside()))


def test_the_wheel_carries_every_robot_file():
    names = zipfile.ZipFile(fresh_env.wheel()).namelist()
    shipped = sorted(n.split("/")[-1].removesuffix(".toml") for n in names
                     if n.startswith("robmod/robot_files/") and n.endswith(".toml"))
    assert len(CATALOGUE) >= 11 and shipped == CATALOGUE
    assert "robmod/live_view.js" in names, "the lecture views' browser module is not in the wheel"
    assert not [n for n in names if n.startswith(("data/", "lib/", "notebooks/", "tests/"))], "stray files in the wheel"


def test_a_non_editable_install_has_the_whole_catalogue():
    seen = probe(fresh_env.minimal_env())   # only the wheel and numpy
    assert seen["names"] == CATALOGUE
    assert max(abs(a - b) for a, b in zip(seen["p"], [0.4521, -0.1500, -0.4318], strict=True)) < 2e-4, seen["p"]
    assert "site-packages" in seen["file"] and not seen["file"].startswith(str(ROOT)), seen["file"]
    assert "robot_files" in seen["path"] and not seen["path"].startswith(str(ROOT)), seen["path"]


def test_the_library_tests_pass_against_the_installed_package():
    python = fresh_env.locked_env()   # environment.lock.txt, then the wheel (non-editable)
    where = fresh_env.outside() / "library-tests"
    shutil.rmtree(where, ignore_errors=True)
    shutil.copytree(ROOT / "tests", where / "tests", ignore=fresh_env.IGNORED)
    assert probe(python)["names"] == CATALOGUE
    out = run([python, "-m", "pytest", "-o", "addopts=", "-p", "no:cacheprovider", "-q", "-rs", "--rootdir", where,
               "-o", "filterwarnings=error::DeprecationWarning:robmod.*", "--doctest-modules", "--pyargs", "robmod",
               *[f"tests/{name}" for name in fresh_env.library_tests()]], cwd=where)
    assert re.search(r"\d+ passed", out) and " failed" not in out, out[-2000:]
    assert str(ROOT / "lib") not in out


def requirements(path):
    reqs = {}
    for line in path.read_text(encoding="utf-8").splitlines():
        line = line.split("#")[0].strip()
        if line and not line.startswith("-"):
            req = Requirement(line)
            reqs[canonicalize_name(req.name)] = req
    return reqs


def test_the_lock_pins_every_package_within_its_range():
    ranges, lock = requirements(ROOT / "environment.txt"), requirements(ROOT / "environment.lock.txt")
    assert "robmod" not in lock
    for req in lock.values():
        assert len(req.specifier) == 1 and next(iter(req.specifier)).operator == "==", f"not an exact pin: {req}"
    for name, req in ranges.items():
        assert name in lock, f"{name} of environment.txt is not in environment.lock.txt"
        version = next(iter(lock[name].specifier)).version
        assert req.specifier.contains(version, prereleases=True), f"{name}=={version} is outside {req.specifier}"
