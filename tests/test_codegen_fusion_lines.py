"""The unrolled fusion of both targets refuses channel lists of different lengths."""

from __future__ import annotations

import pytest

from ib2c.codegen.cpp_fusion import cpp_fusion_lines
from ib2c.codegen.python_fusion import fusion_lines


@pytest.mark.parametrize("lines", [fusion_lines, cpp_fusion_lines])
@pytest.mark.parametrize("mode", ["weighted_average", "weighted_sum"])
def test_a_rating_or_value_missing_for_a_channel_is_an_error(lines, mode: str) -> None:
    activities, values = ["a0", "a1"], [["u0"], ["u1"]]
    assert lines(mode, "i", activities, ["r0", "r1"], values, ["u"])
    with pytest.raises(ValueError):
        lines(mode, "i", activities, ["r0"], values, ["u"])  # r1 would be dropped
    with pytest.raises(ValueError):
        lines(mode, "i", activities, ["r0", "r1"], values[:1], ["u"])  # u1 would be dropped
