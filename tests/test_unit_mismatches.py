"""Units carried through expressions and fusions: an angle handed to a distance is an E208.

Each test starts from the clean turn-and-stop network, makes one unit mistake and finds the
E208 at the place where the units meet, a note at the declaration of the unit that disagrees
and a hint that names the fix.
"""

from __future__ import annotations

from pathlib import Path

from ib2c.designer.check import check_network
from tests.test_messages import TURN_AND_STOP, _line_of

ROT = "      rot: clamp(beta / beta_max, -1, 1)\n"


def _network(tmp_path: Path, *replacements: tuple[str, str]) -> Path:
    text = TURN_AND_STOP.read_text(encoding="utf-8")
    for old, new in replacements:
        assert old in text
        text = text.replace(old, new, 1)
    path = tmp_path / "network.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _unit_errors(path: Path):
    diagnostics = check_network(path).diagnostics
    assert all(d.code == "E208" for d in diagnostics if d.is_error), diagnostics
    return [d for d in diagnostics if d.code == "E208"]


def _notes(diagnostic) -> list[tuple[int, str]]:
    return [(line, text) for _, line, _, text in diagnostic.related]


def test_an_angle_computed_into_a_distance_output_is_caught(tmp_path):
    path = _network(tmp_path, (ROT, ROT + "      gap: beta\n"),
                    ("  rot: {from: fuse_rot.rot}", "  rot: {from: fuse_rot.rot}\n"
                     "  gap: {from: turn_to_target.gap, unit: m}"))
    (error,) = _unit_errors(path)
    assert (error.line, error.is_error) == (_line_of(path, "gap: {from:"), True)
    assert "[rad]" in error.message and "expects [m]" in error.message
    assert _notes(error) == [(_line_of(path, "gap: beta"),
                              "`turn_to_target.gap` is computed in [rad] here")]
    assert "convert `turn_to_target.gap` into [m]" in error.hint


def test_a_rate_keeps_its_angle(tmp_path):
    path = _network(tmp_path, (ROT, ROT + "      w: beta / dt\n"),
                    ("  rot: {from: fuse_rot.rot}", "  rot: {from: fuse_rot.rot}\n"
                     "  w: {from: turn_to_target.w, unit: m/s}"))
    (error,) = _unit_errors(path)
    assert "is in [rad/s] but network output `w` expects [m/s]" in error.message
    # Declared as what it is, the same output is clean.
    fixed = _network(tmp_path, (ROT, ROT + "      w: beta / dt\n"),
                     ("  rot: {from: fuse_rot.rot}", "  rot: {from: fuse_rot.rot}\n"
                      "  w: {from: turn_to_target.w, unit: 1/s}"))
    assert _unit_errors(fixed) == []


def test_a_sine_of_a_distance_points_at_the_distance(tmp_path):
    path = _network(tmp_path, ("rating: ramp(d, d_slow, d_stop)", "rating: ramp(sin(d), 0, 1)"))
    (error,) = _unit_errors(path)
    line = _line_of(path, "sin(d)")
    column = path.read_text().splitlines()[line - 1].index("sin(d)") + 1
    assert (error.line, error.column, error.length) == (line, column, len("sin(d)"))
    assert error.message == "unit mismatch: `sin(d)` takes an angle, not [m]"
    assert _notes(error) == [(_line_of(path, "distance: {unit: m"),
                              "`distance` is declared in [m] here")]
    assert "[rad]" in error.hint
    scaled = _network(tmp_path, ("rating: ramp(d, d_slow, d_stop)",
                                 "rating: ramp(sin(d / 4), 0, 1)"))
    assert _unit_errors(scaled) == []  # the literal reads as 4 m/rad


def test_params_that_disagree_are_each_noted(tmp_path):
    path = _network(tmp_path, ("params: {d_stop: 0.3, d_slow: 1.0}",
                               "params: {d_stop: {value: 0.3, unit: rad}, "
                               "d_slow: {value: 1.0, unit: m}}"))
    (error,) = _unit_errors(path)
    assert "mixes [m] and [rad]" in error.message
    line = _line_of(path, "d_stop: {value")
    assert sorted(_notes(error)) == sorted([
        (_line_of(path, "distance: {unit: m"), "`distance` is declared in [m] here"),
        (line, "`d_slow` is declared in [m] here"), (line, "`d_stop` is declared in [rad] here")])


def test_a_fusion_of_an_angle_and_a_distance_is_caught_at_its_channel(tmp_path):
    path = _network(tmp_path, (ROT, "      rot: beta\n"),
                    ("    outputs: {rot: 0}", "    inputs: {d: distance}\n    outputs: {rot: d}"))
    (error,) = _unit_errors(path)
    assert error.line == _line_of(path, "channels: [turn_to_target, hold_heading]")
    assert error.message == ("unit mismatch: `fuse_rot` fuses `rot` in [rad] from "
                             "`turn_to_target` and in [m] from `hold_heading`")
    assert _notes(error) == [
        (_line_of(path, "rot: beta"), "`turn_to_target.rot` is computed in [rad] here"),
        (_line_of(path, "outputs: {rot: d}"), "`hold_heading.rot` is computed in [m] here")]


def test_a_fused_angle_reaching_a_distance_names_the_channel_that_computes_it(tmp_path):
    path = _network(tmp_path, (ROT, "      rot: beta\n"),
                    ("  rot: {from: fuse_rot.rot}", "  rot: {from: fuse_rot.rot, unit: m}"))
    (error,) = _unit_errors(path)
    assert "`fuse_rot.rot` is in [rad] but network output `rot` expects [m]" in error.message
    assert _notes(error) == [(_line_of(path, "rot: beta"),
                              "`turn_to_target.rot` is computed in [rad] here")]
    assert "convert `turn_to_target.rot` into [m]" in error.hint
    # An angle in rad agrees with a pure number, as in SI.
    pure = _network(tmp_path, (ROT, "      rot: beta\n"),
                    ("  rot: {from: fuse_rot.rot}", "  rot: {from: fuse_rot.rot, unit: \"1\"}"))
    assert _unit_errors(pure) == []
