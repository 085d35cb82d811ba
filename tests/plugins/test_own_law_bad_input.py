"""A law or estimator from outside the package that is wrong: one line naming it and the
problem (exit status 2 through the command line), before anything runs; a law that becomes
undefined, non-finite or fails during a run ends it with a stated termination
(docs/own-law.md)."""

import json
import math

import pytest
from support.bad_laws import FAILS_BELOW_RAD
from support.own_law import ESTIMATOR, LAW, drake_vs, run_json

from drake_vs import ConfigError
from drake_vs.config.scenario import scenario_with
from drake_vs.loop.checks import check_scenario
from drake_vs.loop.diagram import check_buildable
from drake_vs.studies.benchmark import load_study
from drake_vs.studies.dask_cluster import DaskConfig
from drake_vs.studies.domain import DomainStudy, run_domain_study
from drake_vs.studies.executors import ProcessPool
from drake_vs.studies.sampling import PoseSampling

ROTATION = ("--task", "optical-axis-rotation", "--amount", "90")

# A law named wrongly, or naming no law: (name, what the error says after the law's name).
BAD_LAWS = [
    ("support.no_such_module:Law",
     "cannot import support.no_such_module: ModuleNotFoundError: No module named "
     "'support.no_such_module'"),
    ("no_such_package.laws:Law", "cannot import no_such_package.laws: ModuleNotFoundError"),
    ("support.bad_laws:NoSuchLaw", "support.bad_laws has no 'NoSuchLaw'"),
    ("support.exits_on_import:Law", "cannot import support.exits_on_import: SystemExit: 4"),
    ("support.bad_laws:", "not of the form package.module:Name"),
    ("support.bad_laws:NOT_A_LAW", "int is not a LeafSystem class or a factory of one"),
    ("support.bad_laws:returns_a_number", "gave a float, not a LeafSystem"),
    ("support.bad_laws:raises", "making it failed: RuntimeError: this law cannot be made"),
    ("support.bad_laws:exits", "making it failed: SystemExit: 3"),
    ("support.bad_laws:ExitsWhenMade", "making it failed: SystemExit: 0"),
    ("support.bad_laws:InterruptsWhenMade",
     "making it failed: KeyboardInterrupt: raised by the law's constructor"),
    # Callables that make no LeafSystem are named, never called.
    ("sys:exit", "builtin_function_or_method is not a LeafSystem class or a factory of one "
     "(a Python function that makes one); it was not called"),
    ("builtins:exit", "Quitter is not a LeafSystem class or a factory of one"),
    ("builtins:breakpoint", "builtin_function_or_method is not a LeafSystem class"),
    ("collections:OrderedDict", "the class OrderedDict is not a LeafSystem; it was not called"),
    ("support.bad_laws:NoTwist", "has no output port 'V_C' (it has: twist)"),
    ("support.bad_laws:ShortTwist", "its output 'V_C' must be a vector of 6"),
    ("support.bad_laws:UnknownInput", "input port 'wrench' is none the builder can feed"),
]
# Inputs of the right names but of the wrong kinds or sizes: said before Drake connects them,
# when a run's or a study's loop is built.
MISWIRED_LAWS = [
    ("support.bad_laws:pose_as_a_vector",
     "its input 'X_CO' is a vector of 16, but it is fed a RigidTransform ('X_CO' of the loop)"),
    ("support.bad_laws:short_image",
     "its input 'image_points' is a vector of 8, but it is fed a vector of 12"),
    ("support.bad_laws:depths_as_text", "its input 'depths' is a str, but it is fed a vector"),
]


def _one_line_naming(message: str, name: str, problem: str) -> None:
    assert "\n" not in message.strip(), message
    assert f"law {name!r}" in message, message
    assert problem in message, message


@pytest.mark.parametrize(("name", "problem"), BAD_LAWS + MISWIRED_LAWS,
                         ids=[n for n, _ in BAD_LAWS + MISWIRED_LAWS])
def test_a_bad_law_on_the_command_line_is_one_line_and_status_2(capsys, name, problem):
    status, out, err = drake_vs(capsys, "run", "--method", name, *ROTATION)
    assert status == 2
    assert out == ""
    assert err.startswith("drake-vs: error: ")
    _one_line_naming(err, name, problem)


@pytest.mark.parametrize(("name", "problem"), BAD_LAWS + MISWIRED_LAWS,
                         ids=[n for n, _ in BAD_LAWS + MISWIRED_LAWS])
@pytest.mark.parametrize("estimator", ["auto", "fiore"])
def test_a_bad_law_is_a_config_error_before_a_run(name, problem, estimator):
    scenario = scenario_with(method=name, task="optical-axis-rotation", amount=90.0,
                             estimator=estimator)
    with pytest.raises(ConfigError) as error:
        check_scenario(scenario)
        check_buildable(scenario)  # what a study checks of every loop before any runs
    _one_line_naming(str(error.value), name, problem)


@pytest.mark.parametrize(("name", "problem"), BAD_LAWS, ids=[n for n, _ in BAD_LAWS])
def test_a_study_with_a_bad_law_fails_validation(tmp_path, name, problem):
    with pytest.raises(ConfigError) as error:
        load_study(data=[f"{{methods: [pbvs, {name!r}], paper_methods: [pbvs], arm: null}}"])
    _one_line_naming(str(error.value), name, problem)
    study = DomainStudy(methods=["pbvs", name], sampling=PoseSampling(poses=2, seed=3))
    with pytest.raises(ConfigError) as error:
        run_domain_study(study, results_dir=tmp_path, dask=DaskConfig(),
                         executor=ProcessPool(1))
    _one_line_naming(str(error.value), name, problem)
    assert not (tmp_path / "cache").exists() or not any((tmp_path / "cache").iterdir())


@pytest.mark.parametrize(("name", "problem"), MISWIRED_LAWS, ids=[n for n, _ in MISWIRED_LAWS])
def test_a_dask_study_with_a_miswired_law_stops_before_any_run(tmp_path, dask_client, name,
                                                               problem):
    study = DomainStudy(methods=["pbvs", name], sampling=PoseSampling(poses=2, seed=3))
    with pytest.raises(ConfigError) as error:
        run_domain_study(study, results_dir=tmp_path, dask=DaskConfig(), client=dask_client)
    _one_line_naming(str(error.value), name, problem)
    assert not (tmp_path / "cache").exists() or not any((tmp_path / "cache").iterdir())


def test_a_study_with_a_bad_law_and_a_named_estimator_fails_validation():
    with pytest.raises(ConfigError, match="has no output port 'V_C'"):
        load_study(data=["{methods: [pbvs, 'support.bad_laws:NoTwist'], paper_methods: [pbvs], "
                         "arm: null, scenario: {estimator: fiore}}"])


def test_a_bad_estimator_is_one_line_and_status_2(capsys):
    name = "support.bad_laws:NOT_A_LAW"
    status, _, err = drake_vs(capsys, "run", "--method", LAW, "--estimator", name, *ROTATION)
    assert status == 2
    assert "\n" not in err.strip()
    assert f"estimator {name!r}: int is not a LeafSystem class or a factory of one" in err


def test_an_estimator_that_gives_what_the_law_does_not_read(capsys):
    # The hybrid law reads a homography; the example estimator gives X_CO.
    status, _, err = drake_vs(capsys, "run", "--method", "hybrid", "--estimator", ESTIMATOR,
                              *ROTATION)
    assert status == 2
    assert "\n" not in err.strip()
    assert (f"law 'hybrid' reads homography; estimator {ESTIMATOR!r} gives X_CO: choose one "
            "that gives homography") in err


@pytest.mark.parametrize(("law", "termination", "message"), [
    ("SingularNearTheGoal", "singular", "undefined this near the goal at t = "),
    ("NonFiniteNearTheGoal", "diverged", "the law's command is not finite at t = "),
    ("RaisesNearTheGoal", "law_error",
     "the law raised KeyError: 'no twist this near the goal' at t = "),
    ("ExitsNearTheGoal", "law_error", "the law raised SystemExit: 3 at t = "),
    ("InterruptsNearTheGoal", "law_error",
     "the law raised KeyboardInterrupt: raised by the law at t = "),
    ("ClaimsConvergedNearTheGoal", "law_error",
     "a law stated the termination reason 'converged', which only the run itself states"),
])
def test_a_law_that_fails_mid_run_ends_it_with_a_stated_reason(capsys, law, termination,
                                                               message):
    # PBVS's rotation angle on a 90° optical-axis rotation is θ(t) = (π/2) e^(−t) (λ = 1/s):
    # each law fails below π/4, so the run ends there, at t = ln 2, with its reason.
    metrics = run_json(capsys, "--method", f"support.bad_laws:{law}", *ROTATION)
    assert metrics["termination"] == termination
    assert metrics["termination_message"].startswith(message)
    assert metrics["simulated_time_s"] == pytest.approx(
        math.log(math.pi / 2 / FAILS_BELOW_RAD), abs=1e-5)
    assert metrics["time_to_convergence_s"] is None


@pytest.mark.parametrize(("law", "what"), [("WrongError", "a str"),
                                           ("empty_error", "a vector of 0")])
def test_a_law_whose_error_is_no_vector_under_the_adaptive_gain_is_one_line(capsys, law,
                                                                            what):
    status, _, err = drake_vs(capsys, "run", "--method", f"support.bad_laws:{law}", *ROTATION,
                              "--set", "{adaptive_gain: {}}")
    assert status == 2
    assert err.splitlines() == [
        f"drake-vs: error: law 'support.bad_laws:{law}': the adaptive gain needs the law's "
        f"error as a vector of at least 1 value; its output 'error' is {what}"]


def test_a_law_without_error_under_the_adaptive_gain_is_one_line(capsys):
    name = "support.bad_laws:NoError"
    status, _, err = drake_vs(capsys, "run", "--method", name, *ROTATION,
                              "--set", "{adaptive_gain: {}}")
    assert status == 2
    assert "\n" not in err.strip()
    assert "the adaptive gain needs the law's error" in err
    # Without the adaptive gain it runs: the error output is optional.
    assert run_json(capsys, "--method", name, *ROTATION)["termination"] == "converged"


def test_a_law_without_error_under_the_adaptive_gain_fails_before_a_study_runs():
    name = "support.bad_laws:NoError"
    scenario = scenario_with(method=name, task="optical-axis-rotation", amount=90.0,
                             adaptive_gain={})
    with pytest.raises(ConfigError, match=f"law {name!r}: .*the adaptive gain needs"):
        check_buildable(scenario)


def test_what_a_law_prints_leaves_json_output_one_object(capsys):
    status, out, err = drake_vs(capsys, "run", "--method", "support.bad_laws:Chatty",
                                *ROTATION, "--json")
    assert status == 0
    assert json.loads(out)["termination"] == "converged"
    assert "chatty law: computing a twist" in err


def test_a_stiff_law_is_stopped_at_the_step_limit(capsys):
    # An oscillator of its own at 1,000 rad/s: some 10⁵ steps over the horizon, were it let.
    metrics = run_json(capsys, "--method", "support.bad_laws:Stiff", *ROTATION, "--set",
                       "{limits: {max_steps: 3000}, stop_at_convergence: false}")
    assert metrics["termination"] == "diverged"
    assert metrics["termination_message"].startswith(
        "took more than limits.max_steps = 3000 integrator steps by t = ")
    assert metrics["integrator_steps"] == 3001  # the simulator's own count
    assert metrics["simulated_time_s"] < 1.0


@pytest.mark.parametrize("where", ["in-process", "pool", "dask", "rendered"])
def test_a_law_that_raises_keyboard_interrupt_is_its_failure_everywhere(tmp_path, where,
                                                                        request):
    # No Ctrl-C was pressed: the law's own KeyboardInterrupt ends its runs as law_error, in
    # the main thread, in a pool's worker, in a Dask worker's thread and in the rendering
    # thread alike.
    from drake_vs.studies.executors import InProcess, run_specs
    from drake_vs.studies.specs import RunSpec, setup_text

    law = "support.bad_laws:InterruptsNearTheGoal"
    rendered = {"sensor": {"rendered": True}} if where == "rendered" else {}
    base = setup_text(scenario_with(**rendered))
    specs = [RunSpec.make(base, method=law, task="optical-axis-rotation", amount=a)
             for a in (80.0, 90.0)]
    if where == "dask":
        from drake_vs.studies.dask_cluster import DaskExecutor

        executor = DaskExecutor(client=request.getfixturevalue("dask_client"))
    else:
        executor = ProcessPool(2) if where == "pool" else InProcess()
    outcome = run_specs(specs, results_dir=tmp_path, executor=executor)
    assert [r["termination"] for r in outcome.records] == ["law_error"] * 2
    assert all(r["termination_message"].startswith(
        "the law raised KeyboardInterrupt: raised by the law at t = ") for r in outcome.records)
