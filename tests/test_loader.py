"""Loading: schema errors at file:line:column, suggestions, and hostile input without tracebacks."""

from __future__ import annotations

import pytest

from ib2c.designer.check import check_network
from ib2c.designer.yaml_source import MAX_FILE_BYTES
from tests.helpers import HEADER, check_text, codes, write

GOOD_BEHAVIOUR = """
behaviours:
  b:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
"""


def one(result, code):
    found = [d for d in result.diagnostics if d.code == code]
    assert found, [f"{d.code} {d.location} {d.message}" for d in result.diagnostics]
    return found[0]


def test_unknown_key_is_positioned_with_suggestion(tmp_path):
    result = check_text(tmp_path, HEADER + """
behaviours:
  b:
    stimulation: 1
    outputs: {v: 0}
    rateing: 0
    activity: iota
""")
    d = one(result, "E102")
    assert (d.line, d.column) == (8, 5)
    assert d.hint == "did you mean `rating`?"


def test_unknown_top_level_key(tmp_path):
    d = one(check_text(tmp_path, HEADER + "behavours: {}\n"), "E102")
    assert (d.line, d.column, d.hint) == (3, 1, "did you mean `behaviours`?")


def test_missing_key_points_at_owner(tmp_path):
    d = one(check_text(tmp_path, HEADER + """
behaviours:
  b:
    outputs: {v: 0}
    rating: 0
    activity: iota
"""), "E104")
    assert (d.line, d.column) == (5, 3) and "stimulation" in d.message


def test_missing_version(tmp_path):
    d = one(check_text(tmp_path, "network: t\n"), "E104")
    assert "version" in d.message and d.hint == "start the file with `ib2c: 1`"


def test_bad_version(tmp_path):
    d = one(check_text(tmp_path, "ib2c: 2\nnetwork: t\n"), "E105")
    assert (d.line, d.column) == (1, 7)


def test_wrong_type(tmp_path):
    d = one(check_text(tmp_path, HEADER + "dt: fast\n"), "E103")
    assert (d.line, d.column) == (3, 5)


def test_invalid_fusion_mode(tmp_path):
    result = check_text(tmp_path, HEADER + GOOD_BEHAVOUR_FUSION)
    d = one(result, "E106")
    assert d.line == 12


GOOD_BEHAVOUR_FUSION = GOOD_BEHAVIOUR + """
  f:
    fusion: minimum
    channels: [b]
    fuse: [v]
    stimulation: 1
"""


def test_key_of_another_form(tmp_path):
    d = one(check_text(tmp_path, HEADER + GOOD_BEHAVIOUR + """
  f:
    fusion: maximum
    channels: [b]
    fuse: [v]
    rating: 0
    stimulation: 1
"""), "E102")
    assert d.line == 15 and "fusion behaviour" in d.message


def test_duplicate_key(tmp_path):
    d = one(check_text(tmp_path, HEADER + "dt: 0.1\ndt: 0.2\n"), "E107")
    assert (d.line, d.hint) == (4, "first defined at line 3")


def test_yaml_syntax_error(tmp_path):
    d = one(check_text(tmp_path, HEADER + "behaviours: {b: [\n"), "E101")
    assert d.line >= 3


def test_identifier_names(tmp_path):
    d = one(check_text(tmp_path, HEADER + "inputs:\n  9lives: {unit: m}\n"), "E106")
    assert (d.line, d.column) == (4, 3)


def test_expression_with_commas_in_flow_mapping(tmp_path):
    result = check_text(tmp_path, HEADER + """
inputs: {e: {range: [-1, 1]}}
behaviours:
  b:
    stimulation: 1
    inputs: {e: e}
    outputs: {w: clamp(2 * e, -1.5, 1.5), u: max(e, 0)}
    rating: 0
    activity: iota
""")
    assert not result.errors
    expressions = dict(result.ir.node("b").outputs)
    assert expressions["w"].text == "clamp(2 * e, -1.5, 1.5)"
    assert expressions["u"].text == "max(e, 0)"
    # Read as before, but not plain YAML: a warning at each, with the fix.
    warnings = [(d.code, d.severity.value, d.line, d.column) for d in result.diagnostics
                if d.code == "E109"]
    line = next(k for k, text in enumerate(result.sources[str(tmp_path / "net.yaml")], 1)
                if "outputs: {w:" in text)
    assert warnings == [("E109", "warning", line, 18), ("E109", "warning", line, 46)]


def test_expression_error_column_inside_text(tmp_path):
    d = one(check_text(tmp_path, HEADER + """
behaviours:
  b:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota * speeed
"""), "E206")
    assert (d.line, d.column) == (9, 22)


@pytest.mark.parametrize("content", [b"", b"\n\n# only a comment\n", b"   \n"])
def test_empty_files(tmp_path, content):
    path = tmp_path / "empty.yaml"
    path.write_bytes(content)
    d = one(check_network(path), "E100")
    assert "empty" in d.message


def test_binary_garbage(tmp_path):
    path = tmp_path / "garbage.yaml"
    path.write_bytes(bytes(range(256)) * 8)
    assert check_network(path).errors[0].code == "E100"


def test_non_utf8(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(HEADER.encode() + "doc: caf\xe9\n".encode("latin-1"))
    d = one(check_network(path), "E100")
    assert (d.line, d.column) == (3, 9)


def test_huge_file(tmp_path):
    path = tmp_path / "huge.yaml"
    with path.open("wb") as stream:
        stream.write(HEADER.encode())
        stream.truncate(50 * 1024 * 1024)
    assert path.stat().st_size > MAX_FILE_BYTES
    d = one(check_network(path), "E100")
    assert "MB" in d.message


def test_yaml_bomb(tmp_path):
    levels = ["a0: &a0 [x, x, x, x, x, x, x, x, x, x]"]
    for k in range(1, 10):
        levels.append(f"a{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * 10) + "]")
    path = write(tmp_path, "bomb.yaml", HEADER + "\n".join(levels) + "\n")
    d = one(check_network(path), "E108")
    assert "alias" in d.hint


def test_recursive_alias(tmp_path):
    path = write(tmp_path, "rec.yaml", HEADER + "doc: &x [*x]\n")
    assert one(check_network(path), "E108")


def test_deep_nesting(tmp_path):
    path = write(tmp_path, "deep.yaml", HEADER + "doc: " + "[" * 5000 + "]" * 5000 + "\n")
    assert check_network(path).errors[0].code in ("E108", "E101")


def test_missing_group_file(tmp_path):
    result = check_text(tmp_path, HEADER + """
behaviours:
  g:
    group: nowhere/safety.yaml
    stimulation: 1
""")
    d = one(result, "E303")
    assert (d.line, d.column) == (6, 12)


def test_group_including_itself(tmp_path):
    write(tmp_path, "loop.yaml", HEADER + """
behaviours:
  again:
    group: loop.yaml
    stimulation: group
interface: {characteristic: again}
""")
    result = check_text(tmp_path, HEADER + """
behaviours:
  g:
    group: loop.yaml
    stimulation: 1
""")
    d = one(result, "E304")
    assert "includes itself" in d.message and d.file.endswith("loop.yaml")


def test_directory_instead_of_file(tmp_path):
    assert check_network(tmp_path).errors[0].code == "E100"


def test_codes_helper_sorted(tmp_path):
    result = check_text(tmp_path, HEADER + "dt: x\nbogus: 1\n")
    assert codes(result) == [("E103", 3), ("E102", 4)]
