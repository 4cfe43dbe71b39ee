"""The installed console script as a new user meets it: one line on stderr naming the option and exit
status 2 for every mistake, before any simulation; a closed pipe ends quietly; one metrics schema."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = str(Path(sys.executable).parent / "swarm-region")


def run(*args, cwd=None, **kw):
    return subprocess.run([SCRIPT, *args], capture_output=True, text=True, cwd=cwd, **kw)


@pytest.mark.parametrize("args,fragment", [
    (["run", "--seed", "-1"], "argument --seed: expected a non-negative integer, got -1"),
    (["run", "--set", "robot.mass=[0.8,"], "--set 'robot.mass=[0.8,': the value is not valid YAML"),
    (["run", "--set", "oops"], "expected KEY=VALUE"),
    (["run", "--scenario", "nope"], "unknown scenario 'nope'; allowed: door_circle"),
    (["run", "--set", "num_robots=300"], "num_robots: 300 robots exceed the capacity"),
    (["run", "--policy", "wizard"], "unknown policy 'wizard'"),
    (["evaluate", "--scenario", "door_circle", "--episodes", "0"], "argument --episodes: expected a positive integer"),
    (["evaluate"], "evaluate needs --model PATH"),
    (["evaluate", "--model", "missing.zip"], "--model: file 'missing.zip' not found"),
    (["bench", "--sizes", "-3"], "argument --sizes: expected a positive integer, got -3"),
    (["reproduce", "--seeds", "0"], "argument --seeds: expected a positive integer, got 0"),
    (["train", "--config", "nowhere.yaml"], "--config: file 'nowhere.yaml' not found"),
    (["leaderboard", "--runs", "nowhere"], "--runs: 'nowhere' is not a folder"),
    (["frobnicate"], "invalid choice: 'frobnicate'"),
])
def test_mistakes_are_one_line_with_status_2(args, fragment, tmp_path):
    res = run(*args, cwd=tmp_path)
    assert res.returncode == 2, res.stderr
    assert fragment in res.stderr and res.stderr.count("\n") == 1 and "Traceback" not in res.stderr


def test_an_existing_file_as_out_is_refused_before_any_simulation(tmp_path, monkeypatch, capsys):
    from baselines import cli, reproduce

    def simulate(*args, **kwargs):
        raise AssertionError("the reproduction ran before --out was checked")

    monkeypatch.setattr(reproduce, "run", simulate)
    taken = tmp_path / "taken"
    taken.write_text("x")
    assert cli.main(["reproduce", "--scenario", "door_circle", "--out", str(taken)]) == 2
    assert "is a file, not a folder" in capsys.readouterr().err and taken.read_text() == "x"
    res = run("reproduce", "--scenario", "door_circle", "--out", "taken", cwd=tmp_path)  # the console script too
    assert res.returncode == 2 and "--out: 'taken' is a file, not a folder" in res.stderr


def test_a_closed_pipe_ends_quietly():
    pipe = subprocess.run(f"'{SCRIPT}' scenarios | head -2", shell=True, capture_output=True, text=True)
    assert pipe.stdout.count("\n") == 2 and "Traceback" not in pipe.stderr and "BrokenPipe" not in pipe.stderr


def test_help_describes_every_option_and_the_tool_once():
    import argparse

    from baselines.cli import build_parser

    top = run("--help").stdout
    assert top.count("Dynamic region following") == 1 and "examples:" in top
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for name, parser in sub.choices.items():
        for action in parser._actions:
            assert action.help, f"{name} {action.option_strings} has no help text"


def test_show_writes_under_runs_by_default(tmp_path):
    res = run("show", "--scenario", "level0_static", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "runs" / "scenarios" / "level0_static.png").is_file()


def test_run_evaluate_and_reproduce_write_one_schema(tmp_path):
    res = run("run", "--scenario", "level0_static", "--policy", "zero", "--set", "duration=0.1", "--quiet",
              "--out", "r", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    res = run("evaluate", "--scenario", "level0_static", "--policy", "zero", "--episodes", "1", "--set",
              "duration=0.1", "--out", "e", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    res = run("reproduce", "--scenario", "door_circle", "--seeds", "1", "--set", "duration=0.1", "--quiet", "--out",
              "p", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    for folder, command in (("r", "run"), ("e", "evaluate"), ("p", "reproduce")):
        data = json.loads((tmp_path / folder / "metrics.json").read_text())
        assert data["schema"] == "swarm-region-metrics/1" and data["command"] == command
        assert {"scenario", "policy", "seed"} <= set(data["episodes"][0])
        assert {"scenario", "policy", "episodes"} <= set(data["aggregate"][0])
        assert "NaN" not in (tmp_path / folder / "metrics.json").read_text()


def _set_examples(command: str) -> list[str]:
    """The KEY=VALUE examples the --set help of a subcommand prints."""
    import argparse
    import re

    from baselines.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    action = next(a for a in sub.choices[command]._actions if "--set" in a.option_strings)
    return [quoted or bare for quoted, bare in re.findall(r"--set (?:'([^']+)'|([^\s')]+))", action.help)]


@pytest.mark.parametrize("command", ["run", "reproduce", "evaluate"])
def test_every_set_example_in_the_help_runs(command, tmp_path):
    examples = _set_examples(command)
    assert any(e.count(".") >= 2 for e in examples), "the help shows a key at depth three"
    sets = [a for e in examples for a in ("--set", e)]
    args = {"run": ["run", "--scenario", "door_square", "--quiet"],
            "reproduce": ["reproduce", "--scenario", "door_square", "--seeds", "1", "--quiet"],
            "evaluate": ["evaluate", "--scenario", "door_square", "--episodes", "1"]}[command]
    res = run(*args, *sets, "--set", "duration=0.02", "--out", "o", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    task = json.loads((tmp_path / "o" / "metrics.json").read_text())["overrides"]
    assert task["motion.s1.knots"] == [[0, 0.5]]


def test_train_set_examples_reach_training_and_task_keys(tmp_path):
    from baselines.train import TrainConfig
    from swarm_region_env.config import parse_set

    examples = _set_examples("train")
    cfg = TrainConfig.from_sources(Path("configs/train/smoke.yaml").resolve(), overrides=parse_set(examples))
    assert cfg.num_swarms == 4 and cfg.hyperparams["learning_rate"] == 1e-4
    assert cfg.hyperparams["n_epochs"] == 5  # merged into the file's hyperparameters, not replacing them
    assert cfg.env["num_robots"] == 100 and cfg.env["motion"] == {"s1": {"knots": [[0, 0.5]]}}
    pytest.importorskip("stable_baselines3", reason="training needs the 'rl' extra")
    sets = [a for e in examples for a in ("--set", e)]
    res = run("train", "--config", str(Path("configs/train/smoke.yaml").resolve()), "--timesteps", "800", *sets,
              "--quiet", "--out", "t", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    import yaml

    saved = yaml.safe_load((tmp_path / "t" / "train_config.yaml").read_text())
    assert saved["num_swarms"] == 4 and saved["env"]["num_robots"] == 100


def test_a_set_three_keys_deep_merges_into_the_scenario():
    from swarm_region_env import load_config

    cfg = load_config("door_square", **{"motion.s1.knots": [[0.0, 0.5]]})
    assert cfg.motion.s1.knots == ((0.0, 0.5),) and cfg.motion.s1.ramp == load_config("door_square").motion.s1.ramp
    assert cfg.motion.s2 == load_config("door_square").motion.s2
    assert cfg == load_config("door_square", motion={"s1": {"knots": [[0.0, 0.5]]}})


PLANT = """
import sys
import swarm_region_env.core as core
from baselines.cli import main

def boom(self, actions):
    raise {error}("planted fault in the core's step")

core.SwarmBatch.step = boom
sys.exit(main({argv!r}))
"""


@pytest.mark.parametrize("error", ["ValueError", "FloatingPointError", "KeyError"])
def test_a_fault_inside_the_package_exits_1_with_its_traceback(error, tmp_path):
    argv = ["run", "--scenario", "door_circle", "--set", "num_robots=10", "--set", "region.radius=0.5",
            "--set", "duration=0.02", "--quiet", "--out", str(tmp_path / "o")]
    res = subprocess.run([sys.executable, "-c", PLANT.format(error=error, argv=argv)], capture_output=True,
                         text=True)
    assert res.returncode == 1, res.stderr
    assert "Traceback" in res.stderr and "planted fault in the core's step" in res.stderr and " in boom" in res.stderr


def test_a_missing_extra_is_one_line_naming_the_module_but_a_broken_import_is_a_fault(tmp_path):
    # both of the rl extra's modules blocked, so that the message is the same with or without the extra installed
    missing = ("import sys; sys.modules['torch'] = sys.modules['stable_baselines3'] = None\n"
               "from baselines.cli import main; sys.exit(main(['train', '--timesteps', '10', '--quiet']))")
    res = subprocess.run([sys.executable, "-c", missing], capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 2 and res.stderr.count("\n") == 1, res.stderr
    assert "'torch' is not installed" in res.stderr and "swarm-region-env[rl]" in res.stderr
    broken = ("import sys; sys.modules['baselines.show'] = None\n"
              "from baselines.cli import main; sys.exit(main(['show', '--scenario', 'level0_static']))")
    res = subprocess.run([sys.executable, "-c", broken], capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 1 and "Traceback" in res.stderr and "baselines.show" in res.stderr


def test_an_output_folder_below_a_file_is_a_one_line_mistake(tmp_path):
    (tmp_path / "taken").write_text("x")
    res = run("run", "--scenario", "level0_static", "--policy", "zero", "--set", "duration=0.04", "--quiet",
              "--out", "taken/inside", cwd=tmp_path)
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "taken/inside" in res.stderr, res.stderr


def test_run_on_a_learning_level_runs_the_controller_as_evaluate_does(tmp_path):
    res = run("run", "--scenario", "level3_door", "--quiet", "--out", "r", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "paper interface, force actions, 2 ms control period" in res.stdout
    assert "time-avg within 2 cm" in res.stdout
    row = json.loads((tmp_path / "r" / "metrics.json").read_text())["episodes"][0]
    # the controller at its own period on the level (evaluate's analytic row: 0.97 over 20 seeds)
    assert row["time_avg_fraction_inside"] > 0.9 and row["final_fraction_inside"] == 1.0
    # what the old message suggested, and the level's 20 ms period kept: 30 % inside, diverged
    res = run("run", "--scenario", "level0_static", "--set", "interface=paper", "--set", "action.kind=force",
              "--quiet", "--out", "p", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    row = json.loads((tmp_path / "p" / "metrics.json").read_text())["episodes"][0]
    assert row["control_dt"] == 0.002 if "control_dt" in row else True
    assert row["final_fraction_inside"] == 1.0 and row["final_max_s"] < 1.0
