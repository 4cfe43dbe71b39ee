"""The README's promises that code can check: its length, its test command, and its example runs."""

import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_readme_is_short_and_its_test_command_is_ci():
    assert len(README.splitlines()) <= 250
    command = re.findall(r"```bash\n(.*?)\n```", README, re.S)[1]  # the second command: set up and test
    pytest_part = command.split("&&")[-1].strip()
    assert pytest_part == "python -m pytest -n 2"
    assert pytest_part in (ROOT / ".ci" / "run").read_text()


def test_readme_example_runs_as_its_comments_say():
    block = re.findall(r"```python\n(.*?)\n```", README, re.S)[0]
    namespace: dict = {}
    exec(compile(block, "README.md", "exec"), namespace)  # the README's own code
    env, obs, venv = namespace["env"], namespace["obs"], namespace["venv"]
    assert len(env.possible_agents) == 101 and env.agents == []
    assert obs.shape == (6400, 73) and np.all(np.isfinite(obs))
    assert venv.num_envs == 6400


def test_the_physics_page_lists_each_shipped_shapes_keys_and_defaults():
    """docs/physics.md's table of region shapes against the registry (the config union's members)."""
    import inspect

    from swarm_region_env import regions

    rows = dict(re.findall(r"^\| (\w+) \| (.+) \|$", (ROOT / "docs" / "physics.md").read_text(), re.M))
    for name, shape in regions.SHAPES.items():
        listed = re.findall(r"(\w+) \(([\d.]+)", rows[name])
        params = [(k, p.default) for k, p in shape.parameters.items() if p.default is not inspect.Parameter.empty]
        assert [(k, float(v)) for k, v in listed] == [(k, float(v)) for k, v in params], name
