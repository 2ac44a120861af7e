"""The stored chapters stay light: each under 1 MB and all together under 5 MB, figures and animations included
(screen resolution, palette PNGs, animations of at most 250 KB; see robmod.plot)."""

from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("[0-9][0-9]_*.ipynb"))
MB = 1_000_000


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_each_chapter_is_under_one_megabyte(path):
    assert path.stat().st_size < 1 * MB, f"{path.name} weighs {path.stat().st_size / MB:.2f} MB"


def test_the_chapters_together_are_under_five_megabytes():
    assert len(NOTEBOOKS) >= 9
    total = sum(p.stat().st_size for p in NOTEBOOKS)
    assert total < 5 * MB, f"the chapters weigh {total / MB:.2f} MB together"
