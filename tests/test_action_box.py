"""The task's action box, enforced the same in every API: an action outside it is clipped per component, so a
robot commanded at 5.0 moves as at 1.0 (as VMAS clamps to its u_range); NaN stays an error."""

import numpy as np
import pytest

from swarm_region_env import make, make_vector, swarm_region_v0

LEVEL = {"scenario": "level1_translating", "num_robots": 6}   # flow_velocity actions, normalized
PAPER = {"scenario": "door_circle", "num_robots": 12, "region": {"radius": 0.6}}  # force actions, normalized
PHYSICAL = {**PAPER, "action": {"scale": "physical"}}         # force actions in N: the box is u_max


def _pair(n: int, box: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Actions (n, 2) with components far outside [−box, box] (and some inside), and the same clipped."""
    rng = np.random.default_rng(seed)
    wild = rng.uniform(-5.0, 5.0, (n, 2)) * box
    wild[0] = (5.0 * box, -7.0 * box)
    return wild, np.clip(wild, -box, box)


@pytest.mark.parametrize("task", [LEVEL, PAPER, PHYSICAL], ids=["flow_velocity", "force", "force_physical"])
def test_parallel_env_and_array_path_clip_to_the_box(task):
    envs = [make(**task) for _ in range(2)]
    box = float(envs[0].action_space("robot_0").high[0])
    for env in envs:
        env.reset(seed=3)
    for step in range(4):
        wild, clipped = _pair(len(envs[0].agents), box, step)
        if step % 2:  # the dict path
            outs = [env.step(dict(zip(env.agents, a, strict=True)))[0] for env, a in zip(envs, (wild, clipped),
                                                                                            strict=True)]
            for agent in outs[0]:
                np.testing.assert_array_equal(outs[0][agent], outs[1][agent])
        else:  # the array path
            envs[0].step_arrays(wild)
            envs[1].step_arrays(clipped)
        np.testing.assert_array_equal(envs[0].positions, envs[1].positions)
        np.testing.assert_array_equal(envs[0].velocities, envs[1].velocities)


def test_the_box_is_what_a_step_can_reach():
    """At 5× the bound a robot moves no further than at the bound (and further than at half of it)."""
    moved = {}
    for scale in (0.5, 1.0, 5.0):
        env = make(**LEVEL)
        env.reset(seed=0)
        start = env.positions.copy()
        for _ in range(5):
            env.step_arrays(np.full((len(env.agents), 2), scale))
        moved[scale] = np.linalg.norm(env.positions - start, axis=1)
    np.testing.assert_array_equal(moved[5.0], moved[1.0])
    assert (moved[1.0] > moved[0.5]).all()


@pytest.mark.filterwarnings("ignore:.*outside action space")
def test_aec_env_clips_as_the_parallel_env():
    aec = swarm_region_v0.env(**LEVEL)
    par = make(**LEVEL)
    aec.reset(seed=1)
    par.reset(seed=1)
    wild, clipped = _pair(6, 1.0)
    for a in wild:  # one action per agent, in the AEC env's turn order
        aec.step(a.astype(np.float32))
    obs = par.step_arrays(clipped.astype(np.float32).astype(float)).observations
    for row, agent in enumerate(par.agents):
        np.testing.assert_array_equal(aec.observe(agent), obs[row].astype(np.float32))


def test_vector_env_clips_in_both_steps():
    envs = [make_vector(LEVEL["scenario"], num_swarms=2, num_robots=6) for _ in range(2)]
    for venv in envs:
        venv.reset(seed=0)
    wild, clipped = _pair(12, 1.0)
    a = envs[0].step(wild)[0]
    b = envs[1].step(clipped)[0]
    np.testing.assert_array_equal(a, b)
    a = envs[0].step_arrays(wild).observations
    b = envs[1].step_arrays(clipped).observations
    np.testing.assert_array_equal(a, b)
    with pytest.raises(ValueError, match="non-finite"):
        envs[0].step(np.where(np.arange(12)[:, None] == 4, np.nan, clipped))


def test_sb3_adapter_clips_as_the_env():
    pytest.importorskip("stable_baselines3", reason="SB3 is in the 'rl' extra")
    from baselines.sb3_vec_env import make_sb3_env

    envs = [make_sb3_env(LEVEL["scenario"], num_swarms=2, num_robots=6) for _ in range(2)]
    for venv in envs:
        venv.seed(0)
        venv.reset()
    wild, clipped = _pair(12, 1.0)
    a = envs[0].step(wild)[0]
    b = envs[1].step(clipped)[0]
    np.testing.assert_array_equal(a, b)


def test_torchrl_env_clips_as_the_env():
    pytest.importorskip("torchrl", reason="TorchRL is in the 'torchrl' extra")
    import torch

    from swarm_region_env.torchrl_env import SwarmTorchEnv

    outs = []
    wild, clipped = _pair(12, 1.0)
    for actions in (wild, clipped):
        env = SwarmTorchEnv(LEVEL["scenario"], num_swarms=2, num_robots=6, max_cycles=6)
        env.set_seed(0)
        td = env.reset()
        td.set(("robots", "action"), torch.as_tensor(actions.reshape(2, 6, 2), dtype=torch.float32))
        outs.append(env.step(td)["next", "robots", "observation"])
    torch.testing.assert_close(outs[0], outs[1], rtol=0, atol=0)
