"""Bring your own method: outside policies evaluate with one command and join the board."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from baselines.evaluate import evaluate, evaluate_policy
from baselines.external import Outside, load_policy
from swarm_region_env.errors import UsageError

ROOT = Path(__file__).resolve().parents[1]
KEYS = ("formation_score", "time_avg_fraction_in_formation", "collisions_per_robot", "return_per_robot")


def zeros(obs):
    """An outside policy: no command at all (the robots move with the region's flow)."""
    return np.zeros((len(obs), 2))


def _by_policy(rows):
    out = {}
    for r in rows:
        out.setdefault(r["policy"], []).append(r)
    return out


def test_an_outside_function_and_a_torch_module_give_the_built_in_zero_row(tmp_path):
    torch = pytest.importorskip("torch", reason="the torch module path needs torch ('rl' extra)")
    net = torch.nn.Linear(73, 2)
    torch.nn.init.zeros_(net.weight)
    torch.nn.init.zeros_(net.bias)
    torch.save(net, tmp_path / "net.pt")
    rows = evaluate([], ["zero", "tests.test_external:zeros", str(tmp_path / "net.pt")], "level3_door", 2,
                    tmp_path / "eval", seed=500, analytic=False)
    by = _by_policy(rows)
    assert set(by) == {"zero", "zeros", "net"}
    assert not any(r.get("external") for r in by["zero"]) and all(r["external"] for r in by["zeros"] + by["net"])
    for other in (by["zeros"], by["net"]):
        for a, b in zip(by["zero"], other, strict=True):
            assert a["seed"] == b["seed"] and all(a[k] == b[k] for k in KEYS)
    with pytest.raises(UsageError, match="the row name 'zero' is taken"):
        evaluate([], ["tests.test_external:zeros"], "level3_door", 1, tmp_path / "e2", seed=500, analytic=False,
                 outside=Outside(name="zero"))


def test_load_policy_takes_classes_instances_callables_and_files_and_names_what_is_wrong(tmp_path):
    from baselines.policies import ZeroPolicy

    assert isinstance(load_policy("baselines.policies:ZeroPolicy"), ZeroPolicy)
    agent = tmp_path / "agent.py"
    agent.write_text("import numpy as np\nSCALE = 3\ndef act(obs):\n    return np.ones((len(obs), 2))\n")
    assert load_policy(f"{agent}:act").name == "act" and load_policy(f"{agent}:act", "mine").name == "mine"
    for spec, message in ((f"{agent}:SCALE", "is a int"), (f"{agent}:missing", "no attribute 'missing'"),
                          ("no_such_module_here:act", "module 'no_such_module_here' not found"),
                          ("act", "expected MODULE:ATTR"), (str(tmp_path / "gone.py") + ":act", "not found")):
        with pytest.raises(UsageError, match=message):
            load_policy(spec)


def test_evaluate_policy_returns_a_leaderboard_row_marked_external(tmp_path):
    pytest.importorskip("rliable", reason="the leaderboard's intervals use rliable ('rl' extra)")
    row = evaluate_policy(zeros, "level0_static", split="validation", episodes=2, name="mine", agent_steps=1000,
                          out=tmp_path / "mine")
    assert row["policy"] == "mine" and row["external"] and row["split"] == "validation" and row["runs"] == 1
    assert row["agent_steps"] == 1000 and row["episodes"] == 2
    assert set(row["formation_score"]) == {"iqm", "ci_low", "ci_high", "worst", "tail"}
    with pytest.raises(UsageError, match="validation split has seeds 500–599"):
        evaluate_policy(zeros, "level0_static", split="validation", episodes=101)


def test_outside_rows_join_the_board_with_their_runs(tmp_path):
    pytest.importorskip("rliable", reason="the leaderboard's intervals use rliable ('rl' extra)")
    from baselines.board import build

    runs = tmp_path / "runs"
    for seed in range(3):  # three training seeds of one outside method: three runs of one row
        evaluate_policy(zeros, "level0_static", split="test", episodes=2, name="mine", out=runs / f"mine/seed{seed}")
    evaluate([], ["zero"], "level0_static", 2, runs / "level0_static" / "reference" / "eval_n10", seed=1000,
             analytic=False)
    build(runs, tmp_path / "board")
    rows = {r["policy"]: r for r in json.loads((tmp_path / "board" / "leaderboard.json").read_text())}
    assert rows["mine"]["runs"] == 3 and rows["mine"]["external"] and not rows["zero"]["external"]
    assert rows["mine"]["formation_score"]["iqm"] == pytest.approx(rows["zero"]["formation_score"]["iqm"])


def test_the_compare_pages_worked_example_runs(tmp_path):
    """docs/compare.md: train examples/cleanrl_ppo.py briefly, save its actor, evaluate it with one command."""
    pytest.importorskip("torch", reason="the example uses torch ('rl' extra)")
    train = subprocess.run([sys.executable, str(ROOT / "examples" / "cleanrl_ppo.py"), "--updates", "1", "--steps",
                            "4", "--save", "actor.pt"], capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert train.returncode == 0, train.stderr
    res = subprocess.run([sys.executable, "-m", "baselines.cli", "evaluate", "--scenario", "level0_static", "--model",
                          "actor.pt", "--name", "cleanrl-ppo", "--split", "validation", "--episodes", "2",
                          "--agent-steps", "1280", "--no-analytic", "--quiet", "--out", "eval"],
                         capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert res.returncode == 0, res.stderr
    data = json.loads((tmp_path / "eval" / "metrics.json").read_text())
    assert [e["policy"] for e in data["episodes"]] == ["cleanrl-ppo"] * 2
    assert all(e["external"] and e["agent_steps"] == 1280 and e["split"] == "validation" for e in data["episodes"])
    assert "| cleanrl-ppo |" in res.stdout


def test_a_shipped_models_stored_test_episodes_reproduce_bit_for_bit(tmp_path):
    """Every shipped model with its test episodes beside it (scripts/ship_models.py) scores them again, bit for
    bit, with the code that ships it: its first episode, every score of the row."""
    pytest.importorskip("stable_baselines3", reason="the shipped models are SB3 zips ('rl' extra)")
    shipped = sorted([*(ROOT / "docs" / "leaderboard" / "models").glob("*.episodes.json"),
                      *(ROOT / "docs" / "leaderboard" / "review" / "models").glob("*.episodes.json")])
    if not shipped:
        pytest.skip("no shipped model carries its test episodes yet")
    for record in shipped:
        stored = json.loads(record.read_text())["episodes"][0]
        model = record.with_name(record.name.replace(".episodes.json", ".zip"))
        rows = evaluate([str(model)], [], None, 1, tmp_path / model.stem, seed=stored["seed"], analytic=False,
                        overrides={"num_robots": stored["num_robots"]})
        for key in ("formation_score", "time_avg_fraction_in_formation", "collisions_per_robot", "return_per_robot"):
            assert rows[0][key] == stored[key], (model.name, key, rows[0][key], stored[key])
