"""Plain YAML: every file of the tree is read alike by any YAML tool, and `ib2c fmt` converts."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest
from ruamel.yaml import YAML

from ib2c.cli.main import main
from ib2c.designer.yaml_source import parse_text, read_file

ROOT = Path(__file__).resolve().parent.parent
OLD_FORM = """\
ib2c: 1
network: n
inputs: {e: {range: [-1, 1]}}   # an error signal
behaviours:
  b:
    stimulation: 1
    inputs: {e: e}
    outputs: {w: clamp(2 * e, -1.5, 1.5), u: max(e, 0)}  # two of them
    rating: 0
    activity: iota
"""


def _tracked(pattern: str) -> list[Path]:
    names = subprocess.run(["git", "ls-files", pattern], cwd=ROOT, capture_output=True,
                           text=True, check=True).stdout.split()
    return [ROOT / name for name in names]


def test_every_yaml_file_of_the_tree_is_plain_yaml():
    files = _tracked("*.yaml")
    assert len(files) > 20
    dialect = []
    for path in files:
        try:
            document = read_file(path)
        except Exception:  # noqa: BLE001 - deliberately broken fixtures of the hostile tests
            continue
        if document.rejoined:
            dialect.append(str(path.relative_to(ROOT)))
    assert dialect == [], "run ib2c fmt on these"


def test_every_yaml_block_of_the_docs_is_plain_yaml():
    dialect = []
    for path in _tracked("*.md"):
        for block in re.findall(r"```yaml\n(.*?)```", path.read_text(encoding="utf-8"), re.S):
            try:
                document = parse_text(block, str(path))
            except Exception:  # noqa: BLE001 - fragments that are not whole documents
                continue
            if document.rejoined:
                dialect.append(str(path.relative_to(ROOT)))
    assert dialect == []


def test_fmt_quotes_the_expressions_and_keeps_everything_else(tmp_path, capsys):
    path = tmp_path / "n.yaml"
    path.write_text(OLD_FORM)
    assert main(["fmt", "--check", str(path)]) == 1
    assert path.read_text() == OLD_FORM
    assert main(["fmt", str(path)]) == 0
    assert "2 expressions quoted" in capsys.readouterr().out
    text = path.read_text()
    assert text == OLD_FORM.replace("clamp(2 * e, -1.5, 1.5)", '"clamp(2 * e, -1.5, 1.5)"') \
        .replace("max(e, 0)}", '"max(e, 0)"}')
    # Any YAML tool now reads what the designer reads.
    other = YAML(typ="safe").load(text)
    assert other["behaviours"]["b"]["outputs"] == {"w": "clamp(2 * e, -1.5, 1.5)",
                                                   "u": "max(e, 0)"}
    assert read_file(path).root.plain() == other
    assert main(["fmt", "--check", str(path)]) == 0
    assert main(["check", str(path)]) == 0


def test_old_form_reads_differently_elsewhere_which_is_why_it_warns():
    other = YAML(typ="safe").load(OLD_FORM)
    assert other["behaviours"]["b"]["outputs"]["w"] == "clamp(2 * e"


@pytest.mark.parametrize("bad", ["missing.yaml"])
def test_fmt_of_a_missing_file_is_a_usage_error(tmp_path, bad, capsys):
    assert main(["fmt", str(tmp_path / bad)]) == 2
    assert "no such file" in capsys.readouterr().err
