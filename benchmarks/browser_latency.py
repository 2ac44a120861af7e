"""Slider-to-frame latency of the lecture views, measured in a real browser. Prints a table; asserts nothing.

JupyterLab on loopback and headless Chromium (Debian's ``chromium``) through Playwright open a small generated
notebook with four live views: the three-link arm's joint sliders, the anthropomorphic arm in 3-D, the CLIK gain
sliders of chapter 05 (each move re-runs the 4000-step simulation), and the four postures of the anthropomorphic arm
for a moved target (chapter 03: solved by the kernel, followed by Newton's method in the browser); and, for
comparison, the three-link arm drawn by matplotlib in the kernel at every move (``widgets.interactive_output``), as a
live view was drawn before
robmod's views drew in the browser. For each view a slider's arrow key is
pressed ``--steps`` times (default 50; the left arrow, down from the first value, so that a CLIK gain stays where
the Euler step is stable); the time from each key press to the next frame drawn on the view's canvas (robmod's
views count their frames in the canvas's ``data-frames``; ``drawImage`` on a ``<canvas>``, or a new ``<img>`` or
``src``, for other drawings) is taken in the page's own clock, one step at a time. Then the mouse drags the slider
for two seconds and the frames drawn meanwhile give the frame rate while dragging (with the number of mouse moves
sent). Median and 90th percentile per view.

Run: python benchmarks/browser_latency.py [--steps 50]   (Playwright from requirements-browser.txt)
"""

import argparse
import json
import shutil
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from fixtures.lab import run_all, serve  # noqa: E402 — the browser tests' JupyterLab launcher, shared

TOKEN = "robmod-latency"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
         "--disable-component-update", "--disable-sync"]
SETUP = """\
import ipywidgets as W
import matplotlib.pyplot as plt
import numpy as np
from robmod import clik, ik, plot, robots, trajectory as traj, widgets
PI = np.pi
three, anthro = robots.load("three_link_planar"), robots.load("anthropomorphic")
ref = traj.Reference(x=lambda t: np.stack([0.25 * (1 - np.cos(PI * t)), 0.25 * (2 + np.sin(PI * t)),
                                           np.sin(PI * t / 24)], -1),
                     xdot=lambda t: np.stack([0.25 * PI * np.sin(PI * t), 0.25 * PI * np.cos(PI * t),
                                              PI / 24 * np.cos(PI * t / 24)], -1))
q_i = np.array([PI, -PI / 2, -PI / 2])


def run(K_P=500.0, K_O=100.0):
    return clik.simulate(three, ref, q_i, "inverse", "planar_pose", np.diag([K_P, K_P, K_O]))


def draw_three(q1):
    plot.arm(three, [q1, -PI / 2, -PI / 2])
    plt.show()


s3 = W.FloatSlider(value=PI / 2, min=-PI, max=PI, step=0.01, continuous_update=True, description="ϑ1")
"""
VIEWS = {  # name → the cell that shows it
    "three-link arm sliders (2-D)": "widgets.arm_sliders(three)",
    "anthropomorphic arm (3-D)": "widgets.arm_sliders(anthro)",
    "CLIK gain sliders (chapter 05)": "widgets.clik_gains(three, run, {'K_P': (500.0, 10.0, 5000.0), "
                                      "'K_O': (100.0, 10.0, 5000.0)})",
    "IK postures, moved target (chapter 03)": "widgets.target_sliders(anthro, ik.anthropomorphic, [0.45, 0.3, 0.35])",
    "for comparison: drawn in the kernel": "W.VBox([s3, widgets.interactive_output(draw_three, {'q1': s3})])",
}
# Every frame a view draws, in the page's clock, with the notebook cell it was drawn in (taken at once: an image
# that the next frame replaces leaves the page): robmod's views count their frames in the canvas's data-frames
# attribute; drawImage on a canvas and a new img or src catch other drawings (a canvas widget, an inline figure).
INSTRUMENT = """
window.__frames = [];
const frame = (el, t) => window.__frames.push([el.closest ? el.closest('.jp-Cell') : null, t]);
window.__key = 0;
document.addEventListener('keydown', () => { window.__key = performance.now(); }, true);
const drawImage = CanvasRenderingContext2D.prototype.drawImage;
CanvasRenderingContext2D.prototype.drawImage = function (...args) {
  if (this.canvas.isConnected) frame(this.canvas, performance.now());
  return drawImage.apply(this, args);
};
new MutationObserver((records) => {
  const now = performance.now();
  for (const r of records) {
    if (r.type === 'attributes') frame(r.target, now);
    for (const n of r.addedNodes || []) {
      if (n.tagName === 'IMG') frame(n, now);
      else if (n.querySelectorAll) for (const img of n.querySelectorAll('img')) frame(img, now);
    }
  }
}).observe(document, {attributes: true, attributeFilter: ['src', 'data-frames'], childList: true, subtree: true});
"""
NEXT_FRAME = """([cell, since]) => {
  const f = window.__frames.find(([c, t]) => t > since && c === cell);
  return f ? f[1] : null;
}"""


def notebook(path):
    cells = [SETUP, *VIEWS.values()]
    nb = {"cells": [{"cell_type": "code", "execution_count": None, "id": f"c{k}", "metadata": {}, "outputs": [],
                     "source": src} for k, src in enumerate(cells)],
          "metadata": {"kernelspec": {"display_name": "Python 3", "language": "python", "name": "python3"}},
          "nbformat": 4, "nbformat_minor": 5}
    path.write_text(json.dumps(nb))


def lab_settings(root):
    """Notebook settings for the run: every cell rendered (no windowing), so the views' canvases exist off screen."""
    settings = root / "settings" / "@jupyterlab" / "notebook-extension"
    settings.mkdir(parents=True)
    (settings / "tracker.jupyterlab-settings").write_text('{"windowingMode": "none"}')


def step_latencies(page, cell, steps):
    """ms from each arrow-key press on the view's first slider to its next frame (None: no frame within 10 s)."""
    page.evaluate("() => new Promise((r) => setTimeout(r, 500))")
    cell.locator(".noUi-handle").first.focus()
    out = []
    for _ in range(steps):
        since = page.evaluate("() => performance.now()")
        page.keyboard.press("ArrowLeft")
        try:
            handle = page.wait_for_function(NEXT_FRAME, arg=[cell.element_handle(), since], timeout=10_000,
                                            polling="raf")
            out.append(handle.json_value() - page.evaluate("() => window.__key"))
        except Exception:  # noqa: BLE001 — a missed frame is reported, not raised
            out.append(None)
        page.wait_for_timeout(60)
    return out


DRAG = """([x0, y, width, seconds]) => new Promise((resolve) => {
  // One mouse move per animation frame, sent by the page itself, as Chromium delivers a real mouse's moves
  // (coalesced to the display's frames: 60 a second when the page keeps up, fewer when its main thread is busy),
  // so that the input rate does not depend on the test driver's round trips. The moves trace a triangle wave
  // about the handle, one period a second. noUiSlider (the sliders of ipywidgets) follows mousemove on the
  // document while a button is down.
  const target = document.documentElement, start = performance.now();
  let moves = 0;
  const move = (now) => {
    const t = (now - start) / 1000;
    if (t > seconds) { resolve([start, now, moves]); return; }
    moves += 1;
    const clientX = x0 + 0.25 * width * (Math.abs(2 * (t % 1) - 1) - 0.5);
    target.dispatchEvent(new MouseEvent('mousemove', {clientX, clientY: y, buttons: 1, bubbles: true}));
    requestAnimationFrame(move);
  };
  requestAnimationFrame(move);
})"""


def drag_rate(page, cell, seconds=2.0):
    """Frames per second drawn while the mouse drags the view's first slider back and forth for ``seconds``, and
    mouse moves per second sent (one per animation frame, as a real mouse's)."""
    box = cell.locator(".noUi-target").first.bounding_box()
    handle = cell.locator(".noUi-handle").first.bounding_box()
    y, x0 = box["y"] + box["height"] / 2, handle["x"] + handle["width"] / 2
    page.mouse.move(x0, y)
    page.mouse.down()
    start, end, moves = page.evaluate(DRAG, [x0, y, box["width"], seconds])
    page.mouse.up()
    frames = page.evaluate("([cell, a, b]) => window.__frames.filter(([c, t]) => t > a && t < b && c === cell)"
                           ".length", [cell.element_handle(), start, end])
    return 1000 * frames / (end - start), 1000 * moves / (end - start)


def percentile(values, p):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(p / 100 * (len(values) - 1))))]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=50)
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium")
    if chromium is None:
        sys.exit("Chromium is not installed (apt-get install chromium)")
    with tempfile.TemporaryDirectory() as tmp, sync_playwright() as p:
        root = Path(tmp)
        notebook(root / "latency.ipynb")
        lab_settings(root)
        with serve(root, TOKEN) as base:
            url = f"{base}/lab/tree/latency.ipynb?token={TOKEN}"
            browser = p.chromium.launch(executable_path=chromium, args=FLAGS)  # a fresh profile of its own
            page = browser.new_page(viewport={"width": 1400, "height": 1000})
            page.add_init_script(INSTRUMENT)
            page.goto(url)
            page.wait_for_selector(".jp-Notebook", timeout=120_000)
            run_all(page)
            cells = page.locator(".jp-CodeCell")
            print(f"{'view':38s} {'median':>8s} {'p90':>8s} {'missed':>7s} {'drag':>10s} {'moves':>8s}")
            for k, name in enumerate(VIEWS, start=1):
                cell = cells.nth(k)
                cell.locator(".noUi-handle").first.wait_for(timeout=300_000)
                cell.locator("canvas, .widget-output img").first.wait_for(timeout=120_000)
                cell.scroll_into_view_if_needed()
                ms = step_latencies(page, cell, args.steps)
                seen = [m for m in ms if m is not None]
                rate, moves = drag_rate(page, cell)
                print(f"{name:38s} {statistics.median(seen):6.0f} ms {percentile(seen, 90):5.0f} ms "
                      f"{len(ms) - len(seen):7d} {rate:6.1f} fps {moves:6.0f}/s", flush=True)
            browser.close()


if __name__ == "__main__":
    main()
