"""The command line's progress line (cli/progress_line.py): one line per method run with the time spent and an
estimate of the time left, on a terminal only, and none with -q.

Unit level, with an injected stream and clock: the planner's announcements (core/progress.py) drive the
line, a per-step method's steps give "step k/n" and a time left from the time per step, a method's later
cost cases are estimated from its earlier ones, a nested run (a method handing over to another) is part of
the outer one, the lines are throttled. End to end, the command line in a pseudo-terminal prints the lines
on stderr, and prints none with -q or when stderr is not a terminal.
"""

from __future__ import annotations

import io
import os
import pty
import subprocess
import sys

import pytest

from base_reaction_planner.cli.progress_line import ProgressLine
from base_reaction_planner.core import planner, progress
from base_reaction_planner.core.methods.stepwise import scheme
from helpers.paths import ROOT
from helpers.planning_fixtures import report_problem


class Clock:
    def __init__(self):
        self.now = 0.0

    def __call__(self):
        return self.now


def _lines(stream: io.StringIO) -> list[str]:
    """What a terminal shows: each carriage return starts the line over, each newline keeps it."""
    out = []
    for line in stream.getvalue().split("\n"):
        out.append(line.split("\r")[-1].rstrip())
    return out


def test_steps_give_the_time_left_and_a_method_s_other_cases_are_estimated_from_the_first():
    stream, clock = io.StringIO(), Clock()
    line = ProgressLine(stream, runs=3, prefix="p: ", clock=clock, interval=0.0)
    line.started("local", "force")
    for done in range(0, 11):
        clock.now = 2.0 * done
        line.advanced(done, 10)
        if done == 4:
            assert _lines(stream)[-1] == "p: [1/3] local force: step 4/10, 8.0 s, about 12.0 s left"
    line.finished(True)
    line.started("local", "moment")
    assert _lines(stream)[-2:] == ["p: [1/3] local force: 20.0 s", "p: [2/3] local moment: about 20.0 s (as its other cases)"]
    clock.now = 95.0
    line.finished(False)
    assert _lines(stream)[-2] == "p: [2/3] local moment: 1 min 15 s, failed"


def test_updates_are_throttled():
    stream, clock = io.StringIO(), Clock()
    line = ProgressLine(stream, runs=1, clock=clock, interval=0.5)
    line.started("report", "force")
    for done in range(100):
        clock.now = 0.01 * done
        line.advanced(done, 100)
    assert stream.getvalue().count("\r") <= 4  # the start, one redraw per 0.5 s


def test_the_planner_announces_every_run_once_and_the_steps_of_local():
    events = []

    class Recorder:
        def started(self, method, cost):
            events.append(("started", method, cost))

        def advanced(self, done, total):
            events.append(("advanced", done, total))

        def finished(self, ok):
            events.append(("finished", ok))

    problem = report_problem(time_step=0.25)
    count = scheme.step_boundaries(problem, True)[0].size - 1
    with progress.listening(Recorder()):
        planner.plan(problem, "local", "force")
        planner.plan(report_problem(), "fixed", "moment")
    assert [e for e in events if e[0] != "advanced"] == [("started", "local", "force"), ("finished", True),
                                                         ("started", "fixed", "moment"), ("finished", True)]
    steps = [e for e in events if e[0] == "advanced"]
    assert steps == [("advanced", k, count) for k in range(count + 1)]
    planner.plan(report_problem(), "fixed", "force")  # nobody listens: nothing recorded
    assert len(events) == 4 + len(steps)


def _run_in_terminal(*args) -> tuple[int, str]:
    """The command line with stderr on a pseudo-terminal (stdout a pipe): (exit status, what the terminal got)."""
    primary, secondary = pty.openpty()
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    proc = subprocess.Popen([sys.executable, "-m", "base_reaction_planner.cli", *args], stdout=subprocess.PIPE,
                            stderr=secondary, env=env, cwd=ROOT)
    os.close(secondary)
    chunks = []
    while True:
        try:
            data = os.read(primary, 4096)
        except OSError:  # the child closed the terminal
            break
        if not data:
            break
        chunks.append(data)
    proc.communicate(timeout=300)
    os.close(primary)
    return proc.returncode, b"".join(chunks).decode()


@pytest.mark.parametrize("quiet", [False, True])
def test_the_command_line_shows_progress_on_a_terminal_only(quiet, tmp_path):
    # local at 1 ms steps: 1,500 steps, long enough for the line to be redrawn (every 0.2 s)
    args = ["--method", "fixed,local", "--cost", "force", "--time-step", "0.001", "--no-plots", "--out", str(tmp_path)]
    code, terminal = _run_in_terminal(*args, *(["-q"] if quiet else []))
    assert code == 0, terminal
    if quiet:
        assert "[1/2]" not in terminal and "step" not in terminal
        return
    assert "[1/2] fixed force" in terminal and "[2/2] local force: step" in terminal, terminal
    assert "left" in terminal
    piped = subprocess.run([sys.executable, "-m", "base_reaction_planner.cli", *args], capture_output=True,
                           text=True, cwd=ROOT, env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=300)
    assert piped.returncode == 0 and "[1/2]" not in piped.stderr, piped.stderr
