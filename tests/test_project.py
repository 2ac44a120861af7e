"""The project's promises: a light import, and a CI that runs exactly the README's commands."""

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_import_robmod_does_not_load_sympy_or_matplotlib():
    code = ("import sys, robmod; from robmod import robots, orientation, transforms, arm; "
            "robots.load('puma560').fkine([0] * 6); print(sorted(m for m in ('sympy', 'matplotlib', 'ipywidgets') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def _readme_commands():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(r"^\s*(python -m pip install -r environment\.txt && .+)$", text, flags=re.M)


def test_readme_gives_the_two_commands_and_ci_runs_the_test_one_verbatim():
    commands = _readme_commands()
    assert len(commands) == 2, commands
    assert "jupyter lab" in commands[0]
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert commands[1] in ci.splitlines(), "'.ci/run' must run README's test command exactly"


def test_environment_installs_robmod_and_binder_reads_it():
    env = (ROOT / "environment.txt").read_text(encoding="utf-8").splitlines()
    assert "-e ." in env
    for package in ("jupyterlab", "numpy", "sympy", "matplotlib", "ipywidgets", "nbval", "pytest", "hypothesis"):
        assert any(line.startswith(package) for line in env), package
    assert "-r environment.txt" in (ROOT / "requirements.txt").read_text(encoding="utf-8").splitlines()


def test_every_chapter_is_stored_executed():
    import json

    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        nb = json.loads(path.read_text(encoding="utf-8"))
        code = [c for c in nb["cells"] if c["cell_type"] == "code" and "".join(c["source"]).strip()]
        counts = [c["execution_count"] for c in code]
        assert None not in counts, f"{path.name}: cells without a stored execution"
        assert counts == sorted(counts), f"{path.name}: not executed top to bottom in one run"


def test_the_readme_example_runs():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    code = re.search(r"```python\n(.*?)```", text, flags=re.S).group(1)
    exec(compile(code, "README.md", "exec"), {})
