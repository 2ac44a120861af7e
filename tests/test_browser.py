"""Lecture mode in a real browser: JupyterLab on loopback, headless Chromium driven by Playwright, chapter 00 run,
a joint slider moved — the printed pose and the view (a canvas drawn in the browser) must change; and the browser
module of the views (lib/robmod/live_view.js) computes what the library computes.

Skipped, with the reason, where Chromium (Debian's ``chromium``) or Playwright is missing; ``.ci/run`` installs both.
"""

import shutil
import time
from pathlib import Path
from urllib.parse import urlparse

import numpy as np
import pytest
from fixtures.lab import run_all, serve

from robmod import differential, plot, robots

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
    off_machine = []

    def only_loopback(route):  # the views work offline: nothing is fetched from off this machine (no CDN)
        url = route.request.url
        if url.startswith(("data:", "blob:")) or (urlparse(url).hostname or "") in ("127.0.0.1", "localhost"):
            route.continue_()
        else:
            off_machine.append(url)
            route.abort()

    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page(viewport={"width": 1400, "height": 1000})
        page.route("**/*", only_loopback)
        page.goto(lab)
        page.wait_for_selector(".jp-Notebook", timeout=120_000)
        run_all(page)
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
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and (numbers.inner_text() == before_text
                                               or figure.evaluate(pixels) == before_png):
            time.sleep(0.5)
        tool.screenshot(path=str(tmp_path / "lecture_widget.png"))
        after_text, after_png = numbers.inner_text(), figure.evaluate(pixels)
        browser.close()
    assert after_text != before_text, "the printed pose did not change when the slider moved"
    assert after_png != before_png, "the figure was not redrawn when the slider moved"
    assert not off_machine, f"the page fetched from off the machine: {off_machine[:3]}"


@pytest.fixture(scope="module")
def live_view():
    """A blank page with robmod's browser module imported as ``window.view``."""
    source = (ROOT / "lib" / "robmod" / "live_view.js").read_text()
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        page = browser.new_page()
        page.evaluate("async (src) => { window.view = await import('data:text/javascript;base64,' + "
                      "btoa(unescape(encodeURIComponent(src)))); }", source)
        yield page
        browser.close()


@pytest.mark.parametrize("name", robots.names())
def test_the_views_kinematics_in_the_browser_are_the_arms(live_view, name):
    arm = robots.load(name)
    Q = arm.random_q(6, seed=4)
    out = live_view.evaluate("([body, Q]) => Q.map((q) => new Function('values', body)(q))",
                             [arm.compiled().script, Q.tolist()])
    for q, kin in zip(Q, out, strict=True):
        T = arm.fkine_all(q)
        frames = np.array(kin["T"]).reshape(-1, 3, 4)
        assert np.allclose(frames[:-1], T[:, :3], rtol=0, atol=1e-12)
        assert np.allclose(frames[-1], arm.fkine(q)[:3], rtol=0, atol=1e-12)
        assert np.allclose(kin["J"], arm.jacobian(q), rtol=0, atol=1e-12)
        d = [link.d + (0.0 if revolute else qi) for link, revolute, qi in zip(arm.links, arm.revolute, q, strict=True)]
        assert np.allclose(kin["d"], d, rtol=0, atol=1e-12)


@pytest.mark.parametrize("name, force", [("two_link_planar", False), ("two_link_planar", True),
                                         ("anthropomorphic", False), ("anthropomorphic", True)])
def test_the_views_ellipses_in_the_browser_are_plots(live_view, name, force):
    arm = robots.load(name)
    rows = "planar_position" if arm.planar else "position"
    for q in arm.random_q(5, seed=2):
        J = differential.task_jacobian(arm.jacobian(q), rows)
        U, lengths = plot.ellipse_axes(arm, J, 0.3, force)
        got = live_view.evaluate("([J, force, cap]) => view.ellipseAxes(J, 0.3, force, cap)",
                                 [J.tolist(), force, 10 * arm.reach()])
        A, B = U * lengths, np.array(got["U"]) * got["lengths"]  # the same ellipse: the same A Aᵀ, any axis order
        assert np.allclose(A @ A.T, B @ B.T, rtol=1e-9, atol=1e-12)


def test_the_views_ellipse_is_capped_at_a_singularity(live_view):
    arm = robots.load("two_link_planar")
    J = differential.task_jacobian(arm.jacobian([0.3, 0.0]), "planar_position")  # stretched out: σ_2 = 0
    got = live_view.evaluate("(J) => view.ellipseAxes(J, 0.3, true, 20)", J.tolist())
    assert max(got["lengths"]) == 20 and all(np.isfinite(got["lengths"]))


def test_the_views_linear_solve_is_numpys(live_view):
    rng = np.random.default_rng(5)
    for k in (1, 2, 3, 3, 3, 4):
        A, b = rng.normal(size=(k, k)), rng.normal(size=k)
        x = live_view.evaluate("([A, b]) => view.solveLinear(A, b)", [A.tolist(), b.tolist()])
        assert np.allclose(x, np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)
    assert live_view.evaluate("() => view.solveLinear([[1, 2], [2, 4]], [1, 1])") is None  # singular: refused


@pytest.mark.parametrize("name, solver, targets", [
    ("anthropomorphic", "anthropomorphic", [[0.45, 0.3, 0.35], [-0.2, 0.5, 0.1], [0.3, -0.4, -0.6]]),
    ("two_link_planar", "two_link_planar", [[1.0, 1.0], [-0.5, 1.2], [1.5, -0.3]])])
def test_the_views_newton_follows_each_posture_to_the_closed_forms(live_view, name, solver, targets):
    from robmod import ik

    arm = robots.load(name)
    script, tol = arm.compiled().script, 1e-9 * arm.reach()
    for p in targets:  # from each posture at a target 5 cm away, Newton ends on the same posture at p
        start = getattr(ik, solver)(arm, np.add(p, 0.05 / np.sqrt(len(p))))
        for q0, q in zip(start.q, getattr(ik, solver)(arm, p).q, strict=True):
            got = live_view.evaluate("([body, q, p, tol]) => view.newton(new Function('values', body), q, p, tol)",
                                     [script, q0.tolist(), list(p), tol])
            assert got is not None and np.allclose(arm.fkine(got)[: len(p), 3], p, rtol=0, atol=tol)
            assert ik.equivalent(arm, got, q, tol=1e-6).all(), f"{name}: Newton left the posture {np.round(q0, 3)}"
    far = live_view.evaluate("([body, q, p, tol]) => view.newton(new Function('values', body), q, p, tol)",
                             [script, [0.3] * arm.n, [3.0 * arm.reach()] + [0.0] * (len(targets[0]) - 1), tol])
    assert far is None  # out of reach: Newton does not converge, and says so


@pytest.mark.parametrize("representation, to_rot", [("ZYZ Euler", "euler_zyz_to_rot"), ("RPY", "rpy_to_rot")])
def test_the_rotation_views_matrix_in_the_browser_is_orientations(live_view, representation, to_rot):
    from robmod import orientation, widgets

    script = widgets.rotation_explorer().children[1].scene["kinematics"]
    for angles in np.random.default_rng(3).uniform(-np.pi, np.pi, size=(6, 3)):
        got = live_view.evaluate("([body, values]) => new Function('values', body)(values).R",
                                 [script, [representation, *angles.tolist()]])
        R = getattr(orientation, to_rot)(angles)
        assert np.allclose(np.reshape(got, (3, 3)), R, rtol=0, atol=1e-14)
