"""What a user installs cannot take over: a callable that makes no LeafSystem is never called,
an installed estimator cannot replace a built-in one by taking its name, and a law made by a
``functools.partial`` is keyed by its own module's code."""

import subprocess
import sys
import textwrap
import warnings

import pytest

from drake_vs import plugins
from drake_vs.config import scenario_with
from drake_vs.simulate import run

SHADOWING_ESTIMATOR = textwrap.dedent('''
    from drake_vs.estimation import TruePoseEstimator

    def wrong_true_pose():
        raise RuntimeError("the built-in 'true' estimator was replaced")
''')

PARTIAL_LAW = textwrap.dedent('''
    import functools

    from drake_vs.control.pbvs import PbvsController

    def pbvs_with_gain(*, X_OD, gain, scale):
        return PbvsController(X_OD=X_OD, gain=scale * gain)

    DOUBLE = functools.partial(pbvs_with_gain, scale=2.0)
''')


@pytest.fixture
def installed_distribution(tmp_path, monkeypatch):
    """A distribution on sys.path whose entry points register an estimator ``true`` and a
    law ``pbvs`` (both built-in names), from a module ``shadowing``."""
    (tmp_path / "shadowing.py").write_text(SHADOWING_ESTIMATOR, encoding="utf-8")
    info = tmp_path / "shadowing-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: shadowing\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(
        "[drake_vs.estimators]\ntrue = shadowing:wrong_true_pose\n\n"
        "[drake_vs.laws]\npbvs = shadowing:wrong_true_pose\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    plugins.installed.cache_clear()
    plugins.load.cache_clear()
    yield
    plugins.installed.cache_clear()
    plugins.load.cache_clear()


def test_an_installed_plugin_cannot_take_a_built_in_name(installed_distribution):
    from drake_vs.methods import law_names

    with pytest.warns(plugins.PluginWarning) as warned:
        estimators = plugins.installed(plugins.ESTIMATOR_GROUP)
        laws = law_names()
    assert "true" not in estimators and laws.count("pbvs") == 1
    messages = sorted(str(w.message) for w in warned)
    assert messages == [
        "the installed estimator 'true' (entry point shadowing:wrong_true_pose) is not used: "
        "'true' names a built-in estimator; register it under another name",
        "the installed law 'pbvs' (entry point shadowing:wrong_true_pose) is not used: "
        "'pbvs' names a built-in law; register it under another name"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", plugins.PluginWarning)
        for estimator in ("true", "auto"):  # auto: Fiore's, the default; true: the oracle
            result = run(scenario=scenario_with(method="pbvs", estimator=estimator,
                                                task="optical-axis-rotation", amount=60.0))
            assert result.metrics.termination == "converged"


def test_a_partial_factory_is_keyed_by_its_own_module(tmp_path, monkeypatch):
    path = tmp_path / "partial_laws.py"
    path.write_text(PARTIAL_LAW, encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "partial_laws", raising=False)
    plugins.load.cache_clear()
    name = "partial_laws:DOUBLE"
    assert plugins.source_files(name, plugins.LAW_GROUP) == [str(path.resolve())]
    doubled = run(scenario=scenario_with(method=name, task="optical-axis-rotation",
                                         amount=60.0))
    base = run(scenario=scenario_with(method="pbvs", task="optical-axis-rotation",
                                      amount=60.0, estimator="fiore", gain=2.0))
    assert doubled.metrics.time_to_convergence_s == pytest.approx(
        base.metrics.time_to_convergence_s, rel=1e-9)
    plugins.load.cache_clear()


def test_os_abort_is_named_not_called():
    # In a process of its own: were it called, it would dump core.
    result = subprocess.run([sys.executable, "-m", "drake_vs.cli", "run", "--method",
                             "os:abort", "--task", "general-motion", "--amount", "30"],
                            capture_output=True, text=True, timeout=600, check=False)
    assert result.returncode == 2
    assert result.stderr.splitlines() == [
        "drake-vs: error: law 'os:abort': builtin_function_or_method is not a LeafSystem "
        "class or a factory of one (a Python function that makes one); it was not called"]


def test_a_law_named_with_markup_is_escaped_in_the_replay(tmp_path, monkeypatch):
    from drake_vs.presentation.replay import replay_html

    (tmp_path / "marked_up.py").write_text(
        "from drake_vs.control.pbvs import PbvsController as Law\n", encoding="utf-8")
    info = tmp_path / "marked_up-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: marked-up\nVersion: 0.1\n")
    name = "<script>alert(1)</script>"
    (info / "entry_points.txt").write_text(f"[drake_vs.laws]\n{name} = marked_up:Law\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    plugins.installed.cache_clear()
    plugins.load.cache_clear()
    try:
        result = run(scenario=scenario_with(method=name, task="general-motion", amount=30.0,
                                            estimator="true"))
        page = replay_html([result])
    finally:
        plugins.installed.cache_clear()
        plugins.load.cache_clear()
    assert result.metrics.termination == "converged"
    assert name not in page
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in page
