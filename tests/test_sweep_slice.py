"""A small slice of the long-run sweep (scripts/sweep.py): two seeds, two seconds, every scenario."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "scripts"))

import sweep


def test_sweep_slice_has_no_nan_and_no_robot_in_a_wall(tmp_path):
    rc = sweep.main(["--seeds", "2", "--duration", "2", "--no-large", "--workers", "1", "--out", str(tmp_path)])
    assert rc == 0
    table = (tmp_path / "table.md").read_text()
    for name in ("door_circle", "door_square", "tunnel_ellipse", "tunnel_ring"):
        assert f"| {name} | 2 | 0 | 0 |" in table
