"""Lecture mode: every chapter carries slideshow metadata and builds as reveal.js slides (nbconvert)."""

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = sorted((ROOT / "notebooks").glob("*.ipynb"))
TYPES = {"slide", "subslide", "fragment", "-", "skip", "notes"}


@pytest.mark.parametrize("path", CHAPTERS, ids=lambda p: p.stem)
def test_every_cell_has_a_slide_type_and_sections_start_slides(path):
    cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
    types = [c["metadata"].get("slideshow", {}).get("slide_type") for c in cells]
    assert set(types) <= TYPES, f"cells without slideshow metadata in {path.name}"
    assert types[0] == "slide"
    for cell, kind in zip(cells, types, strict=True):
        if cell["cell_type"] == "markdown" and "".join(cell["source"]).startswith("## "):
            assert kind == "slide", "".join(cell["source"])[:60]


def test_a_chapter_builds_as_slides(tmp_path):
    from nbconvert import SlidesExporter

    html, _ = SlidesExporter().from_filename(str(ROOT / "notebooks" / "01_orientation.ipynb"))
    assert "reveal" in html and "Euler" in html


def test_static_slides_are_written_under_build_not_into_notebooks(tmp_path):
    """README's static-slides command, with its output directory moved into tmp_path: the HTML lands there and
    nothing is added to notebooks/. (Static slides load reveal.js and MathJax from the network; the offline route is
    the live one, jupyterlab-rise: tests/test_rise.py.)"""
    import subprocess
    import sys

    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    command = "jupyter nbconvert --to slides --output-dir build/slides notebooks/01_orientation.ipynb"
    assert command in readme
    before = sorted(p.name for p in (ROOT / "notebooks").iterdir())
    out = tmp_path / "build" / "slides"
    subprocess.run([sys.executable, "-m", "jupyter", "nbconvert", "--to", "slides", "--output-dir", str(out),
                    str(ROOT / "notebooks" / "01_orientation.ipynb")], check=True, capture_output=True, timeout=300)
    assert (out / "01_orientation.slides.html").stat().st_size > 100_000
    assert sorted(p.name for p in (ROOT / "notebooks").iterdir()) == before
