"""The schemas in schemas/ are those `ib2c schema` prints, and accept the example files."""

from __future__ import annotations

import json
from pathlib import Path

import jsonschema
import pytest

from ib2c.designer.yaml_source import read_file
from ib2c.schemas import SCHEMA_IDS, schema

ROOT = Path(__file__).resolve().parent.parent
FILES = {"network": sorted(ROOT.glob("examples/*/network.yaml")),
         "robot": sorted(ROOT.glob("examples/robots/*.yaml")) + [ROOT / "examples" / "hardware"
                                                                  / "robot.yaml"],
         "world": sorted(ROOT.glob("examples/worlds/*.yaml")),
         "sweep": sorted(ROOT.glob("examples/sweeps/*.yaml"))}


@pytest.mark.parametrize("kind", sorted(SCHEMA_IDS))
def test_published_schema_is_current_and_valid(kind):
    published = json.loads((ROOT / "schemas" / f"{kind}.schema.json").read_text("utf-8"))
    assert published == schema(kind), f"regenerate: ib2c schema --kind {kind} -o schemas/…"
    assert published["$id"] == SCHEMA_IDS[kind]
    jsonschema.Draft202012Validator.check_schema(published)


@pytest.mark.parametrize("kind", sorted(FILES))
def test_examples_validate_and_a_typo_does_not(kind):
    validator = jsonschema.Draft202012Validator(schema(kind))
    assert FILES[kind]
    for path in FILES[kind]:
        document = read_file(path).root.plain()
        assert [e.message for e in validator.iter_errors(document)] == [], path
        document["ib2c_typo"] = 1
        assert list(validator.iter_errors(document)), path
