"""The exported JSON Schema accepts every valid network and rejects what the loader rejects."""

from __future__ import annotations

import jsonschema
import pytest

from ib2c.designer.language import json_schema
from ib2c.designer.yaml_source import read_file
from tests.helpers import FIXTURES

VALIDATOR = jsonschema.Draft202012Validator(json_schema())


def test_schema_is_valid_draft_2020_12():
    jsonschema.Draft202012Validator.check_schema(json_schema())


@pytest.mark.parametrize("path", sorted(FIXTURES.rglob("*.yaml")), ids=lambda p: p.name)
def test_fixtures_validate(path):
    document = read_file(path).root.plain()
    assert [e.message for e in VALIDATOR.iter_errors(document)] == []


@pytest.mark.parametrize("document", [
    {"network": "n"},
    {"ib2c": 1, "network": "n", "behaviours": {"b": {"stimulaton": 1}}},
    {"ib2c": 1, "network": "n", "behaviours": {"b": {"stimulation": [1]}}},
    {"ib2c": 1, "network": "n", "inputs": {"x": {"range": [0]}}},
    {"ib2c": 1, "network": "n", "dt": "fast"},
])
def test_schema_rejects(document):
    assert list(VALIDATOR.iter_errors(document))


def test_every_diagnostic_code_is_documented():
    from pathlib import Path

    from ib2c.designer.diagnostics import CODES

    text = (Path(__file__).parent.parent / "docs" / "diagnostics.md").read_text()
    missing = [code for code, title in CODES.items() if f"| `{code}` | {title} |" not in text]
    assert not missing
