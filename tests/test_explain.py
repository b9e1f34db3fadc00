"""`ib2c explain`: relations as text and JSON."""

from __future__ import annotations

import json
from pathlib import Path

from ib2c.cli.main import main
from ib2c.designer.check import check_network
from ib2c.designer.explain import as_text, explain

FIXTURES = Path(__file__).parent / "fixtures"


def test_transitive_inhibition_and_sources() -> None:
    report = explain(check_network(FIXTURES / "turn_and_stop.yaml").ir, "hold_heading")
    assert report["inhibited_by"] == ["turn_to_target"]
    assert report["inhibition_predecessors"] == ["turn_to_target", "stop"]
    assert {s["behaviour"] for s in report["sources"]} >= {"stop", "input:go", "hold_heading"}
    assert report["hands_activity_to"] == ["fuse_rot"]
    text = as_text(report)
    assert "inhibition predecessors" in text and "turn_to_target, stop" in text


def test_json_command(capsys) -> None:
    assert main(["explain", str(FIXTURES / "priority_arbitration.yaml"), "escape",
                 "--format", "json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["inhibits"] == ["avoid", "seek"]
    assert report["inhibition_successors"] == ["avoid", "seek"]


def test_unknown_behaviour_is_a_usage_error(capsys) -> None:
    assert main(["explain", str(FIXTURES / "turn_and_stop.yaml"), "stopp"]) == 2
    assert "did you mean `stop`" in capsys.readouterr().err
