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
