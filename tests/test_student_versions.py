"""Student versions are generated from the instructor notebooks (nbgrader's ClearSolutions) and still run.

Under ``--nbval-lax`` only errors count; the exercise cells are tagged ``raises-exception`` because the student
has not written the solution yet.
"""

import json
import subprocess
import sys
from pathlib import Path

from robmod import exercises

ROOT = Path(__file__).resolve().parents[1]


def test_student_versions_have_no_solutions_and_run(tmp_path):
    written = exercises.student_versions(tmp_path)
    assert len(written) == len(list((ROOT / "notebooks").glob("*.ipynb")))
    with_exercises = 0
    for path in written:
        text = path.read_text(encoding="utf-8")
        assert "### BEGIN SOLUTION" not in text and "### END SOLUTION" not in text
        nb = json.loads(text)
        assert all(not c.get("outputs") for c in nb["cells"] if c["cell_type"] == "code")
        with_exercises += "raise NotImplementedError" in text
    assert with_exercises == sum("### BEGIN SOLUTION" in p.read_text(encoding="utf-8")
                                 for p in (ROOT / "notebooks").glob("*.ipynb"))
    run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-o", "addopts=",
                          "--nbval-lax", "--nbval-current-env", "--nbval-cell-timeout=600", *map(str, written)],
                         capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stdout[-3000:]
