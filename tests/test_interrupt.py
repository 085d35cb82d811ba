"""Ctrl-C ends a study with one line and exit status 130, leaving no process and no
half-written file behind; a study killed outright leaves no worker process behind either.

Each command runs in its own session, so every process it starts (pool workers, the
resource tracker, Dask nannies' workers) is found by its session id, whoever its parent is.
"""

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
import weakref
from collections.abc import Callable, Iterator
from pathlib import Path

import psutil
import pytest

from drake_vs import cli
from drake_vs.interrupts import no_ctrl_c_lost

ROOT = Path(__file__).resolve().parents[1]
AMOUNTS = ", ".join(str(amount) for amount in range(1, 61))
# A process pool of 2 (the benchmark) and a LocalCluster of 2 (a domain study), each with
# far more runs than run before the signal.
COMMANDS = {
    "pool": ["reproduce", "--set", "{methods: [pbvs, ibvs], paper_methods: [pbvs], "
             f"tasks: [{{task: general-motion, amounts: [{AMOUNTS}]}}], "
             "trajectory_amount: 10, arm: null, workers: 2}"],
    "dask": ["study", "--set", "{domain: {methods: [pbvs, ibvs], sampling: {poses: 100}}, "
             "dask: {workers: 2, batch_size: 2}}"],
}


def session(leader: int) -> list[psutil.Process]:
    """The live processes of ``leader``'s session (zombies are gone but for their entry)."""
    found = []
    for process in psutil.process_iter():
        try:
            if (process.pid != leader and os.getsid(process.pid) == leader
                    and process.status() != psutil.STATUS_ZOMBIE):
                found.append(process)
        except (OSError, psutil.Error):
            pass
    return found


@contextlib.contextmanager
def sigint_as_in_a_terminal() -> Iterator[None]:
    """Ctrl-C handled (not ignored) here while a command starts, so that it starts as from
    a terminal: a test suite started in the background (``nohup pytest &``) has Ctrl-C
    ignored, and a command it started would inherit that and never see the signal."""
    previous = signal.getsignal(signal.SIGINT)
    if previous is not signal.SIG_IGN:
        yield
        return
    signal.signal(signal.SIGINT, signal.default_int_handler)  # exec resets it to default
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def started(argv: list[str], until: Callable[[subprocess.Popen], bool],
            environment: dict[str, str] | None = None) -> subprocess.Popen:
    """``drake-vs argv…`` in a session of its own, once ``until(process)`` holds."""
    with sigint_as_in_a_terminal():
        process = subprocess.Popen([sys.executable, "-m", "drake_vs.cli", *argv], cwd=ROOT,
                                   env=environment, stdout=subprocess.PIPE,
                                   stderr=subprocess.PIPE, start_new_session=True)
    deadline = time.monotonic() + 600  # a guard: the wait ends at the event
    while time.monotonic() < deadline:
        if until(process):
            return process
        assert process.poll() is None, process.communicate()
        time.sleep(0.02)
    process.kill()
    raise AssertionError("the moment to interrupt did not come")


def stored(out: Path) -> bool:
    return bool(list(out.rglob("cache/*.json")))


def running(command: list[str], out: Path) -> subprocess.Popen:
    """The command, once two of its workers run and a run is stored."""
    return started([*command, "--out", str(out)],
                   lambda process: stored(out) and len(session(process.pid)) >= 2)


def left_behind(leader: int) -> list[psutil.Process]:
    """The processes of the session still alive after up to 120 s (a guard: the wait ends
    when the last one has gone)."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        if not (alive := session(leader)):
            return []
        time.sleep(0.1)
    for process in alive:  # not to leave them to the next test
        process.kill()
    return alive


def assert_whole_files(out: Path, *, temporaries: bool = False) -> None:
    """Every stored record whole, and no temporary file left (unless ``temporaries``: a
    killed writer may leave one, which the store removes)."""
    files = [path for path in out.rglob("*") if path.is_file()]
    assert files
    assert temporaries or not [path for path in files if path.name.startswith(".")]
    for path in out.rglob("*.json"):
        json.loads(path.read_text())


@pytest.mark.parametrize("where", COMMANDS)
def test_ctrl_c_ends_a_study_with_one_line(tmp_path, where):
    process = running(COMMANDS[where], tmp_path)
    os.killpg(process.pid, signal.SIGINT)  # as a terminal's Ctrl-C: every process in it
    _, stderr = process.communicate(timeout=600)
    assert process.returncode == 130, stderr.decode()
    assert stderr.decode().splitlines() == ["drake-vs: interrupted"]
    assert left_behind(process.pid) == []
    assert_whole_files(tmp_path)


@pytest.mark.parametrize("where", COMMANDS)
def test_no_worker_outlives_a_killed_study(tmp_path, where):
    process = running(COMMANDS[where], tmp_path)
    workers = session(process.pid)
    process.kill()
    process.communicate(timeout=600)
    assert workers and left_behind(process.pid) == []
    assert_whole_files(tmp_path, temporaries=True)


def failing_while_interrupted(error: Exception):
    """A command that is interrupted and then fails while ending (as a pool's clean-up may)."""
    def command(_args):
        try:
            raise KeyboardInterrupt
        finally:
            raise error
    return command


@pytest.mark.parametrize("error", [BrokenPipeError(), ValueError("clean-up failed"),
                                   OSError("no such file")])
def test_an_error_while_interrupted_still_ends_as_interrupted(monkeypatch, capsys, error):
    monkeypatch.setitem(cli.COMMANDS, "laws", failing_while_interrupted(error))
    assert cli.main(["laws"]) == 130
    assert capsys.readouterr().err.splitlines() == ["drake-vs: interrupted"]


def test_an_error_without_an_interrupt_is_not_called_one(monkeypatch, capsys):
    def command(_args):
        raise OSError("no such file")
    monkeypatch.setitem(cli.COMMANDS, "laws", command)
    assert cli.main(["laws"]) == 2
    assert capsys.readouterr().err.splitlines() == ["drake-vs: error: no such file"]


class Collected:
    """An object whose weakref callback receives a Ctrl-C (as one may, while the garbage
    collector runs it: a figure's artists, say)."""


def test_a_ctrl_c_that_lands_in_a_weakref_callback_still_stops(capsys):
    def callback(_reference) -> None:
        signal.raise_signal(signal.SIGINT)  # its KeyboardInterrupt can only be ignored here

    thing = Collected()
    reference = weakref.ref(thing, callback)
    # Python's own handler (a test before may have left Ctrl-C ignored, as a command that
    # was interrupted leaves it).
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with pytest.raises(KeyboardInterrupt), no_ctrl_c_lost():
            del thing
            deadline = time.monotonic() + 60  # a guard: the Ctrl-C sent again ends the wait
            while time.monotonic() < deadline:
                time.sleep(0.01)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert reference() is None
    assert "Exception ignored" not in capsys.readouterr().err


def interrupted_run(tmp_path, *settings: str, delay_s: float) -> subprocess.CompletedProcess:
    """``drake-vs run`` of a law that takes ``delay_s`` per twist, given Ctrl-C once its
    first twist is computed."""
    started = tmp_path / "started"
    environment = dict(os.environ, DRAKE_VS_TEST_STARTED=str(started),
                       DRAKE_VS_TEST_DELAY_S=str(delay_s),
                       PYTHONPATH=os.pathsep.join([str(ROOT / "tests"),
                                                   os.environ.get("PYTHONPATH", "")]))
    with sigint_as_in_a_terminal():
        process = subprocess.Popen(
            [sys.executable, "-m", "drake_vs.cli", "run", "--method", "support.bad_laws:Slow",
             "--task", "optical-axis-rotation", "--amount", "90", *settings], cwd=ROOT,
            env=environment, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 600  # a guard: the wait ends when the run is under way
    while not started.exists():
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "the run did not start"
        time.sleep(0.05)
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=600)
    return subprocess.CompletedProcess(process.args, process.returncode, stdout, stderr)


@pytest.mark.parametrize(("settings", "delay_s"), [
    ((), 0.02), (("--set", "{sensor: {rendered: true}}"), 0.0)], ids=["projected", "rendered"])
def test_ctrl_c_ends_a_run_with_one_line(tmp_path, settings, delay_s):
    # A rendered run simulates in the rendering thread (most of its time in VTK's
    # renders): the main thread stops it before the program ends, for an end while VTK
    # renders there would abort (status 134).
    ended = interrupted_run(tmp_path, *settings, delay_s=delay_s)
    assert ended.returncode == 130, ended.stderr
    assert ended.stderr.splitlines() == ["drake-vs: interrupted"]
    assert ended.stdout == ""


def interrupted(process: subprocess.Popen) -> tuple[str, str]:
    """Ctrl-C to ``process``'s session; (stdout, stderr) once it has ended with one line and
    status 130, leaving no process behind."""
    os.killpg(process.pid, signal.SIGINT)
    stdout, stderr = process.communicate(timeout=600)
    assert process.returncode == 130, stderr.decode()
    assert stderr.decode().splitlines() == ["drake-vs: interrupted"]
    assert left_behind(process.pid) == []
    return stdout.decode(), stderr.decode()


def loaded(process: subprocess.Popen, library: str) -> bool:
    """Whether ``process`` has mapped a shared library whose name starts with ``library``."""
    try:
        maps = Path(f"/proc/{process.pid}/maps").read_text()
    except OSError:
        return False
    return f"/{library}" in maps


def starting_workers(process: subprocess.Popen) -> bool:
    """Whether a worker process (multiprocessing's spawn) has started in the session."""
    return any("spawn_main" in " ".join(worker.cmdline()) for worker in session(process.pid))


SMALL_DASK = [COMMANDS["dask"][0], COMMANDS["dask"][1],
              COMMANDS["dask"][2].replace("poses: 100", "poses: 10")]
# A Dask study's moments, each an event: pydrake loading (before any process of the
# cluster), the cluster's worker processes starting (no run stored yet), the cluster
# closing (every run stored, no table yet), the report's figures being drawn (the table
# is written).
STUDY_MOMENTS = {
    "importing": (COMMANDS["dask"], lambda process, out: loaded(process, "libdrake.so")),
    "cluster-start": (COMMANDS["dask"], lambda process, out: starting_workers(process)),
    "cluster-close": (SMALL_DASK, lambda process, out: len(list(
        out.rglob("cache/*.json"))) == 20),
    "report": (SMALL_DASK, lambda process, out: (out / "domain" / "runs.csv").exists()),
}


@pytest.mark.parametrize("moment", STUDY_MOMENTS)
def test_ctrl_c_ends_a_dask_study_at_each_moment(tmp_path, moment):
    command, event = STUDY_MOMENTS[moment]
    process = started([*command, "--out", str(tmp_path)], lambda p: event(p, tmp_path))
    if moment in ("importing", "cluster-start"):  # the moment was not missed
        assert not stored(tmp_path)
        assert moment != "importing" or not session(process.pid)
    interrupted(process)
    assert not [path for path in tmp_path.rglob(".*") if path.is_file()]
    for path in tmp_path.rglob("*.json"):
        json.loads(path.read_text())
    table, report = tmp_path / "domain" / "runs.csv", tmp_path / "domain" / "REPORT.md"
    assert not report.exists()  # each moment comes before the report's end
    assert moment != "cluster-close" or not table.exists()


RENDERED = ["run", "--method", "pbvs", "--task", "general-motion", "--amount", "30",
            "--set", "{sensor: {rendered: true}}"]


def test_ctrl_c_ends_a_rendered_run_as_its_renderer_starts():
    # EGL is loaded as the renderer makes its context, before the run's first step.
    process = started(RENDERED, lambda p: loaded(p, "libEGL"))
    stdout, _ = interrupted(process)
    assert stdout == ""


ENDING = {
    "run": ["run", "--method", "support.waits_at_the_end:WaitsAtTheEnd", "--task",
            "optical-axis-rotation", "--amount", "90"],
    "dask": ["study", "--set", "{domain: {methods: [support.waits_at_the_end:WaitsAtTheEnd], "
             "sampling: {poses: 4}}, dask: {workers: 1, batch_size: 2}}"],
}


@pytest.mark.parametrize("where", ENDING)
def test_ctrl_c_as_a_command_ends_still_ends_it_as_interrupted(tmp_path, where):
    # The command has done its work and main has returned: the process is ending.
    ending, sent = tmp_path / "ending", tmp_path / "sent"
    environment = dict(os.environ, DRAKE_VS_TEST_ENDING=str(ending),
                       DRAKE_VS_TEST_SENT=str(sent),
                       PYTHONPATH=os.pathsep.join([str(ROOT / "tests"),
                                                   os.environ.get("PYTHONPATH", "")]))
    out = tmp_path / "out"
    argv = ENDING[where] + (["--out", str(out)] if where == "dask" else [])
    process = started(argv, lambda p: ending.exists(), environment)
    os.killpg(process.pid, signal.SIGINT)
    sent.touch()
    stdout, stderr = process.communicate(timeout=600)
    assert process.returncode == 130, stderr.decode()
    assert stderr.decode().splitlines() == ["drake-vs: interrupted"]
    assert left_behind(process.pid) == []
    done = "termination " if where == "run" else str(out / "domain" / "REPORT.md")
    assert done in stdout.decode()  # its work was done
