"""The run store: one folder of finished runs, keyed by what they ran and the code that ran them.

Every study, on the process pool or on Dask, keeps its runs here the same way. A run's key
hashes its ``RunSpec`` (set-up text and per-run fields), the bytes of every file the run
reads (``RunSpec.files_read``: an arm model) and ``code_fingerprint()``, a hash of every file
of the package that shapes a run, so a run is reused only by the same code and data;
``presentation/``, ``cli/`` and ``api.py`` are left out, and restyling a figure keeps every
cached run. A run is ``<key>.json`` (its record) and, when its trajectories are kept,
``<key>.npz``; both are written atomically (drake_vs.files), the trajectories first, so a
record means a complete run and a killed study resumes where it stopped.

A record checks itself: it holds its key, the SHA-256 of the trajectories' bytes and a
SHA-256 of its own content. A record or trajectory file that fails its check (cut short,
garbage, another run's, or of the earlier format without checksums) counts as not stored:
it is moved to ``quarantine/`` with a warning, and the run is redone.
"""

import errno
import functools
import hashlib
import io
import json
import os
import stat
import time
import warnings
from pathlib import Path

import numpy as np

from drake_vs.files import OutputPathError, remove_dead_temporaries, write_bytes_atomically
from drake_vs.studies.cache_tag import tag_folder
from drake_vs.studies.specs import RunSpec

# What only presents results or takes commands: editing it does not invalidate cached runs.
NOT_SIMULATING = frozenset({"presentation", "cli", "api.py"})
PACKAGE_ROOT = Path(__file__).resolve().parents[1]
# The record's format; a record without it (or with another) is redone.
RECORD_FORMAT = "drake_vs.run-record/2"
QUARANTINE = "quarantine"
# A file modified this recently (ns) is hashed afresh each time (as git's "racy clean").
SETTLED_NS = 2_000_000_000
# The most bytes a stored file is read to: a record (its summary), its trajectories. A larger
# file is not the store's and is set aside unread.
MAX_RECORD_BYTES = 16 * 2**20
MAX_TRAJECTORY_BYTES = 512 * 2**20


class StoreRecordError(OSError):
    """A stored run that is missing or fails its check when read (the message says which)."""


class StoreWarning(UserWarning):
    """A stored file set aside because it failed its check."""


def code_fingerprint(root: Path | None = None) -> str:
    """A hash of the code that simulates: a cached run is reused only by the same code.

    Args:
        root: the package folder to fingerprint (default: this installed ``drake_vs``).

    Returns:
        The SHA-256 (hex) of every file below ``root`` (source, models, any data), with its
        relative path, except NOT_SIMULATING, ``__pycache__`` folders and ``.pyc`` files.
    """
    root = Path(root) if root is not None else PACKAGE_ROOT
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        relative = path.relative_to(root)
        if (not path.is_file() or relative.parts[0] in NOT_SIMULATING
                or "__pycache__" in relative.parts or path.suffix == ".pyc"):
            continue
        digest.update(relative.as_posix().encode() + b"\0")
        digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


@functools.lru_cache(maxsize=1024)
def _digest_of(path: str, *identity: int) -> str:
    """The SHA-256 of a file's bytes, once per path and (device, inode, size, times)."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as error:
        return f"unreadable ({error.strerror})"


def file_digest(path: str) -> str:
    """The SHA-256 (hex) of the file at ``path``, or why it cannot be read (its run's
    validation reports a missing or unreadable file; the key need only differ)."""
    try:
        info = os.stat(path)
    except OSError as error:
        return f"unreadable ({error.strerror})"
    identity = (os.path.abspath(path), info.st_dev, info.st_ino, info.st_size,
                info.st_mtime_ns, info.st_ctime_ns)
    if time.time_ns() - info.st_mtime_ns < SETTLED_NS:  # an edit in the same clock tick
        return _digest_of.__wrapped__(*identity)  # would keep these: read it every time
    return _digest_of(*identity)


def run_key(spec: RunSpec, fingerprint: str) -> str:
    """The store's key of a run: its set-up, its per-run fields, the content of the files it
    reads and the code that runs it."""
    try:
        files = spec.files_read()
    except (RuntimeError, ValueError, TypeError):  # a set-up that fails validation, never run
        files = []
    text = f"{fingerprint}\n{spec.base}\n{spec.changes}"
    text += "".join(f"\n{path}\0{file_digest(path)}" for path in files)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


def _checksum(body: dict) -> str:
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


class _InvalidError(Exception):
    """A stored file that fails its check; the message says how."""


def _read(path: Path, limit: int) -> tuple[bytes, int] | None:
    """A stored file's bytes and inode; None when there is none.

    Only a regular file in the store's folder is read, to at most ``limit`` bytes: a symbolic
    link (to /dev/zero, or anywhere outside the cache), a FIFO or a device is not followed,
    opened for long, or read without end.
    """
    try:
        descriptor = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK)
    except FileNotFoundError:
        return None
    except OSError as error:
        if error.errno == errno.ELOOP:
            raise _InvalidError("is a symbolic link, not a file of the store") from None
        raise _InvalidError(f"cannot be read ({error.strerror})") from None
    info = os.fstat(descriptor)
    if not stat.S_ISREG(info.st_mode):
        os.close(descriptor)
        raise _InvalidError("is not a regular file (a FIFO, a device or a folder)")
    with os.fdopen(descriptor, "rb") as stream:
        try:
            data = stream.read(limit + 1)
        except OSError as error:
            raise _InvalidError(f"cannot be read ({error.strerror})") from None
    if len(data) > limit:
        raise _InvalidError(f"is larger than a stored file can be ({limit // 2**20} MiB)")
    return data, info.st_ino


def _body(data: bytes, key: str) -> dict:
    """The verified content of record ``data`` of run ``key``."""
    try:
        record = json.loads(data.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        raise _InvalidError("is not JSON (cut short or garbage)") from None
    if not isinstance(record, dict):
        raise _InvalidError("is not a run record")
    if "format" not in record and "sha256" not in record:
        raise _InvalidError("has no checksum (the earlier format, or not a run record)")
    body = {name: record.get(name) for name in ("format", "key", "summary",
                                                "trajectory_sha256")}
    try:
        intact = record.get("sha256") == _checksum(body)
    except (TypeError, ValueError):
        intact = False
    if not intact or body["format"] != RECORD_FORMAT or not isinstance(body["summary"], dict):
        raise _InvalidError("fails its checksum")
    if body["key"] != key:
        raise _InvalidError(f"is the record of another run ({body['key']})")
    return body


class RunStore:
    """The finished runs of a study, in one folder (see the module docstring)."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as error:
            raise OutputPathError(f"cannot make the run store's folder {self.folder}: "
                                  f"{error.strerror or error}") from None
        self._warned_old_format = False

    def clean(self) -> int:
        """Remove the temporary files of writes that were killed; how many. Another live
        process's temporary files are kept (drake_vs.files.is_dead_temporary)."""
        return remove_dead_temporaries(self.folder)

    def record_path(self, key: str) -> Path:
        return self.folder / f"{key}.json"

    def trajectory_path(self, key: str) -> Path:
        return self.folder / f"{key}.npz"

    def _set_aside(self, path: Path, inode: int | None, problem: str) -> None:
        """Move a file that failed its check to quarantine/, with a one-line warning."""
        destination = self.folder / QUARANTINE / f"{path.name}.{time.time_ns()}.bad"
        try:
            if inode is not None and path.lstat().st_ino != inode:
                return  # replaced since it was read (another process redid the run)
            destination.parent.mkdir(exist_ok=True)
            os.replace(path, destination)
        except FileNotFoundError:
            return  # another process set it aside first
        except OSError as error:
            destination = f"left in place: {error.strerror}"
        if "earlier format" in problem:  # a whole cache of them: one warning
            if self._warned_old_format:
                return
            self._warned_old_format = True
            problem += " (every such record is set aside the same way)"
        warnings.warn(f"run store: {path} {problem}; moved to {destination}, its run is "
                      "redone", StoreWarning, stacklevel=4)

    def _verified(self, key: str) -> dict | None:
        """The record of ``key`` checked (None when absent or set aside)."""
        path = self.record_path(key)
        read = None
        try:
            read = _read(path, MAX_RECORD_BYTES)
            return None if read is None else _body(read[0], key)
        except _InvalidError as problem:
            self._set_aside(path, None if read is None else read[1], str(problem))
            return None

    def _trajectory_bytes(self, key: str, body: dict) -> bytes | None:
        """The trajectories' bytes of a checked record (None when absent or set aside)."""
        if body["trajectory_sha256"] is None:
            return None
        path = self.trajectory_path(key)
        read = None
        try:
            read = _read(path, MAX_TRAJECTORY_BYTES)
            if read is None:
                return None
            if hashlib.sha256(read[0]).hexdigest() != body["trajectory_sha256"]:
                raise _InvalidError("fails its record's checksum (cut short or replaced)")
            return read[0]
        except _InvalidError as problem:
            self._set_aside(path, None if read is None else read[1], str(problem))
            return None

    def has(self, key: str, *, trajectory: bool = False) -> bool:
        """Whether the run is stored and intact (with its trajectories, if ``trajectory``)."""
        body = self._verified(key)
        return body is not None and (
            not trajectory or self._trajectory_bytes(key, body) is not None)

    def write(self, key: str, summary: dict, trajectory: dict[str, np.ndarray] | None = None
              ) -> None:
        """Store a finished run: its trajectories (if any), then its summary record.

        Raises:
            ValueError: for a summary that is not JSON (NaN); nothing is written.
        """
        body = {"format": RECORD_FORMAT, "key": key, "summary": summary,
                "trajectory_sha256": None}
        data = None
        if trajectory is not None:
            buffer = io.BytesIO()
            np.savez(buffer, **trajectory)
            data = buffer.getvalue()
            body["trajectory_sha256"] = hashlib.sha256(data).hexdigest()
        text = json.dumps({**body, "sha256": _checksum(body)}, allow_nan=False)
        # The store's own files: a link planted in their place is replaced, never followed.
        if data is not None:
            write_bytes_atomically(self.trajectory_path(key), data, follow_links=False)
        write_bytes_atomically(self.record_path(key), text.encode("utf-8"), follow_links=False)
        tag_folder(self.folder)  # (a stat once it is there)

    def _required(self, key: str) -> dict:
        body = self._verified(key)
        if body is None:
            raise StoreRecordError(f"run store: no intact record of run {key} in {self.folder}"
                                   " (missing or set aside); run the study again")
        return body

    def record(self, key: str) -> dict:
        """A stored run's summary (``RunResult.summary()``), checked.

        Raises:
            StoreRecordError: when the record is missing or fails its check.
        """
        return self._required(key)["summary"]

    def trajectory(self, key: str) -> dict[str, np.ndarray]:
        """A stored run's trajectories, by name, checked against its record.

        Raises:
            StoreRecordError: when the record or the trajectories are missing or fail.
        """
        data = self._trajectory_bytes(key, self._required(key))
        if data is None:
            raise StoreRecordError(f"run store: no intact trajectories of run {key} in "
                                   f"{self.folder} (missing or set aside); run the study again")
        with np.load(io.BytesIO(data)) as arrays:
            return {name: arrays[name] for name in arrays.files}
