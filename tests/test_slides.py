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
