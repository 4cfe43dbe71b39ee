"""baselines.batches: a batch goes on past a failed job and says which one failed."""

from baselines.batches import run_reported


def _job(x: int) -> str:
    if x == 2:
        raise ValueError("two")
    return f"ok {x}"


def test_a_failed_job_is_reported_and_the_others_finish(capsys):
    run_reported(_job, [1, 2, 3], parallel=2, describe=lambda x: f"job {x}")
    lines = sorted(capsys.readouterr().out.splitlines())
    assert lines == ["FAILED job 2: ValueError: two", "ok 1", "ok 3"]


def test_a_collision_bounded_pick_skips_colliding_checkpoints():
    """scripts/pick_checkpoint.py's rule: the best score among checkpoints within the collision bound, the
    fewest collisions where none is within it, the best score where there is no bound."""
    from tests.scripts import load_script

    module = load_script("pick_checkpoint")
    scores = [(0.24, 11.8, 1), (0.46, 34.7, 2), (0.36, 159.1, 3), (0.22, 0.01, 5)]  # (score, collisions, step)
    assert module.choose(scores, None)[2] == 2
    assert module.choose(scores, 1.0)[2] == 5
    assert module.choose(scores, 20.0)[2] == 1
    assert module.choose(scores[:3], 1.0)[2] == 1  # none within: the fewest collisions
