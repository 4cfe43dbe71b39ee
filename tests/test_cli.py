"""The installed console script as a new user meets it: one line on stderr naming the option and exit
status 2 for every mistake, before any simulation; a closed pipe ends quietly; one metrics schema."""

import json
import subprocess
import sys
import time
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


def test_an_existing_file_as_out_is_refused_before_any_simulation(tmp_path):
    (tmp_path / "taken").write_text("x")
    start = time.perf_counter()
    res = run("reproduce", "--scenario", "door_circle", "--out", "taken", cwd=tmp_path)
    assert res.returncode == 2 and "--out: 'taken' is a file, not a folder" in res.stderr
    assert time.perf_counter() - start < 15  # a reproduction takes minutes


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
