"""Output paths that cannot be written are a one-line usage error, never a traceback."""

from __future__ import annotations

import pytest

from ib2c.cli.main import main


@pytest.mark.parametrize("target", ["/dev/full", "folder", "plain/x", "n" * 300])
def test_schema_to_an_unwritable_path_is_a_usage_error(tmp_path, monkeypatch, capsys, target):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "folder").mkdir()
    (tmp_path / "plain").write_text("")
    assert main(["schema", "-o", target]) == 2
    error = capsys.readouterr().err
    assert error.startswith(f"ib2c: {target}: ") and error.count("\n") == 1


def test_schema_to_a_file(tmp_path):
    assert main(["schema", "-o", str(tmp_path / "schema.json")]) == 0
    assert '"title": "ib2c network"' in (tmp_path / "schema.json").read_text()
