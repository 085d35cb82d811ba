"""What a user installs cannot take over: a callable that makes no LeafSystem is never called,
an installed estimator cannot replace a built-in one by taking its name, and a law made by a
``functools.partial`` is keyed by its own module's code."""

import os
import subprocess
import sys
import textwrap
import warnings

import pytest

from drake_vs.config.scenario import scenario_with
from drake_vs.loop import plugins
from drake_vs.simulation.simulate import run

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
    from drake_vs.loop.methods import law_names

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
        # auto: Fiore's, the default; true-pose: the oracle
        for estimator in ("true-pose", "auto"):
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
                                            estimator="true-pose"))
        page = replay_html([result])
    finally:
        plugins.installed.cache_clear()
        plugins.load.cache_clear()
    assert result.metrics.termination == "converged"
    assert name not in page
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in page


EDITED_LAW = textwrap.dedent('''
    from drake_vs.control.pbvs import PbvsController

    def law(*, X_OD, gain):
        return PbvsController(X_OD=X_OD, gain={scale} * gain)
''')


def test_a_law_edited_after_its_import_is_refused_not_run_as_old_code(tmp_path, monkeypatch):
    from drake_vs import ConfigError
    from drake_vs.studies.executors import InProcess, run_specs
    from drake_vs.studies.specs import RunSpec, setup_text

    module = tmp_path / "edited_law.py"
    module.write_text(EDITED_LAW.format(scale=1.0), encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "edited_law", raising=False)
    plugins.load.cache_clear()
    specs = [RunSpec.make(setup_text(scenario_with()), method="edited_law:law",
                          task="optical-axis-rotation", amount=90.0)]
    first = run_specs(specs, results_dir=tmp_path / "study", executor=InProcess())
    assert first.ran == 1 and first.records[0]["termination"] == "converged"
    # Written again with the same bytes (a touch): nothing changed, the cached run is used.
    module.write_text(EDITED_LAW.format(scale=1.0), encoding="utf-8")
    assert run_specs(specs, results_dir=tmp_path / "study", executor=InProcess()).ran == 0
    # Edited: this process would run its old import under the new file's key.
    module.write_text(EDITED_LAW.format(scale=2.0), encoding="utf-8")
    message = "edited_law.py changed after this Python process imported it"
    with pytest.raises(ConfigError, match=message):
        run_specs(specs, results_dir=tmp_path / "study", executor=InProcess())
    with pytest.raises(ConfigError, match=message):
        run(scenario=specs[0].scenario())
    assert len(list((tmp_path / "study" / "cache").glob("*.json"))) == 1
    plugins.load.cache_clear()
    # A new process runs the edited code, under its own key.
    probe = ("from drake_vs.simulation.simulate import run; "
             "from drake_vs.config.scenario import scenario_with; "
             "print(run(scenario=scenario_with(method='edited_law:law', "
             "task='optical-axis-rotation', amount=90.0)).metrics.time_to_convergence_s)")
    edited = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, check=True,
                            capture_output=True, text=True)
    # PBVS's angle decays as e^(−λt): twice the gain, half the time to convergence.
    assert float(edited.stdout) == pytest.approx(
        first.records[0]["time_to_convergence_s"] / 2, rel=0.05)


def test_a_law_named_with_markup_is_plain_text_in_a_report():
    from drake_vs.presentation.style import law_cell, markdown_text

    name = "<img src=x onerror=alert(1)>|**bold**"
    assert law_cell(name) == r"&lt;img src=x onerror=alert(1)&gt;\|\*\*bold\*\*"
    assert "<" not in markdown_text("<b>") and markdown_text("a\nb") == "a b"


def test_a_dask_worker_that_imported_a_law_before_its_edit_refuses_to_run_it(tmp_path,
                                                                            monkeypatch):
    # A cluster of one's own outlives the edit: its worker still holds the old import, while
    # this process (a restarted kernel, say) imports the edited file.
    from drake_vs import ConfigError
    from drake_vs.loop import plugin_sources
    from drake_vs.studies.dask_cluster import DaskConfig, DaskExecutor, connect
    from drake_vs.studies.executors import run_specs
    from drake_vs.studies.specs import RunSpec, setup_text

    module = tmp_path / "edited_for_dask.py"
    module.write_text(EDITED_LAW.format(scale=1.0), encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join(
        [str(tmp_path), os.environ.get("PYTHONPATH", "")]))  # the workers' path too
    plugins.load.cache_clear()

    def specs(amount: float) -> list:
        return [RunSpec.make(setup_text(scenario_with()), method="edited_for_dask:law",
                             task="optical-axis-rotation", amount=amount)]

    client = connect(DaskConfig(workers=1))
    try:
        executor = DaskExecutor(client=client)
        assert run_specs(specs(90.0), results_dir=tmp_path / "study", executor=executor).ran
        module.write_text(EDITED_LAW.format(scale=2.0), encoding="utf-8")
        # This process forgets its import, as a new one would not have it.
        monkeypatch.delitem(sys.modules, "edited_for_dask")
        plugins.load.cache_clear()
        monkeypatch.delitem(plugin_sources._LOADED, str(module.resolve()))
        with pytest.raises(ConfigError, match=r"on .*, process \d+: law 'edited_for_dask:law': "
                           r".*edited_for_dask.py changed after this Python process imported "
                           r"it") as error:
            run_specs(specs(80.0), results_dir=tmp_path / "study", executor=executor)
        assert "\n" not in str(error.value)
    finally:
        cluster = client.cluster
        client.close()
        cluster.close()
        plugins.load.cache_clear()
