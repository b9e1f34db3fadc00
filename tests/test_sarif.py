"""`ib2c check --format sarif`: a SARIF 2.1.0 log with rules, levels and YAML positions."""

from __future__ import annotations

import json
from pathlib import Path

from ib2c.cli.main import main

FIXTURES = Path(__file__).parent / "fixtures"


def test_sarif_points_at_the_yaml_line(capsys) -> None:
    assert main(["check", "--format", "sarif", str(FIXTURES / "activity_bad_limit.yaml")]) == 1
    log = json.loads(capsys.readouterr().out)
    assert log["version"] == "2.1.0"
    run = log["runs"][0]
    rules = [r["id"] for r in run["tool"]["driver"]["rules"]]
    (result,) = [r for r in run["results"] if r["ruleId"] == "P101"]
    assert result["level"] == "error" and rules[result["ruleIndex"]] == "P101"
    location = result["locations"][0]["physicalLocation"]
    assert location["artifactLocation"]["uri"].endswith("activity_bad_limit.yaml")
    assert location["region"]["startLine"] == 17 and location["region"]["startColumn"] == 15
    assert "iota" in result["properties"]["counterexample"]["values"]


def test_sarif_of_a_clean_network_has_no_error(capsys) -> None:
    assert main(["check", "--format", "sarif", str(FIXTURES / "turn_and_stop.yaml")]) == 0
    results = json.loads(capsys.readouterr().out)["runs"][0]["results"]
    assert all(r["level"] != "error" for r in results)
