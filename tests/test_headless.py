"""Every chapter executes headlessly, through nbclient as ``jupyter nbconvert --to notebook --execute`` does, without a
stall: no cell waits far longer than it runs.

The stall this guards against (issue 11): nbclient mimics an ``ipywidgets.Output`` for the outputs captured into it
while a cell runs, and answers the kernel on the shell socket from its IOPub task; that write can hide the cell's
``execute_reply`` from the task waiting for it, until the cell's timeout (then the run goes on as if nothing happened)
or forever. robmod's widgets therefore never capture (see ``robmod.widgets``). A run that completes proves nothing;
this test measures, for every cell, the time the kernel took (``execute_input`` to ``execute_reply``, the kernel's
clock) and the time the client waited for the reply (on the monotonic clock: the wall clock of a CI machine may be
stepped while a cell runs, which once made a 0.6 s cell look like 42 s), and fails when the client waited ``STALL``
seconds longer.
The race is rare (a few cells in a hundred), so the test also fails, deterministically, on its cause: a cell during
which nbclient's Output mimic wrote to the shell socket.

Chapter 00 (two live views) runs ``RUNS_00`` times, the second half while another process keeps a core busy; every
other chapter runs once. The notebooks are executed from a temporary copy of ``notebooks/``. A cell that raises is
nbval's business (it compares the outputs); here errors are allowed so that every cell is timed.
"""

import datetime
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient, output_widget

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
RUNS_00 = 10
CELL_TIMEOUT = 120  # s, nbclient's per-cell timeout; a stall lasts exactly this long, then the run goes on
STALL = 10.0  # s a cell may wait beyond its time in the kernel: far above scheduling noise and IOPub latency
SLOW_CELL, FAST_MEDIAN = 30.0, 5.0  # a cell over 30 s whose median over the runs is under 5 s is a stall too
SLOW_RUN = 4.0  # and so is a run taking 4 times the median run of the chapter


def _epoch(stamp):
    return datetime.datetime.fromisoformat(str(stamp).replace("Z", "+00:00")).timestamp()


def execute(path, workdir):
    """Execute the notebook at ``path`` (cwd ``workdir``) as nbconvert does; return the run's wall time and, per code
    cell, (index, first line of its source, seconds the client waited, seconds the kernel ran, shell writes by the
    Output mimic)."""
    nb = nbformat.read(path, as_version=4)
    sent, cells, writes = {}, [], [0]

    def on_execute(cell, cell_index):
        sent[cell_index], writes[0] = time.monotonic(), 0

    def on_executed(cell, cell_index, execute_reply):
        received = time.monotonic()
        started = cell.metadata.get("execution", {}).get("iopub.execute_input")
        ran = _epoch(execute_reply["header"]["date"]) - _epoch(started) if started else 0.0
        first = next((line for line in cell.source.splitlines() if not line.startswith("#")), cell.source[:60])
        cells.append((cell_index, first.strip(), received - sent[cell_index], max(ran, 0.0), writes[0]))

    mimic_send = getattr(output_widget.OutputWidget, "send", None)

    def counted_send(self, *args, **kwargs):
        writes[0] += 1
        return mimic_send(self, *args, **kwargs)

    client = NotebookClient(nb, timeout=CELL_TIMEOUT, kernel_name="python3", allow_errors=True,
                            resources={"metadata": {"path": str(workdir)}},
                            on_cell_execute=on_execute, on_cell_executed=on_executed)
    if mimic_send is not None:
        output_widget.OutputWidget.send = counted_send
    try:
        t0 = time.perf_counter()
        client.execute()
        return time.perf_counter() - t0, cells
    finally:
        if mimic_send is not None:
            output_widget.OutputWidget.send = mimic_send


class BusyCore:
    """Another process spinning on one core for the duration of the block (it ends by itself within 10 minutes)."""

    def __enter__(self):
        code = "import time\nend = time.monotonic() + 600\nwhile time.monotonic() < end:\n    pass"
        self.proc = subprocess.Popen([sys.executable, "-c", code])
        return self

    def __exit__(self, *exc):
        self.proc.kill()
        self.proc.wait(10)


def stalls(chapter, runs):
    """Every stall in ``runs`` (a list of (busy, wall time, cells) per run), and every cause of one, as a sentence."""
    found, captured = [], {}
    for k, (busy, total, cells) in enumerate(runs):
        label = f"{chapter} run {k + 1}/{len(runs)}{' (a core busy)' if busy else ''}"
        for index, first, wall, ran, writes in cells:
            if wall - ran > STALL:
                found.append(f"{label}: cell {index} `{first}` waited {wall:.1f} s for its reply, the kernel ran it "
                             f"in {ran:.2f} s (run {total:.1f} s)")
            if writes:
                captured.setdefault((index, first), writes)
    for (index, first), writes in captured.items():
        found.append(f"{chapter}: cell {index} `{first}` captured output into an ipywidgets.Output while it ran "
                     f"(nbclient's Output mimic wrote {writes} times to the shell socket: the race that stalls a "
                     f"headless run). Set the Output's outputs instead, as robmod.widgets does; for "
                     f"ipywidgets.interactive_output use robmod.widgets.interactive_output")
    if len(runs) > 1:
        median_run = statistics.median(total for _, total, _ in runs)
        per_cell = {}
        for _, _, cells in runs:
            for index, first, wall, _, _ in cells:
                per_cell.setdefault((index, first), []).append(wall)
        for (index, first), walls in per_cell.items():
            if max(walls) > SLOW_CELL and statistics.median(walls) < FAST_MEDIAN:
                found.append(f"{chapter}: cell {index} `{first}` took {max(walls):.1f} s in one run, median "
                             f"{statistics.median(walls):.2f} s over {len(walls)} runs: {[round(x, 2) for x in walls]}")
        for k, (busy, total, _) in enumerate(runs):
            if total > SLOW_RUN * median_run:
                found.append(f"{chapter} run {k + 1}{' (a core busy)' if busy else ''} took {total:.1f} s, "
                             f"{total / median_run:.1f} times the median run ({median_run:.1f} s)")
    return found


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A copy of notebooks/ (the chapters and the files they read): nothing is written into the repository."""
    copy = tmp_path_factory.mktemp("headless") / "notebooks"
    shutil.copytree(ROOT / "notebooks", copy)
    return copy


@pytest.mark.parametrize("path", CHAPTERS, ids=[p.stem for p in CHAPTERS])
def test_a_chapter_executes_headlessly_without_a_stall(path, workdir):
    repeats = RUNS_00 if path.stem.startswith("00_") else 1
    runs = []
    for k in range(repeats):
        busy = repeats > 1 and k >= repeats // 2
        if busy:
            with BusyCore():
                total, cells = execute(workdir / path.name, workdir)
        else:
            total, cells = execute(workdir / path.name, workdir)
        runs.append((busy, total, cells))
        if stalls(path.stem, runs[-1:]):
            break  # a further stall would cost CELL_TIMEOUT seconds more: one is enough to fail
    found = stalls(path.stem, runs)
    summary = ", ".join(f"{total:.1f}" for _, total, _ in runs)
    assert not found, (f"{path.name} stalls under nbclient (per-cell timeout {CELL_TIMEOUT} s; "
                       f"run times {summary} s):\n  " + "\n  ".join(found))
