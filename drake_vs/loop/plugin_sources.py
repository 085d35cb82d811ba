"""The source file of each law or estimator from outside the package, as this process
imported it: a file edited since then (in a notebook, say) would run the old code under the
new file's cache key (docs/own-law.md#editing-a-law)."""

from __future__ import annotations

import contextlib
import hashlib
import os

# Each source file's (device, inode, size, mtime) and SHA-256 when this process loaded it.
_LOADED: dict[str, tuple[tuple[int, ...], str]] = {}


def _identity(path: str) -> tuple[int, ...]:
    info = os.stat(path)
    return info.st_dev, info.st_ino, info.st_size, info.st_mtime_ns


def _digest(path: str) -> str:
    with open(path, "rb") as stream:
        return hashlib.sha256(stream.read()).hexdigest()


def remember(path: str) -> None:
    """Keep ``path``'s content as it is now, the first time its module is loaded."""
    if path not in _LOADED:
        # Unreadable: the run's key says so, and there is nothing to compare.
        with contextlib.suppress(OSError):
            _LOADED[path] = (_identity(path), _digest(path))


def changed_since_loaded(path: str) -> bool:
    """Whether ``path``'s content differs from what this process imported (a file whose
    times alone changed is not; a file now unreadable is)."""
    if path not in _LOADED:
        return False
    identity, digest = _LOADED[path]
    try:
        now = _identity(path)
        if now == identity:
            return False
        if _digest(path) != digest:
            return True
    except OSError:
        return True
    _LOADED[path] = (now, digest)  # the same bytes: touched, or written again unchanged
    return False
