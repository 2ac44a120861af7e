"""Lecture mode in a real browser: JupyterLab on loopback, headless Chromium driven by Playwright, chapter 00 run,
a joint slider moved — the printed pose and the figure (an ipympl canvas) must change.

Skipped, with the reason, where Chromium (Debian's ``chromium``) or Playwright is missing; ``.ci/run`` installs both.
"""

import shutil
import time
from pathlib import Path

import pytest
from fixtures.lab import serve

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium")
sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")
if CHROMIUM is None:
    pytest.skip("Chromium is not installed (apt-get install chromium)", allow_module_level=True)

FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]


@pytest.fixture
def lab(tmp_path):
    """JupyterLab serving a copy of chapter 00 (the repository's file is not touched), on loopback only."""
    shutil.copy(ROOT / "notebooks" / "00_introduction.ipynb", tmp_path)
    settings = tmp_path / "settings" / "@jupyterlab" / "notebook-extension"
    settings.mkdir(parents=True)
    (settings / "tracker.jupyterlab-settings").write_text('{"windowingMode": "none"}')  # render every cell
    token = "robmod-browser-test"
    with serve(tmp_path, token) as base:
        yield f"{base}/lab/tree/00_introduction.ipynb?token={token}"


def test_a_slider_moves_the_arm_and_updates_the_pose(lab, tmp_path):
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.goto(lab)
        page.wait_for_selector(".jp-Notebook", timeout=120_000)
        page.get_by_text("Kernel status: Idle").first.wait_for(state="attached", timeout=120_000)  # the kernel is up
        time.sleep(2)
        page.get_by_role("menuitem", name="Run").click()
        page.get_by_text("Run All Cells", exact=True).click()
        numbers = page.locator(".widget-html", has_text="T_e(q)").first
        numbers.wait_for(timeout=180_000)
        tool = page.locator(".widget-vbox", has=numbers).first
        figure = tool.locator("canvas").first
        figure.wait_for(timeout=60_000)
        pixels = "c => c.toDataURL()"
        time.sleep(2)  # the first frame
        before_text, before_png = numbers.inner_text(), figure.evaluate(pixels)
        page.locator(".widget-slider .noUi-handle").first.focus()
        for _ in range(20):
            page.keyboard.press("ArrowRight")
        deadline = time.time() + 60
        while time.time() < deadline and (numbers.inner_text() == before_text or figure.evaluate(pixels) == before_png):
            time.sleep(0.5)
        tool.screenshot(path=str(tmp_path / "lecture_widget.png"))
        after_text, after_png = numbers.inner_text(), figure.evaluate(pixels)
        browser.close()
    assert after_text != before_text, "the printed pose did not change when the slider moved"
    assert after_png != before_png, "the figure was not redrawn when the slider moved"
