"""A network proved free of errors skips its proofs next time, and only while nothing changed."""

from __future__ import annotations

import shutil
import subprocess
import sys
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


@pytest.fixture
def builds(monkeypatch) -> list[str]:
    """The networks built, one entry per build."""
    import ib2c.designer.resolve as resolve

    built: list[str] = []
    original = resolve.build

    def counted(path, *args, **kwargs):
        built.append(Path(path).name)
        return original(path, *args, **kwargs)

    monkeypatch.setattr(resolve, "build", counted)
    return built


def test_an_unchanged_network_is_not_built_again(tmp_path, network, proofs, builds):
    cache = CheckCache(tmp_path / "cache")
    first = check_network(network, cache=cache)
    second = check_network(network, cache=cache)
    assert builds == ["net.yaml"] and proofs == ["turn_and_stop"]
    assert second.ir is not None and first.ir is not None
    assert repr(second.ir) == repr(first.ir) and second.diagnostics == first.diagnostics


def test_an_edited_group_file_is_built_and_proved_again(tmp_path, proofs, builds):
    folder = tmp_path / "net"
    shutil.copytree("examples/03_grouped_drive", folder)
    cache = CheckCache(tmp_path / "cache")
    for _ in range(2):
        check_network(folder / "network.yaml", cache=cache)
    group = folder / "groups" / "safety.yaml"
    group.write_text(group.read_text() + "\n# edited\n")
    check_network(folder / "network.yaml", cache=cache)
    check_network(folder / "network.yaml", cache=cache)
    assert len(builds) == 2 and len(proofs) == 2


def test_an_edited_robot_file_is_built_again(tmp_path, proofs, builds):
    folder = tmp_path / "net"
    shutil.copytree("examples/05_flagship_explorer", folder)
    robot = tmp_path / "robot.yaml"
    shutil.copy("examples/robots/diff_explorer.yaml", robot)
    cache = CheckCache(tmp_path / "cache")
    for _ in range(2):
        check_network(folder / "network.yaml", robot=robot, cache=cache)
    robot.write_text(robot.read_text() + "\n# edited\n")
    check_network(folder / "network.yaml", robot=robot, cache=cache)
    assert len(builds) == 2


def test_another_working_folder_or_option_is_another_build(tmp_path, network, builds,
                                                           monkeypatch):
    cache = CheckCache(tmp_path / "cache")
    check_network(network, cache=cache)
    check_network(network, cache=cache, allow_outside=True)
    monkeypatch.chdir(tmp_path)
    check_network(network, cache=cache)
    assert len(builds) == 3


@pytest.mark.parametrize("damage", [b"", b"garbage", b"\x80\x05K\x01.",  # a pickled 1
                                    b"\x80\x05\x95\x10\x00\x00\x00\x00\x00\x00\x00\x8c\x06nosuch"])
def test_a_damaged_build_is_built_again(tmp_path, network, builds, damage):
    cache = CheckCache(tmp_path / "cache")
    check_network(network, cache=cache)
    (entry,) = (tmp_path / "cache.builds").iterdir()
    entry.write_bytes(damage)
    assert not check_network(network, cache=cache).errors
    assert not check_network(network, cache=cache).errors
    assert len(builds) == 2


def test_a_build_is_used_only_while_its_network_is_proved(tmp_path, network, proofs, builds):
    cache = CheckCache(tmp_path / "cache")
    check_network(network, cache=cache)
    (entry,) = (tmp_path / "cache").iterdir()
    entry.unlink()  # the proof forgotten: built and proved again
    check_network(network, cache=cache)
    assert len(builds) == 2 and len(proofs) == 2


def test_a_network_with_errors_keeps_no_build(tmp_path, builds):
    cache = CheckCache(tmp_path / "cache")
    for _ in range(2):
        check_network(FIXTURES / "stimulation_bad_rating.yaml", cache=cache)
    assert len(builds) == 2 and not (tmp_path / "cache.builds").exists()


def test_a_kept_build_reads_neither_the_language_nor_the_resolver_nor_z3(tmp_path):
    program = (
        "import sys\n"
        "from ib2c.designer.check import check_network\n"
        "from ib2c.designer.check_cache import CheckCache\n"
        "cache = CheckCache(__import__('pathlib').Path(sys.argv[1]))\n"
        "result = check_network('examples/05_flagship_explorer/network.yaml', cache=cache)\n"
        "assert result.ir is not None and not result.errors\n"
        "print(sorted(m for m in ('ib2c.designer.language', 'ib2c.designer.resolve',\n"
        "                         'ruamel.yaml', 'z3') if m in sys.modules))\n")
    runs = [subprocess.run([sys.executable, "-c", program, str(tmp_path / "cache")],
                           capture_output=True, text=True, check=True).stdout.strip()
            for _ in range(2)]
    # Nor z3: the IR is kept as built, without what the proofs derived on it.
    assert runs == ["['ib2c.designer.language', 'ib2c.designer.resolve', 'ruamel.yaml', 'z3']",
                    "[]"]


def test_the_cache_keeps_the_latest_builds_only(tmp_path, network, monkeypatch):
    import ib2c.designer.check_cache as check_cache

    monkeypatch.setattr(check_cache, "MOST_BUILDS", 3)
    cache = CheckCache(tmp_path / "cache")
    for k in range(5):  # five working folders: five builds
        folder = tmp_path / f"w{k}"
        folder.mkdir()
        monkeypatch.chdir(folder)
        check_network(network, cache=cache)
    assert len(list((tmp_path / "cache.builds").iterdir())) == 3
    entry = CheckCache(tmp_path / "cache").build_key(network, None, None, False, {})
    assert CheckCache(tmp_path / "cache").built(entry) is not None  # the latest is kept
