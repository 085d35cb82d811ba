"""``drake-vs laws``: every law, built-in and installed, with its inputs and the estimators
it can run on; and every estimator (docs/own-law.md)."""

from drake_vs import registry
from drake_vs.config.scenario import ConfigError, scenario_with
from drake_vs.control.goal import goal_image_px
from drake_vs.estimation import ESTIMATORS
from drake_vs.loop import plugins
from drake_vs.loop.diagram import make_controller, make_estimator
from drake_vs.loop.methods import METHODS, estimators_of, law_names


def installed_estimates() -> dict[str, str | None]:
    """What each installed estimator gives (X_CO or homography; None if it cannot be made),
    made as a run's loop makes it."""
    given = {}
    for name in plugins.installed(plugins.ESTIMATOR_GROUP):
        scenario = scenario_with(estimator=name)
        try:
            given[name] = plugins.estimate_of(
                make_estimator(scenario, goal_image_px(scenario))[0])
        except ConfigError:
            given[name] = None
    return given


def law_rows() -> list[tuple[str, str, str, str]]:
    """(name, inputs, estimators (default first), where it comes from) per law; a law that
    cannot be made says why in its last column."""
    rows = []
    installed = installed_estimates()
    for name in law_names():
        origin = (f"built in: {registry.law_info(name).summary}" if name in METHODS else
                  f"installed: {plugins.installed(plugins.LAW_GROUP)[name].value}")
        scenario = scenario_with(method=name)
        try:
            law = make_controller(scenario)
        except ConfigError as error:
            rows.append((name, "?", "?", f"{origin}; cannot be made: {error}"))
            continue
        estimators = list(estimators_of(name, scenario.law_arguments())) or ["none"]
        needed = plugins.law_estimate(law)
        if needed is not None:
            estimators += [name for name, given in installed.items() if given == needed]
        rows.append((name, ", ".join(plugins.input_names(law)), ", ".join(estimators), origin))
    return rows


def estimator_rows() -> list[tuple[str, str]]:
    """(name, where it comes from and what it gives) per estimator."""
    rows = [(name, "built in") for name in ESTIMATORS]
    given = installed_estimates()
    rows += [(name, f"installed: {point.value} (gives {given[name] or 'nothing: it fails'})")
             for name, point in plugins.installed(plugins.ESTIMATOR_GROUP).items()]
    return rows


def laws_text() -> str:
    """The table that ``drake-vs laws`` prints."""
    rows = [("law", "inputs", "estimators (default first)", "from"), *law_rows()]
    widths = [max(len(row[i]) for row in rows) for i in range(3)]
    lines = ["  ".join(cell.ljust(width) for cell, width in zip(row[:3], widths, strict=True))
             + "  " + row[3] for row in rows]
    lines += ["", "estimator" + " " * 6 + "from"]
    lines += [f"{name:15s}{origin}" for name, origin in estimator_rows()]
    lines += ["", "Any law or estimator may also be named as package.module:Name "
                  "(docs/own-law.md)."]
    return "\n".join(lines)
