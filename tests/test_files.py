"""Atomic result writes: only a regular file (or a symlink's target) is replaced, anything
else is refused in one line, permissions are kept and no temporary file outlives a write."""

import os
import socket
import stat
import subprocess
import time
from pathlib import Path

import pytest

from drake_vs import files
from drake_vs.errors import ConfigError
from drake_vs.files import (
    LEFTOVER_AGE_S,
    OutputPathError,
    host_name,
    is_dead_temporary,
    remove_dead_temporaries,
    write_bytes_atomically,
    write_text_atomically,
)


def names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_a_new_file_is_written_whole_and_alone(tmp_path):
    path = tmp_path / "out.html"
    assert write_text_atomically(path, "<p>é</p>") == path
    assert path.read_text(encoding="utf-8") == "<p>é</p>"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
    assert names(tmp_path) == ["out.html"]


@pytest.mark.parametrize("mode", [0o600, 0o640, 0o664])
def test_replacing_a_file_keeps_its_permission_bits(tmp_path, mode):
    path = tmp_path / "runs.csv"
    path.write_text("old")
    path.chmod(mode)
    write_text_atomically(path, "new")
    assert path.read_text() == "new"
    assert stat.S_IMODE(path.stat().st_mode) == mode


@pytest.mark.parametrize("exists", [True, False])
def test_a_symlink_stays_a_link_and_its_target_is_written(tmp_path, exists):
    (tmp_path / "real").mkdir()
    (tmp_path / "links").mkdir()
    target = tmp_path / "real" / "report.md"
    if exists:
        target.write_text("old")
        target.chmod(0o600)
    link = tmp_path / "links" / "report.md"
    link.symlink_to(os.path.relpath(target, link.parent))
    assert write_text_atomically(link, "new") == target
    assert link.is_symlink() and link.resolve() == target
    assert target.read_text() == "new" and link.read_text() == "new"
    assert stat.S_IMODE(target.stat().st_mode) == (0o600 if exists else 0o644)
    assert names(tmp_path / "real") == ["report.md"]  # the temporary file was beside it
    assert names(tmp_path / "links") == ["report.md"]


def fifo(path: Path) -> Path:
    os.mkfifo(path)
    return path


def unix_socket(path: Path) -> Path:
    server = socket.socket(socket.AF_UNIX)
    server.bind(str(path))
    server.close()  # the socket file stays
    return path


def folder(path: Path) -> Path:
    path.mkdir()
    return path


@pytest.mark.parametrize("make, kind", [(fifo, "a FIFO"), (unix_socket, "a socket"),
                                        (folder, "a folder")])
def test_a_fifo_socket_or_folder_is_refused_and_left_as_it_was(tmp_path, make, kind):
    path = make(tmp_path / "out.html")
    before = path.lstat()
    for target in (path, tmp_path / "link"):
        if target != path:
            target.symlink_to(path)
        with pytest.raises(OutputPathError) as error:
            write_bytes_atomically(target, b"data")
        assert str(error.value) == (f"cannot write results to {target}: it is {kind}, "
                                    "not a regular file")
    assert stat.S_IFMT(path.lstat().st_mode) == stat.S_IFMT(before.st_mode)
    assert path.lstat().st_ino == before.st_ino
    assert names(tmp_path) == ["link", "out.html"]


def test_a_device_is_refused_and_stays_a_device():
    # Refused before anything is written, so this holds for root and others alike.
    with pytest.raises(OutputPathError, match="/dev/null: it is a device, not a regular"):
        write_text_atomically(Path("/dev/null"), "x")
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_a_missing_folder_is_made_only_when_asked(tmp_path):
    path = tmp_path / "new" / "deeper" / "out.svg"
    with pytest.raises(OutputPathError, match=r"its folder .*deeper does not exist"):
        write_text_atomically(path, "x", create_parents=False)
    assert names(tmp_path) == []
    write_text_atomically(path, "x")  # the program's own folders
    assert path.read_text() == "x"


def test_a_path_through_a_file_is_refused(tmp_path):
    (tmp_path / "file").write_text("keep")
    for create_parents in (True, False):
        with pytest.raises(OutputPathError, match=r"cannot write results to .*file/out"):
            write_text_atomically(tmp_path / "file" / "out", "x",
                                  create_parents=create_parents)
    assert (tmp_path / "file").read_text() == "keep"


def test_the_error_is_a_config_error():
    assert issubclass(OutputPathError, ConfigError)


@pytest.mark.parametrize(("failure", "raised"), [
    (OSError(28, "No space left on device"), OutputPathError),  # naming the file, no temporary
    (KeyboardInterrupt(), KeyboardInterrupt)])
def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, failure,
                                                             raised):
    path = tmp_path / "runs.csv"
    path.write_text("old")
    seen = []

    def replace(source, destination):
        seen.append(Path(source).name)
        raise failure

    monkeypatch.setattr(files.os, "replace", replace)
    with pytest.raises(raised) as error:
        write_text_atomically(path, "new")
    if raised is OutputPathError:
        assert str(error.value) == f"cannot write results to {path}: No space left on device"
    assert path.read_text() == "old"
    assert names(tmp_path) == ["runs.csv"]
    # The temporary file was named for its writer, so a cleaner sees it is live.
    assert seen[0].startswith(f".runs.csv~{host_name()}~{os.getpid()}~")


def test_a_temporary_file_is_a_leftover_only_when_its_writer_is_certainly_gone(tmp_path):
    dead = subprocess.Popen(["true"])
    dead.wait()
    live = subprocess.Popen(["sleep", "30"])
    try:
        young = {
            f".a.json~{host_name()}~{dead.pid}~x1": True,  # this host, process gone
            f".a.json~{host_name()}~{live.pid}~x2": False,  # another live process
            f".a.json~{host_name()}~{os.getpid()}~x3": False,  # this process
            f".a.json~elsewhere.example~{dead.pid}~x4": False,  # can't tell: wait
            ".a.json.abcd1234": False,  # the earlier unmarked name: can't tell
            ".bashrc": False, "a.json": False,
        }
        for name in young:
            (tmp_path / name).write_text("{")
        assert {name: is_dead_temporary(tmp_path / name) for name in young} == young
        later = time.time() + 2 * LEFTOVER_AGE_S
        old = {name: is_dead_temporary(tmp_path / name, now=later) for name in young}
        assert old == {name: name.startswith(".a.json") for name in young}
        assert remove_dead_temporaries(tmp_path) == 1
        assert f".a.json~{host_name()}~{live.pid}~x2" in names(tmp_path)
    finally:
        live.kill()
        live.wait()
