"""The drake-vs command line (docs/command-line.md): output, and one-line errors with exit
status 2."""

import json
import subprocess
import sys

import pytest


def drake_vs(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "drake_vs.cli", *args],
                          capture_output=True, text=True, timeout=600, check=False)


def test_run_json_prints_the_metrics():
    result = drake_vs("run", "--method", "shortest-path", "--task", "general-motion",
                      "--amount", "30", "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    for key in ("time_to_convergence_s", "max_feature_excursion_px", "max_camera_excursion_m",
                "max_camera_rotation_deg", "path_length_ratio", "max_path_deviation_m",
                "features_left_image", "termination", "integrator_steps",
                "derivative_evaluations", "wall_time_s"):
        assert key in summary
    assert summary["termination"] == "converged"
    assert summary["max_path_deviation_m"] < 1e-6


def test_estimator_choice():
    ran = {estimator: drake_vs("run", "--method", "pbvs", "--task", "y-axis-rotation",
                               "--amount", "20", "--json", "--estimator", estimator)
           for estimator in ("true-pose", "fiore", "true")}
    runs = {estimator: json.loads(done.stdout) for estimator, done in ran.items()}
    assert runs["true-pose"]["estimator"] == "true-pose"
    assert runs["fiore"]["estimator"] == "fiore"
    assert runs["true-pose"]["time_to_convergence_s"] == pytest.approx(
        runs["fiore"]["time_to_convergence_s"], abs=1e-9)
    # The old name of the true pose still runs it, with a one-line notice of the new name.
    assert runs["true"]["estimator"] == "true-pose"
    assert runs["true"]["time_to_convergence_s"] == runs["true-pose"]["time_to_convergence_s"]
    assert ran["true"].stderr.splitlines() == [
        "drake-vs: notice: the estimator 'true' is now called 'true-pose' ('true' still works)"]
    assert ran["true-pose"].stderr == ""


def test_an_unquoted_true_in_yaml_says_it_is_a_boolean():
    failed = drake_vs("run", "--method", "pbvs", "--task", "general-motion", "--amount", "30",
                      "--set", "{estimator: true}")
    assert failed.returncode == 2 and len(failed.stderr.splitlines()) == 1
    assert "as a boolean" in failed.stderr and "true-pose" in failed.stderr
    assert drake_vs("run", "--method", "pbvs", "--task", "general-motion", "--amount", "30",
                    "--json", "--set",
                    "{estimator: true-pose}").returncode == 0


@pytest.mark.parametrize("command", ["plot", "replay"])
def test_plot_and_replay_take_run_s_estimator(command):
    """As docs/command-line.md says: they take the options of run, --estimator included."""
    from drake_vs.cli import arguments, commands

    args = arguments.parser().parse_args([command, "--method", "pbvs", "--task",
                                          "y-axis-rotation", "--amount", "20", "--estimator",
                                          "refined", "--set", "{gain: 2.0}"]
                                         + (["--html", "x.html"] if command == "replay" else []))
    scenario = commands._scenario(args, args.method[0])
    assert (scenario.method, scenario.estimator, scenario.gain) == ("pbvs", "refined", 2.0)
    wrong = drake_vs(command, "--method", "pbvs", "--task", "y-axis-rotation", "--amount", "20",
                     "--estimator", "homography", *(["--html", "x.html"] if command == "replay"
                                                    else []))
    assert wrong.returncode == 2 and "estimator 'homography' does not serve pbvs" in wrong.stderr


def test_the_help_names_every_estimator_and_reads_as_plain_text():
    for command in ("run", "plot", "replay"):
        shown = " ".join(drake_vs(command, "--help").stdout.split())
        # every estimator of docs/estimators.md
        for estimator in ("fiore", "true-pose", "refined", "homography", "none"):
            assert f"{estimator}," in shown, (command, estimator)
    top = drake_vs("--help").stdout
    assert "``" not in top and "drake-vs command line" in top
    assert "Every law on every task" in drake_vs("showcase", "--help").stdout


def test_run_text_and_layered_config(tmp_path):
    config = tmp_path / "fast.yaml"
    config.write_text("gain: 2.0\n")
    slow = json.loads(drake_vs("run", "--method", "pbvs", "--task", "y-axis-rotation",
                               "--amount", "20", "--json").stdout)
    fast = json.loads(drake_vs("run", "--method", "pbvs", "--task", "y-axis-rotation",
                               "--amount", "20", "--json", "--config", str(config)).stdout)
    assert fast["time_to_convergence_s"] == pytest.approx(slow["time_to_convergence_s"] / 2,
                                                          rel=1e-3)
    text = drake_vs("run", "--method", "pbvs", "--task", "y-axis-rotation", "--amount", "20",
                    "--config", str(config), "--set", "{horizon_s: 1.0}")
    assert text.returncode == 0
    assert "termination" in text.stdout and "horizon" in text.stdout


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--method", "magic", "--task", "general-motion", "--amount", "10"],
         "choose one of: pbvs, shortest-path, hybrid"),
        (["--method", "pbvs", "--task", "spin", "--amount", "10"], "unknown task"),
        (["--method", "pbvs", "--task", "general-motion", "--amount", "nan"], "finite"),
        (["--method", "pbvs", "--task", "general-motion", "--amount", "inf"], "finite"),
        (["--method", "pbvs", "--task", "general-motion", "--amount", "120"], "out of range"),
        (["--method", "pbvs", "--task", "general-motion", "--amount", "ten"], "invalid float"),
        (["--method", "pbvs", "--task", "general-motion", "--amount", "10",
          "--set", "{warp: 9}"], "warp"),
        (["--method", "pbvs", "--task", "general-motion", "--amount", "10",
          "--set", "{gain: [1"], "configuration"),
        (["--method", "pbvs", "--task", "general-motion", "--amount", "10",
          "--config", "/no/such/file.yaml"], "no such configuration file"),
        (["--method", "pbvs", "--task", "general-motion"], "required"),
        (["--method", "hybrid", "--task", "general-motion", "--amount", "10",
          "--estimator", "fiore"], "does not serve hybrid"),
        (["--method", "pbvs", "--task", "general-motion", "--amount", "10",
          "--estimator", "psychic"], "does not serve pbvs"),
    ],
)
def test_bad_input_is_one_line_and_status_2(args, message):
    result = drake_vs("run", *args)
    assert result.returncode == 2
    assert result.stdout == ""
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("drake-vs: error:")
    assert message in lines[0]


def test_diagrams_into_a_folder_that_cannot_be_written(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = drake_vs("diagrams", "--out", str(blocker / "sub"))
    assert result.returncode == 2
    assert len(result.stderr.strip().splitlines()) == 1


def test_bash_completes_commands_and_options():
    """``source <(drake-vs --print-completion bash)``: the script shtab writes from the
    parser completes a command and a command's option."""
    script = drake_vs("--print-completion", "bash")
    assert script.returncode == 0, script.stderr
    asked = subprocess.run(
        ["bash", "-c", 'source /dev/stdin; '
         'COMP_WORDS=(drake-vs rep); COMP_CWORD=1; _shtab_drake_vs; echo "${COMPREPLY[*]}"; '
         'COMP_WORDS=(drake-vs run --ta); COMP_CWORD=2; _shtab_drake_vs; '
         'echo "${COMPREPLY[*]}"'],
        input=script.stdout, capture_output=True, text=True, timeout=600, check=False)
    assert asked.stdout.splitlines() == ["reproduce replay", "--task"], asked.stderr
    zsh = drake_vs("--print-completion", "zsh")
    assert zsh.returncode == 0 and "#compdef drake-vs" in zsh.stdout


def test_a_run_tells_its_progress_the_simulated_time_of_every_step():
    from drake_vs.config.scenario import scenario_with
    from drake_vs.simulation.simulate import run

    times: list[float] = []
    result = run(scenario=scenario_with(method="pbvs", task="optical-axis-rotation",
                                        amount=90.0), progress=times.append)
    assert times == sorted(times) and len(times) >= result.integrator_steps
    assert times[-1] == pytest.approx(result.t[-1], abs=1e-12)


def test_an_interrupted_plot_leaves_no_empty_folder(tmp_path, monkeypatch):
    from drake_vs.cli import arguments, commands

    def interrupted(scenario):
        raise KeyboardInterrupt

    monkeypatch.setattr(commands, "_simulated", interrupted)
    out = tmp_path / "plots"
    args = arguments.parser().parse_args(["plot", "--method", "pbvs", "--task",
                                          "y-axis-rotation", "--amount", "20", "--out", str(out)])
    with pytest.raises(KeyboardInterrupt):
        commands.plot_command(args)
    assert not out.exists()
    out.mkdir()  # a folder that was there before stays
    with pytest.raises(KeyboardInterrupt):
        commands.plot_command(args)
    assert out.is_dir()
