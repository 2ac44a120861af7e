"""Live slides in a real browser, offline: a chapter opened in RISE mode (jupyterlab-rise, reveal.js bundled) from
JupyterLab on loopback, headless Chromium driven by Playwright, every request off this machine refused.

The first slide renders (with its typeset mathematics on a later slide), the next-slide key moves on, and a widget
on a slide responds to its slider. Skipped, with the reason, where Chromium (Debian's ``chromium``), Playwright or
jupyterlab-rise is missing; ``.ci/run`` installs all three.
"""

import contextlib
import shutil
import time
from pathlib import Path
from urllib.parse import urlparse

import pytest
from fixtures import lab

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium")
sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")
pytest.importorskip("jupyterlab_rise", reason="jupyterlab-rise is not installed (it is in environment.txt)")
if CHROMIUM is None:
    pytest.skip("Chromium is not installed (apt-get install chromium)", allow_module_level=True)

FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]
CHAPTER = "00_introduction.ipynb"


@contextlib.contextmanager
def serve(tmp_path):
    """JupyterLab serving a copy of chapter 00 (the repository's file is not touched), on loopback only; gives the URL
    of the chapter in RISE mode (jupyterlab-rise serves it under /rise/<path>)."""
    shutil.copy(ROOT / "notebooks" / CHAPTER, tmp_path)
    token = "robmod-rise-test"
    with lab.serve(tmp_path, token) as base:
        yield f"{base}/rise/{CHAPTER}?token={token}"


def present(page):
    """The text of the slide on screen (the innermost present section: a subslide if there is one)."""
    return page.evaluate("""() => {
        const all = [...document.querySelectorAll('.reveal .slides section.present')];
        const inner = all.filter(s => !s.querySelector('section.present'));
        return inner.length ? inner[inner.length - 1].innerText : '';
    }""")


@pytest.fixture(scope="module")
def seen(tmp_path_factory):
    """One visit: open chapter 00 in RISE mode with every request off this machine refused, read the first slide,
    press the next-slide key, run the chapter slide by slide up to the arm's sliders, and move a slider."""
    tmp_path = tmp_path_factory.mktemp("rise")
    seen = {"off_machine": []}
    with serve(tmp_path) as url, sync_api.sync_playwright() as p:
        def only_loopback(route):
            host = urlparse(route.request.url).hostname or ""
            if route.request.url.startswith(("data:", "blob:")) or host in ("127.0.0.1", "localhost"):
                route.continue_()
            else:
                seen["off_machine"].append(route.request.url)
                route.abort()

        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.route("**/*", only_loopback)
        page.goto(url)
        page.wait_for_selector(".reveal .slides section.present", timeout=120_000)
        page.wait_for_function("() => document.querySelector('.reveal .slides section.present').innerText"
                               ".includes('00 · Introduction')", timeout=60_000)
        seen["first"] = present(page)
        page.screenshot(path=str(tmp_path / "rise_first_slide.png"))

        page.keyboard.press("Space")                       # reveal.js: next slide
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and present(page) == seen["first"]:
            time.sleep(0.3)
        seen["second"] = present(page)

        # Run the chapter slide by slide: Shift+Enter runs the selected cell and moves on (once a cell has the
        # focus), up to and including the cell that shows the three-link arm's sliders.
        page.locator(".reveal section.present:not(:has(section)) .jp-Cell").first.click()
        active = page.locator(".reveal .jp-Cell.jp-mod-active")
        for _ in range(80):
            source = active.first.inner_text()
            page.keyboard.press("Shift+Enter")
            time.sleep(0.5)
            if "widgets.arm_sliders" in source:
                break
        widget_cell = page.locator(".reveal .jp-CodeCell", has_text="widgets.arm_sliders").first
        widget_cell.locator(".jp-OutputArea-output").first.wait_for(timeout=180_000)   # the kernel answered
        seen["names_output"] = page.locator(".reveal .jp-CodeCell", has_text="robots.names()").first.inner_text()
        seen["math"] = page.locator(".reveal mjx-container").count()
        sliders = widget_cell.locator(".widget-slider .noUi-handle")
        numbers = widget_cell.locator(".widget-html", has_text="T_e(q)").first
        try:
            sliders.first.wait_for(state="visible", timeout=30_000)
            numbers.wait_for(timeout=30_000)
        except sync_api.TimeoutError:
            seen["widget_output"] = widget_cell.locator(".jp-OutputArea").first.inner_text()
        else:
            before = numbers.inner_text()
            sliders.first.focus()
            for _ in range(20):
                page.keyboard.press("ArrowRight")
            deadline = time.monotonic() + 60
            while time.monotonic() < deadline and numbers.inner_text() == before:
                time.sleep(0.5)
            seen["pose"] = (before, numbers.inner_text())
        page.screenshot(path=str(tmp_path / "rise_widget_slide.png"))
        browser.close()
    return seen


def test_the_first_slide_renders_offline(seen):
    assert "00 · Introduction" in seen["first"] and "Welcome to" in seen["first"], seen["first"][:200]
    assert seen["math"] > 0, "no typeset mathematics on the slides (the bundled MathJax did not run)"
    # Only the reveal.js theme's web fonts are asked for off this machine; refused, the slides use local fonts.
    others = [u for u in seen["off_machine"] if not u.startswith("https://fonts.googleapis.com/")]
    assert not others, others


def test_the_next_slide_key_moves_on(seen):
    assert seen["second"] != seen["first"] and "Contents" in seen["second"], seen["second"][:200]


def test_cells_run_live_on_the_slides(seen):
    assert "puma560" in seen["names_output"] and "[" in seen["names_output"], seen["names_output"][:300]


@pytest.mark.xfail(reason="jupyterlab-rise 0.43.1's slide app cannot load the ipywidgets 8 widget manager "
                          "('Shared module @jupyterlab/console doesn't exist in shared scope'; upstream "
                          "jupyterlab-contrib/rise issues 119 and 126): the widget shows as text on a slide, "
                          "live in the notebook view", strict=False)
def test_a_widget_on_a_slide_responds(seen):
    assert "pose" in seen, f"no slider on the slide; the widget cell shows: {seen.get('widget_output', '')[:200]!r}"
    before, after = seen["pose"]
    assert after != before, "the printed pose did not change when the slider on the slide moved"
