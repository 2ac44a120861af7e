"""Binder (repo2docker) builds a working image: its steps, without Docker.

repo2docker reads runtime.txt (the Python) and requirements.txt (which points at environment.txt), then runs a
plain ``pip install .``. Here: a fresh virtual environment on the pinned Python, the same two pip commands in a copy
of the repository, then, from a directory outside it, chapter 00 executes in that environment's kernel and
``robots.names()`` lists the whole catalogue.
"""

import json
import re
import shutil

import pytest

import fresh_env
from fresh_env import ROOT, run

CATALOGUE = sorted(p.stem for p in (ROOT / "data" / "robots").glob("*.toml"))
EXECUTE = """
import sys, nbformat, nbclient
nb = nbformat.read(sys.argv[1], as_version=4)
nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": "."}}).execute()
nbformat.write(nb, sys.argv[1])
"""


def test_binder_files_pin_python_and_point_at_the_environment():
    assert re.fullmatch(r"python-3\.1[1-9]", (ROOT / "runtime.txt").read_text(encoding="utf-8").strip())
    assert "-r environment.txt" in (ROOT / "requirements.txt").read_text(encoding="utf-8").splitlines()
    assert not (ROOT / "binder").exists() and not (ROOT / ".binder").exists(), \
        "a binder/ folder makes repo2docker ignore the top-level runtime.txt and requirements.txt"


def test_repo2docker_steps_give_a_working_course():
    if fresh_env.pinned_python() is None:
        pytest.skip(f"no interpreter for runtime.txt's {(ROOT / 'runtime.txt').read_text().strip()} on this machine")
    python, _ = fresh_env.repo2docker_env()
    where = fresh_env.outside() / "binder"
    shutil.rmtree(where, ignore_errors=True)
    where.mkdir()
    shutil.copy(ROOT / "notebooks" / "00_introduction.ipynb", where)
    seen = json.loads(run([python, "-c", "import json, robmod; from robmod import robots; "
                                         "print(json.dumps([robmod.__file__, robots.names()]))"], cwd=where))
    assert seen[1] == CATALOGUE
    assert "site-packages" in seen[0] and not seen[0].startswith(str(ROOT)), f"robmod came from {seen[0]}"

    run([python, "-c", EXECUTE, "00_introduction.ipynb"], cwd=where, timeout=900)
    nb = json.loads((where / "00_introduction.ipynb").read_text(encoding="utf-8"))
    code = [c for c in nb["cells"] if c["cell_type"] == "code"]
    errors = [o for c in code for o in c["outputs"] if o["output_type"] == "error"]
    assert not errors, errors[:1]
    names_cell = next(c for c in code if "".join(c["source"]).strip() == "robots.names()")
    shown = "".join(names_cell["outputs"][0]["data"]["text/plain"])
    assert all(f"'{name}'" in shown for name in CATALOGUE), shown
