"""Writing result files atomically: a reader never sees a half-written file.

A write goes to a temporary file beside the destination, then ``os.replace``. Only a regular
file (or nothing) is replaced: a symlink to a regular file has its target written (the link
stays), and a device, FIFO, socket or folder at the path is refused with ``OutputPathError``.
Temporary files are named ``.{name}~{host}~{pid}~{random}``, so ``remove_dead_temporaries``
can tell the leftovers of a killed writer from the file another live process is writing.
"""

from __future__ import annotations

import os
import re
import socket
import stat
import tempfile
import time
from pathlib import Path

from drake_vs.errors import ConfigError

# A temporary file older than this (s) is a leftover whoever wrote it (a write takes ms).
LEFTOVER_AGE_S = 3600.0
# ``.{name}~{host}~{pid}~{random}``; the name is cut short so the whole stays a valid name.
_TEMPORARY = re.compile(r"^\.(?P<name>.*)~(?P<host>[A-Za-z0-9.-]+)~(?P<pid>[0-9]+)~[^~]+$")
# What ``tempfile.mkstemp`` made before: ``.{name}.{8 random}`` of a .json or .npz record.
_OLD_TEMPORARY = re.compile(r"^\.[^~]*\.(json|npz)\.[a-z0-9_]{8}$")


class OutputPathError(ConfigError):
    """A path that results cannot be written to (the message names it and says why)."""


def host_name() -> str:
    """This machine's name as temporary file names carry it (letters, digits, ``.``, ``-``)."""
    return re.sub(r"[^A-Za-z0-9.-]", "-", socket.gethostname()) or "host"


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"


def _destination(path: Path, create_parents: bool, follow_links: bool = True
                 ) -> tuple[Path, int | None]:
    """The file to replace (a symlink's target, with ``follow_links``) and its permission
    bits, if it is a regular file."""
    target = Path(os.path.realpath(path)) if follow_links else path
    try:
        mode = (os.stat(target) if follow_links else os.lstat(target)).st_mode
    except FileNotFoundError:
        mode = None
    except OSError as error:  # a symlink loop, a path through a file, no permission
        raise OutputPathError(f"cannot write results to {path}: {error.strerror}") from None
    if mode is not None and not stat.S_ISREG(mode):
        if follow_links or stat.S_ISDIR(mode):
            raise OutputPathError(f"cannot write results to {path}: it is {_kind(mode)}, "
                                  "not a regular file")
        mode = None  # a link or a special file: the rename replaces it, not what it names
    if not target.parent.is_dir():
        if not create_parents or target.parent.exists():
            problem = "is not a folder" if target.parent.exists() else "does not exist"
            raise OutputPathError(f"cannot write results to {path}: its folder "
                                  f"{target.parent} {problem}")
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise OutputPathError(f"cannot write results to {path}: cannot make its folder "
                                  f"{target.parent}: {error.strerror}") from None
    return target, None if mode is None else stat.S_IMODE(mode)


def check_writable_folder(folder: Path) -> None:
    """Raise OutputPathError unless a file can be made in ``folder`` (made if missing):
    checked by making and removing an empty temporary file, so a read-only folder is named
    before any work is done (a full disk can only show when a result is written).
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        descriptor, probe = tempfile.mkstemp(
            dir=folder, prefix=f".probe~{host_name()}~{os.getpid()}~")
    except OSError as error:
        raise OutputPathError(f"cannot write results to the folder {folder}: "
                              f"{error.strerror or error}") from None
    os.close(descriptor)
    Path(probe).unlink(missing_ok=True)


def check_output_path(path: Path) -> Path:
    """The file that writing ``path`` would replace, checked before any work is done.

    Raises:
        OutputPathError: as ``write_bytes_atomically`` with ``create_parents=False``.
    """
    return _destination(Path(path), create_parents=False)[0]


def write_bytes_atomically(path: Path, data: bytes, *, create_parents: bool = True,
                           follow_links: bool = True) -> Path:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename.

    Args:
        path: a regular file (replaced, keeping its permission bits), a symlink to one (its
            target is replaced), or nothing yet (made with mode 0o644).
        data: the whole content.
        create_parents: make missing folders above ``path`` (for folders the program
            chooses); False for a path a user gave, whose folder must exist.
        follow_links: False to replace ``path`` itself, whatever is there but a folder (a
            symlink, a FIFO): nothing is written where a link points (the run store's own
            files).

    Returns:
        The file written (``path``'s target when it is a symlink).

    Raises:
        OutputPathError: for a device, FIFO, socket or folder at ``path``, a missing
            folder (with ``create_parents=False``), or a write that fails (a read-only
            folder, a full disk), naming ``path``; no temporary file is left.
    """
    target, mode = _destination(Path(path), create_parents, follow_links)
    prefix = f".{target.name[:100]}~{host_name()}~{os.getpid()}~"
    temporary = None
    try:
        descriptor, temporary = tempfile.mkstemp(dir=target.parent, prefix=prefix)
        with os.fdopen(descriptor, "wb") as stream:
            stream.write(data)
        os.chmod(temporary, 0o644 if mode is None else mode)  # mkstemp makes it private
        os.replace(temporary, target)
    except BaseException as error:
        if temporary is not None:
            Path(temporary).unlink(missing_ok=True)
        if isinstance(error, OSError) and not isinstance(error, OutputPathError):
            raise OutputPathError(f"cannot write results to {path}: "
                                  f"{error.strerror or error}") from None
        raise
    return target


def write_text_atomically(path: Path, text: str, *, create_parents: bool = True) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically (see ``write_bytes_atomically``)."""
    return write_bytes_atomically(path, text.encode("utf-8"), create_parents=create_parents)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # exists, another user's
        return True
    return True


def is_dead_temporary(path: Path, *, now: float | None = None,
                      max_age_s: float = LEFTOVER_AGE_S) -> bool:
    """Whether ``path`` is certainly the leftover of a killed ``write_bytes_atomically``.

    It is when its writer was on this host and its process is gone, or when it is older than
    ``max_age_s`` (writers on other hosts, reused process ids, the earlier unmarked names).
    Any other file, dot-named or not, is never a leftover.
    """
    match = _TEMPORARY.match(path.name)
    if match is None and _OLD_TEMPORARY.match(path.name) is None:
        return False
    try:
        age = (time.time() if now is None else now) - path.lstat().st_mtime
    except OSError:
        return False
    if age > max_age_s:
        return True
    return (match is not None and match["host"] == host_name()
            and int(match["pid"]) != os.getpid() and not _alive(int(match["pid"])))


def remove_dead_temporaries(folder: Path, *, max_age_s: float = LEFTOVER_AGE_S) -> int:
    """Remove the leftovers of killed writes in ``folder`` (``is_dead_temporary``); how many."""
    now = time.time()
    removed = 0
    for path in Path(folder).glob(".*"):
        if path.is_file() and is_dead_temporary(path, now=now, max_age_s=max_age_s):
            path.unlink(missing_ok=True)
            removed += 1
    return removed
