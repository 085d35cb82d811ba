"""The control laws a run can use, by their command-line names (docs/laws/index.md): what each
is and which pose estimators serve it. How each law's system is made from a Scenario is
``drake_vs.controllers``; a law from outside the package (``package.module:Name`` or an
installed short name) is ``drake_vs.plugins``'s."""

import dataclasses as dc

from drake_vs import plugins
from drake_vs.errors import ConfigError


@dc.dataclass(frozen=True)
class MethodSpec:
    """A law: its description, and the estimators it can run on (the first is the default;
    none for the laws that read only the image and depths)."""

    description: str
    estimators: tuple[str, ...]


def law_names() -> list[str]:
    """Every law by name: the built-in ones, then those installed packages offer (one that
    takes a built-in law's name is not used, with a warning)."""
    installed = plugins.installed(plugins.LAW_GROUP)
    for name in installed.keys() & METHODS.keys():
        plugins.warn_shadowed(installed[name], plugins.LAW_GROUP)
    return list(METHODS) + [name for name in installed if name not in METHODS]


def estimators_of(method: str, law_arguments: dict) -> tuple[str, ...]:
    """The built-in estimators that serve a law, its default first (none for a law that
    reads no estimate); ``law_arguments`` make a law from outside the package, once, to see
    what it reads (``Scenario.law_arguments``)."""
    if method in METHODS:
        return METHODS[method].estimators
    return plugins.BUILT_IN_ESTIMATORS.get(plugins.law_reads(method, law_arguments), ())


def check_methods(names) -> None:
    """Raise ConfigError unless every name is a law (and there is one): built-in, installed,
    or a ``package.module:Name`` that imports."""
    names = list(names)
    if not names:
        raise ConfigError("methods: name at least one law")
    for name in names:
        if name in METHODS:
            continue
        if not plugins.is_external(name, plugins.LAW_GROUP):
            raise ConfigError(f"unknown method {name!r}; choose one of: "
                              + ", ".join(law_names()) + ", or package.module:Name")
        plugins.load(name, plugins.LAW_GROUP)


METHODS: dict[str, MethodSpec] = {
    "pbvs": MethodSpec("position-based visual servoing (docs/laws/pbvs.md)",
                       ("fiore", "true", "refined")),
    "shortest-path": MethodSpec("the paper's shortest-path law (docs/laws/shortest-path.md)",
                                ("fiore", "true", "refined")),
    "hybrid": MethodSpec("the paper's hybrid homography law (docs/laws/hybrid.md)",
                         ("homography",)),
    "deguchi": MethodSpec("Deguchi (1998): shortest-path translation, image-Jacobian "
                          "rotation (docs/laws/deguchi.md)", ("fiore", "true", "refined")),
    "ibvs": MethodSpec("image-based visual servoing (docs/laws/ibvs.md)", ()),
    "2.5d": MethodSpec("2.5-D visual servoing, Malis et al. 1999 (docs/laws/two-and-half-d.md)",
                       ("homography",)),
    "partitioned": MethodSpec("partitioned IBVS, Corke and Hutchinson 2001 "
                              "(docs/laws/partitioned.md)", ()),
}
