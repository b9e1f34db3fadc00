"""The slim install: the designer, checker and code generators run without the extras.

A subprocess blocks every module of the `sim` and `hardware` extras (as if they were not
installed) and runs the commands that must not need them; the command that does need them
names the extra to install. The generated Python controller of every example imports none
of scipy, z3, pybullet, pymunk or matplotlib, and numpy only through skills that compute on
arrays (scans, filters' matrices, maps).
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from ib2c import __version__
from ib2c.cli.main import EXTRAS

ROOT = Path(__file__).resolve().parent.parent
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
HEAVY = ("numpy", "scipy", "z3", "pybullet", "pymunk", "matplotlib")


def _without_extras(code: str) -> subprocess.CompletedProcess:
    """Run `code` in a fresh interpreter where no module of an extra can be imported."""
    blocked = "import sys\n" + "".join(f"sys.modules[{name!r}] = None\n" for name in EXTRAS)
    return subprocess.run([sys.executable, "-c", blocked + code], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)


def test_core_dependencies_leave_simulation_and_hardware_to_extras():
    core = {requirement.split(">")[0].split("=")[0] for requirement in PYPROJECT["dependencies"]}
    extras = PYPROJECT["optional-dependencies"]
    assert {"pymunk", "pybullet", "matplotlib", "mcap"} <= set(
        r.split(">")[0] for r in extras["sim"])
    assert {"pyserial"} <= set(r.split(">")[0] for r in extras["hardware"])
    assert not core & {"pymunk", "pybullet", "matplotlib", "mcap", "pyserial", "pillow",
                       "aiohttp", "cobs", "tqdm"}


def test_version_is_printed(capsys):
    from ib2c.cli.main import main

    with pytest.raises(SystemExit):
        main(["--version"])
    assert capsys.readouterr().out.strip() == f"ib2c {__version__}"
    assert f"## {__version__}" in (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")


def test_check_and_generate_run_without_the_extras(tmp_path):
    network = "examples/05_flagship_explorer/network.yaml"
    result = _without_extras(
        "from ib2c.cli.main import main\n"
        f"assert main(['check', {network!r}]) == 0\n"
        f"assert main(['generate', {network!r}, '--lang', 'python', '-o', "
        f"{str(tmp_path / 'py')!r}]) == 0\n"
        f"assert main(['generate', {network!r}, '--lang', 'cpp', '-o', "
        f"{str(tmp_path / 'cpp')!r}]) == 0\n")
    assert result.returncode == 0, result.stderr


def test_sim_without_the_extra_names_it():
    result = _without_extras(
        "from ib2c.cli.main import main\n"
        "raise SystemExit(main(['sim', 'examples/01_turn_and_stop/network.yaml', '--robot', "
        "'examples/robots/diff_small.yaml', '--seconds', '0.1']))\n")
    assert result.returncode == 2
    assert result.stderr.strip().endswith("pip install 'ib2c[sim]'")
    assert "Traceback" not in result.stderr


# Library modules whose per-cycle path computes on numpy arrays: the general filters' matrices,
# scan correlation and the potential field. Every other skill module a controller imports (the
# scan clearances, the pose EKF, the occupancy grid and sector map, the grid planner, the
# frontier explorer, the scan matcher, FastSLAM, every drive's kinematics, scalar sensing, the
# path tracker) must leave numpy unloaded.
ARRAY_SKILL_MODULES = ("localization.skills_filters", "slam.skills_scan_correlation",
                       "navigation.skills_field")
EXAMPLES = sorted(p.parent.name for p in (ROOT / "examples").glob("*/network.yaml"))


@pytest.mark.parametrize("example", EXAMPLES)
def test_generated_python_controller_imports_nothing_heavy(tmp_path, example):
    from ib2c.cli.main import main

    assert main(["generate", str(ROOT / "examples" / example / "network.yaml"), "--lang",
                 "python", "-o", str(tmp_path)]) == 0
    (path,) = tmp_path.glob("*.py")
    result = subprocess.run(
        [sys.executable, "-c", f"import json, sys; import {path.stem}; "
         "print(json.dumps(sorted({m.split('.')[0] for m in sys.modules})))"],
        cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    loaded = set(json.loads(result.stdout))
    assert path.stem in loaded
    skills = re.findall(r"^from ib2c\.library\.([\w.]+) import", path.read_text(), re.MULTILINE)
    arrays = [m for m in skills if m.startswith(ARRAY_SKILL_MODULES)]
    assert loaded & set(HEAVY) == ({"numpy"} if arrays else set()), (arrays, skills)


# The examples whose controllers compute on lists only, run with numpy unimportable: a skill
# that imported it when first stepped, planning or choosing (not at the module's import) fails.
LIST_ONLY = ("05_flagship_explorer", "06_mapping_explorer", "07_scan_matching",
             "08_planned_explorer", "09_fastslam", "16_ackermann_parking", "19_explorer")
_RUN_WITHOUT_NUMPY = """
import random, sys
for name in {heavy!r}:
    sys.modules[name] = None
import {module} as controller
rng = random.Random(5)
machine = controller.Controller()
for cycle in range(120):
    # ranges of a room 1-3 m around, some without echo; odometry-like scalars near 0
    machine.step_values([rng.choice([rng.uniform(0.3, 3.0), float("inf")])
                         if name.startswith("laser") else rng.uniform(-0.05, 0.05)
                         for name in controller.INPUT_COLUMNS])
print(len(machine.row()))
"""


@pytest.mark.parametrize("example", LIST_ONLY)
def test_list_only_controllers_run_without_numpy(tmp_path, example):
    from ib2c.cli.main import main

    assert main(["generate", str(ROOT / "examples" / example / "network.yaml"), "--lang",
                 "python", "-o", str(tmp_path), "-q"]) == 0
    (path,) = tmp_path.glob("*.py")
    result = subprocess.run(
        [sys.executable, "-c", _RUN_WITHOUT_NUMPY.format(heavy=HEAVY, module=path.stem)],
        cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert int(result.stdout) > 0
