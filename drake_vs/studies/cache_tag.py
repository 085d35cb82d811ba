"""The tag that marks a run store's folder, and the check that no results go inside one.

The tag is the Cache Directory Tagging Specification's ``CACHEDIR.TAG`` (backup and archive
tools skip a folder that has it). A study's results folder, or any output folder, inside a
tagged folder would mix results with the cache's records and be removed with the cache.
"""

from __future__ import annotations

import contextlib
from pathlib import Path

from drake_vs.errors import ConfigError
from drake_vs.files import write_text_atomically

TAG_NAME = "CACHEDIR.TAG"
# The specification's first line, which a tag must start with.
TAG_SIGNATURE = "Signature: 8a477f597d28d172789f06886806bc55"
TAG_TEXT = (f"{TAG_SIGNATURE}\n# This folder is a drake_vs run store (its records of runs).\n"
            "# See https://bford.info/cachedir/ for this file's meaning.\n")


def tag_folder(folder: Path) -> None:
    """Mark ``folder`` as a run store, unless it is marked already or cannot be written."""
    tag = Path(folder) / TAG_NAME
    if not tag.is_file():
        with contextlib.suppress(ConfigError, OSError):  # a read-only cache is still read
            write_text_atomically(tag, TAG_TEXT, create_parents=False)


def is_tagged(folder: Path) -> bool:
    """Whether ``folder`` holds a cache tag (a file starting with the signature)."""
    try:
        with open(Path(folder) / TAG_NAME, "rb") as stream:
            return stream.read(len(TAG_SIGNATURE)) == TAG_SIGNATURE.encode()
    except OSError:
        return False


def check_not_in_a_cache(folder: Path, option: str = "--out") -> None:
    """Raise ConfigError when ``folder`` is, or lies inside, a tagged run store."""
    resolved = Path(folder).resolve()
    for candidate in (resolved, *resolved.parents):
        if is_tagged(candidate):
            raise ConfigError(f"{option} {folder} lies inside the run store {candidate} "
                              "(it has a CACHEDIR.TAG): choose a folder outside it")
