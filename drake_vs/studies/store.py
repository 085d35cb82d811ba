"""The run store: one folder of finished runs, keyed by what they ran and the code that ran them.

Every study, on the process pool or on Dask, keeps its runs here the same way. A run's key
hashes its ``RunSpec`` (set-up text and per-run fields) with ``code_fingerprint()``, a hash of
the package's simulating source and data files, so a run is reused only by the same code;
``presentation/``, ``cli.py`` and ``api.py`` are left out, and restyling a figure keeps every
cached run. A run is ``<key>.json`` (its summary) and, when its trajectories are kept,
``<key>.npz``; both are written atomically (a temporary file in the same folder, then a
rename), the trajectories first, so a record means a complete run and a killed study resumes
where it stopped.
"""

import hashlib
import io
import json
from pathlib import Path

import numpy as np

from drake_vs.files import write_bytes_atomically, write_text_atomically
from drake_vs.studies.specs import RunSpec

# What only presents results or takes commands: editing it does not invalidate cached runs.
NOT_SIMULATING = frozenset({"presentation", "cli.py", "api.py"})
# Folders of data files that simulations read (besides the .py source everywhere).
DATA_FOLDERS = frozenset({"models"})

PACKAGE_ROOT = Path(__file__).resolve().parents[1]


def code_fingerprint(root: Path | None = None) -> str:
    """A hash of the code that simulates: a cached run is reused only by the same code.

    Args:
        root: the package folder to fingerprint (default: this installed ``drake_vs``).

    Returns:
        The SHA-256 (hex) of every ``.py`` file and every file under ``models/`` below
        ``root``, with its relative path, except NOT_SIMULATING.
    """
    root = Path(root) if root is not None else PACKAGE_ROOT
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        relative = path.relative_to(root)
        if (not path.is_file() or relative.parts[0] in NOT_SIMULATING
                or "__pycache__" in relative.parts):
            continue
        if path.suffix == ".py" or relative.parts[0] in DATA_FOLDERS:
            digest.update(relative.as_posix().encode() + b"\0")
            digest.update(hashlib.sha256(path.read_bytes()).digest())
    return digest.hexdigest()


def run_key(spec: RunSpec, fingerprint: str) -> str:
    """The store's key of a run: its set-up, its per-run fields and the code that runs it."""
    text = f"{fingerprint}\n{spec.base}\n{spec.changes}"
    return hashlib.sha256(text.encode()).hexdigest()[:24]


class RunStore:
    """The finished runs of a study, in one folder (see the module docstring)."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def clean(self) -> int:
        """Remove the temporary files of writes that were killed; how many."""
        leftovers = list(self.folder.glob(".*"))
        for leftover in leftovers:
            leftover.unlink(missing_ok=True)
        return len(leftovers)

    def record_path(self, key: str) -> Path:
        return self.folder / f"{key}.json"

    def trajectory_path(self, key: str) -> Path:
        return self.folder / f"{key}.npz"

    def has(self, key: str, *, trajectory: bool = False) -> bool:
        """Whether the run is stored (with its trajectories, if ``trajectory``)."""
        return self.record_path(key).exists() and (
            not trajectory or self.trajectory_path(key).exists())

    def write(self, key: str, summary: dict, trajectory: dict[str, np.ndarray] | None = None
              ) -> None:
        """Store a finished run: its trajectories (if any), then its summary record."""
        if trajectory is not None:
            buffer = io.BytesIO()
            np.savez(buffer, **trajectory)
            write_bytes_atomically(self.trajectory_path(key), buffer.getvalue())
        write_text_atomically(self.record_path(key), json.dumps(summary, allow_nan=False))

    def record(self, key: str) -> dict:
        """A stored run's summary (``RunResult.summary()``)."""
        return json.loads(self.record_path(key).read_text(encoding="utf-8"))

    def trajectory(self, key: str) -> dict[str, np.ndarray]:
        """A stored run's trajectories, by name."""
        with np.load(self.trajectory_path(key)) as data:
            return {name: data[name] for name in data.files}
