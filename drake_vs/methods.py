"""The control laws a run can use, by their command-line names (docs/laws/index.md): what each
is and which pose estimators serve it. How each law's system is made from a Scenario is
``drake_vs.controllers``."""

import dataclasses as dc

from drake_vs.errors import ConfigError


@dc.dataclass(frozen=True)
class MethodSpec:
    """A law: its description, and the estimators it can run on (the first is the default;
    none for the laws that read only the image and depths)."""

    description: str
    estimators: tuple[str, ...]


def check_methods(names) -> None:
    """Raise ConfigError unless every name is a law of METHODS (and there is one)."""
    names = list(names)
    if not names:
        raise ConfigError("methods: name at least one law")
    for name in names:
        if name not in METHODS:
            raise ConfigError(f"unknown method {name!r}; choose one of: "
                              + ", ".join(METHODS))


METHODS: dict[str, MethodSpec] = {
    "pbvs": MethodSpec("position-based visual servoing (docs/laws/pbvs.md)", ("fiore", "true")),
    "shortest-path": MethodSpec("the paper's shortest-path law (docs/laws/shortest-path.md)",
                                ("fiore", "true")),
    "hybrid": MethodSpec("the paper's hybrid homography law (docs/laws/hybrid.md)",
                         ("homography",)),
    "deguchi": MethodSpec("Deguchi (1998): shortest-path translation, image-Jacobian "
                          "rotation (docs/laws/deguchi.md)", ("fiore", "true")),
    "ibvs": MethodSpec("image-based visual servoing (docs/laws/ibvs.md)", ()),
    "2.5d": MethodSpec("2.5-D visual servoing, Malis et al. 1999 (docs/laws/two-and-half-d.md)",
                       ("homography",)),
    "partitioned": MethodSpec("partitioned IBVS, Corke and Hutchinson 2001 "
                              "(docs/laws/partitioned.md)", ()),
}
