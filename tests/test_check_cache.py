"""A network proved free of errors skips its proofs next time, and only while nothing changed."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

import ib2c
import ib2c.designer.check as check_module
from ib2c.designer.check import check_network
from ib2c.designer.check_cache import CheckCache

FIXTURES = Path("tests/fixtures")


@pytest.fixture
def proofs(monkeypatch) -> list[str]:
    """The names of the networks whose rules ran, one entry per run."""
    ran: list[str] = []
    rules = check_module.run_checks

    def counted(context):
        ran.append(context.ir.name)
        return rules(context)

    monkeypatch.setattr(check_module, "run_checks", counted)
    return ran


@pytest.fixture
def network(tmp_path) -> Path:
    path = tmp_path / "net.yaml"
    shutil.copy(FIXTURES / "turn_and_stop.yaml", path)
    return path


def test_a_second_check_of_the_same_network_skips_the_proofs(tmp_path, network, proofs):
    cache = CheckCache(tmp_path / "cache")
    first = check_network(network, cache=cache)
    second = check_network(network, cache=cache)
    assert proofs == ["turn_and_stop"]
    assert not first.errors and not second.errors
    assert second.ir is not None and second.ir.trace_columns() == first.ir.trace_columns()


def test_without_a_cache_the_rules_always_run(tmp_path, network, proofs):
    cache = CheckCache(tmp_path / "cache")
    check_network(network, cache=cache)
    check_network(network)  # what `ib2c check` does
    assert len(proofs) == 2


def test_an_edited_network_is_proved_again(tmp_path, network, proofs):
    cache = CheckCache(tmp_path / "cache")
    check_network(network, cache=cache)
    network.write_text(network.read_text().replace("beta_max: 0.8", "beta_max: 0.7"))
    check_network(network, cache=cache)
    assert len(proofs) == 2


def test_an_edited_robot_file_is_proved_again(tmp_path, proofs):
    folder = tmp_path / "net"
    shutil.copytree("examples/05_flagship_explorer", folder)
    shutil.copy("examples/robots/diff_explorer.yaml", tmp_path / "robot.yaml")
    cache = CheckCache(tmp_path / "cache")
    robot = tmp_path / "robot.yaml"
    check_network(folder / "network.yaml", robot=robot, cache=cache)
    check_network(folder / "network.yaml", robot=robot, cache=cache)
    robot.write_text(robot.read_text() + "\n# edited\n")
    check_network(folder / "network.yaml", robot=robot, cache=cache)
    assert len(proofs) == 2


def test_another_version_of_ib2c_proves_again(tmp_path, network, proofs, monkeypatch):
    cache = CheckCache(tmp_path / "cache")
    check_network(network, cache=cache)
    monkeypatch.setattr(ib2c, "__version__", ib2c.__version__ + ".1")
    check_network(network, cache=cache)
    assert len(proofs) == 2


def test_a_network_with_errors_is_never_kept(tmp_path, proofs):
    cache = CheckCache(tmp_path / "cache")
    for _ in range(2):
        result = check_network(FIXTURES / "stimulation_bad_rating.yaml", cache=cache)
        assert [d.code for d in result.errors] == ["P501"]
    assert len(proofs) == 2
    assert not (tmp_path / "cache").exists() or not any((tmp_path / "cache").iterdir())


@pytest.mark.parametrize("damage", [b"", b"garbage", b"\xff\xfe not text"])
def test_a_damaged_entry_is_proved_again_and_mended(tmp_path, network, proofs, damage):
    cache = CheckCache(tmp_path / "cache")
    check_network(network, cache=cache)
    (entry,) = (tmp_path / "cache").iterdir()
    entry.write_bytes(damage)
    check_network(network, cache=cache)
    check_network(network, cache=cache)
    assert len(proofs) == 2


def test_a_cache_that_cannot_be_written_proves_every_time(tmp_path, network, proofs):
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    cache = CheckCache(blocked / "checks")
    for _ in range(2):
        assert not check_network(network, cache=cache).errors
    assert len(proofs) == 2


def test_no_temporary_file_is_left_behind(tmp_path, network):
    cache = CheckCache(tmp_path / "cache")
    check_network(network, cache=cache)
    names = [p.name for p in (tmp_path / "cache").iterdir()]
    assert len(names) == 1 and not names[0].startswith(".")
