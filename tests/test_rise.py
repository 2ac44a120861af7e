"""Live slides in a real browser, offline: a chapter opened in RISE mode (jupyterlab-rise, reveal.js bundled) from
JupyterLab on loopback, headless Chromium driven by Playwright, every request off this machine refused.

The first slide renders (with its typeset mathematics on a later slide), the next-slide key moves on, and a widget
on a slide responds to its slider. Skipped, with the reason, where Chromium (Debian's ``chromium``), Playwright or
jupyterlab-rise is missing; ``.ci/run`` installs all three.
"""

import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path
from urllib.parse import urlparse

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium")
sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")
pytest.importorskip("jupyterlab_rise", reason="jupyterlab-rise is not installed (it is in environment.txt)")
if CHROMIUM is None:
    pytest.skip("Chromium is not installed (apt-get install chromium)", allow_module_level=True)

FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]
CHAPTER = "00_introduction.ipynb"


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def rise(tmp_path):
    """JupyterLab serving a copy of chapter 00 (the repository's file is not touched), on loopback only; the URL
    of the chapter in RISE mode (jupyterlab-rise serves it under /rise/<path>)."""
    shutil.copy(ROOT / "notebooks" / CHAPTER, tmp_path)
    port, token = free_port(), "robmod-rise-test"
    server = subprocess.Popen([sys.executable, "-m", "jupyter", "lab", "--no-browser", "--allow-root", "--ip=127.0.0.1",
                               f"--port={port}", f"--ServerApp.token={token}", f"--ServerApp.root_dir={tmp_path}",
                               f"--LabApp.user_settings_dir={tmp_path / 'settings'}",
                               f"--LabApp.workspaces_dir={tmp_path / 'workspaces'}"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(120):
            try:
                socket.create_connection(("127.0.0.1", port), 1).close()
                break
            except OSError:
                time.sleep(0.5)
        yield f"http://127.0.0.1:{port}/rise/{CHAPTER}?token={token}"
    finally:
        server.terminate()
        server.wait(20)


def present(page):
    """The text of the slide on screen (the innermost present section: a subslide if there is one)."""
    return page.evaluate("""() => {
        const all = [...document.querySelectorAll('.reveal .slides section.present')];
        const inner = all.filter(s => !s.querySelector('section.present'));
        return inner.length ? inner[inner.length - 1].innerText : '';
    }""")


def test_a_chapter_runs_as_live_slides_offline(rise, tmp_path):
    off_machine = []

    def only_loopback(route):
        host = urlparse(route.request.url).hostname or ""
        if route.request.url.startswith(("data:", "blob:")) or host in ("127.0.0.1", "localhost"):
            route.continue_()
        else:
            off_machine.append(route.request.url)
            route.abort()

    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page(viewport={"width": 1280, "height": 900})
        page.route("**/*", only_loopback)
        page.goto(rise)
        page.wait_for_selector(".reveal .slides section.present", timeout=120_000)
        page.wait_for_function("() => document.querySelector('.reveal .slides section.present').innerText"
                               ".includes('00 · Introduction')", timeout=60_000)
        first = present(page)
        page.screenshot(path=str(tmp_path / "rise_first_slide.png"))

        # The next-slide key: the title slide gives way to the next one (the chapter's contents).
        page.keyboard.press("Space")
        page.wait_for_function("() => !document.querySelector('.reveal .slides section.present').innerText"
                               ".includes('Welcome to robmod') || document.querySelectorAll('.reveal section.present')"
                               ".length > 1", timeout=30_000)
        time.sleep(1)
        second = present(page)

        # Run the chapter slide by slide (Shift+Enter runs the cell and moves on, once a cell has the focus) until
        # the arm's sliders show up.
        page.locator(".reveal section.present:not(:has(section)) .jp-Cell").first.click()
        active = page.locator(".reveal .jp-Cell.jp-mod-active")
        for _ in range(80):
            source = active.first.inner_text()
            page.keyboard.press("Shift+Enter")
            time.sleep(0.5)
            if "widgets.arm_sliders" in source:   # ran the widget cell; the next cell is on the same slide
                break
        sliders = page.locator(".reveal .widget-slider .noUi-handle")
        sliders.first.wait_for(state="visible", timeout=180_000)
        numbers = page.locator(".reveal .widget-html", has_text="T_e(q)").first
        numbers.wait_for(timeout=120_000)
        math = page.locator(".reveal mjx-container").count()
        before = numbers.inner_text()
        sliders.first.focus()
        for _ in range(20):
            page.keyboard.press("ArrowRight")
        deadline = time.time() + 60
        while time.time() < deadline and numbers.inner_text() == before:
            time.sleep(0.5)
        after = numbers.inner_text()
        page.screenshot(path=str(tmp_path / "rise_widget_slide.png"))
        browser.close()

    assert "00 · Introduction" in first and "Welcome to" in first, first[:200]
    assert second != first and "Contents" in second, second[:200]
    assert math > 0, "no typeset mathematics on the slides (MathJax did not run offline)"
    assert after != before, "the printed pose did not change when the slider on the slide moved"
    # Only the reveal.js theme's web fonts are asked for off this machine; refused, the slides fall back to local fonts.
    assert not [url for url in off_machine if not url.startswith("https://fonts.googleapis.com/")], off_machine
