"""Generated random networks are valid: they resolve and pass every design rule without error."""

from __future__ import annotations

import pytest

from ib2c.designer.check import check_network
from tests.network_generator import write_network


@pytest.mark.parametrize(("profile", "behaviours", "seed", "groups"), [
    ("typical", 30, 1, False), ("typical", 60, 2, True), ("heavy", 30, 3, False),
    ("heavy", 60, 4, True)])
def test_generated_networks_check_without_errors(tmp_path, profile, behaviours, seed, groups):
    path = write_network(tmp_path, behaviours, seed, groups=groups, profile=profile)
    result = check_network(path)
    assert result.ir is not None
    assert not result.errors, [f"{d.code} {d.location} {d.message}" for d in result.errors]
