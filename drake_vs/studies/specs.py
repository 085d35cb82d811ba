"""How every study describes a run: a shared set-up and the few fields that change per run.

A study's runs share one set-up (a Scenario, as YAML text) and differ in a handful of fields:
the law, its estimator, the task and amount, or a drawn starting pose. A ``RunSpec`` holds
the set-up's text and those fields as JSON, so it is cheap to send to a worker, to hash into
the run store's key and to turn back into a Scenario: the set-up is parsed once per process
(``yaml_load_typed`` costs about 5 ms, a run about 30 ms), the fields are put in by
``dataclasses.replace``.
"""

import copy
import dataclasses as dc
import functools
import json

import numpy as np
from pydrake.common.schema import Transform
from pydrake.common.yaml import yaml_dump_typed, yaml_load_typed
from pydrake.math import RigidTransform

from drake_vs.config.scenario import Scenario
from drake_vs.loop import plugins

# The Scenario fields a RunSpec may change; X_DC_initial travels as a 4×4 matrix.
PER_RUN_FIELDS = ("method", "estimator", "task", "amount", "X_DC_initial")


@dc.dataclass(frozen=True)
class RunSpec:
    """One run: a set-up's Scenario YAML and the per-run fields, as JSON with sorted keys.

    Build one with ``RunSpec.make`` (or ``setup_text`` + ``make`` for many runs of one
    set-up); ``scenario()`` gives the run's Scenario.
    """

    base: str
    changes: str

    @staticmethod
    def make(base: str, **changes) -> "RunSpec":
        """A RunSpec of the set-up ``base`` (``setup_text``) with ``changes`` applied.

        Args:
            base: Scenario YAML, as ``setup_text`` writes it.
            changes: any of PER_RUN_FIELDS; ``amount`` as a number, ``X_DC_initial`` as a
                RigidTransform, a 4×4 array or nested lists (pose of the camera C in the
                goal frame D), or None.

        Raises:
            ValueError: for a field outside PER_RUN_FIELDS.
        """
        unknown = sorted(set(changes) - set(PER_RUN_FIELDS))
        if unknown:
            raise ValueError(f"a run changes only {', '.join(PER_RUN_FIELDS)}; "
                             f"not {', '.join(unknown)}")
        if "amount" in changes:
            changes["amount"] = float(changes["amount"])
        pose = changes.get("X_DC_initial")
        if isinstance(pose, RigidTransform):
            pose = pose.GetAsMatrix4()
        if pose is not None:
            changes["X_DC_initial"] = np.asarray(pose, dtype=float).tolist()
        return RunSpec(base, json.dumps(changes, sort_keys=True, allow_nan=False))

    def scenario(self) -> Scenario:
        """The run's Scenario: the parsed set-up with the changes put in."""
        changes = json.loads(self.changes)
        if changes.get("X_DC_initial") is not None:
            changes["X_DC_initial"] = Transform(RigidTransform(np.asarray(
                changes["X_DC_initial"])))
        return dc.replace(copy.deepcopy(parse_setup(self.base)), **changes)

    def files_read(self) -> list[str]:
        """The files the run reads: every path field of the Scenario (only
        ``arm.model_file``; None reads the bundled model, which is part of the package), and
        the module that defines a law or an estimator from outside the package.

        Raises:
            RuntimeError, ValueError: for a set-up that does not parse.
        """
        setup, changes = parse_setup(self.base), json.loads(self.changes)
        arm = setup.arm
        files = [arm.model_file] if arm is not None and arm.model_file else []
        method = changes.get("method", setup.method)
        estimator = changes.get("estimator", setup.estimator)
        return (files + plugins.source_files(method, plugins.LAW_GROUP)
                + plugins.source_files(estimator, plugins.ESTIMATOR_GROUP))

    def grouping(self) -> tuple[str, str | None, str | None]:
        """What runs share when one built loop can serve them: set-up, law and estimator."""
        changes = json.loads(self.changes)
        return self.base, changes.get("method"), changes.get("estimator")


def setup_text(scenario: Scenario) -> str:
    """A set-up's text for ``RunSpec.make``: the Scenario's YAML (``yaml_dump_typed``)."""
    return yaml_dump_typed(scenario)


@functools.lru_cache(maxsize=64)
def parse_setup(text: str) -> Scenario:
    """The Scenario of a set-up's YAML, parsed once per process and text.

    The result is shared: ``RunSpec.scenario`` gives each run its own deep copy.
    """
    return yaml_load_typed(schema=Scenario, data=text, defaults=Scenario())
