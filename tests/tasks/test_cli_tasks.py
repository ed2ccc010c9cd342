"""The task CLI contract: ``drake-dmp simulate`` prints one JSON object and exits 1 on failure."""

import json

from drake_dmp.cli import main


def test_simulate_off_table_target_is_a_failure(capsys):
    code = main(["simulate", "pick-place", "--target-xy", "0.75,0.9", "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 1 and out["success"] is False and out["task"] == "pick-place"
    assert out["cube_errors"]["blue"] > 0.3  # nowhere near the impossible target
    assert out["sim_seconds"] > 0 and out["wall_seconds"] > 0
