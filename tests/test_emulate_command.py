"""`ib2c emulate` and the firmware sources as package data of `ib2c.firmware`."""

import fnmatch
import os
import signal
import subprocess
import sys
import tomllib
from pathlib import Path

from ib2c import firmware
from ib2c.runtime.firmware_binding import SOURCE

ROBOT = "examples/hardware/robot.yaml"


def test_the_firmware_sources_are_package_data():
    assert SOURCE == Path(firmware.__file__).resolve().parent
    project = tomllib.loads(Path("pyproject.toml").read_text(encoding="utf-8"))
    setup = project["tool"]["setuptools"]
    assert setup["package-dir"]["ib2c.firmware"] == "firmware"
    assert "ib2c.firmware" in setup["packages"]
    patterns = setup["package-data"]["ib2c.firmware"]
    for name in ("ib2c_firmware.c", "ib2c_firmware.h"):
        assert (SOURCE / name).is_file()
        assert any(fnmatch.fnmatch(name, pattern) for pattern in patterns)


def test_emulate_prints_the_port_and_ends_cleanly_on_sigterm(tmp_path):
    report = tmp_path / "report.json"
    process = subprocess.Popen(
        [sys.executable, "-m", "ib2c.cli.main", "emulate", ROBOT, "--report", str(report),
         "--build", str(tmp_path / "build")], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        text=True, env={**os.environ, "PYTHONUNBUFFERED": "1"})
    line = process.stdout.readline()
    assert line.startswith("port /dev/")
    assert os.path.exists(line.split()[1])
    process.send_signal(signal.SIGTERM)
    _, stderr = process.communicate(timeout=20)
    assert process.returncode == 0, stderr
    assert '"collisions": 0' in report.read_text()


def test_emulate_refuses_bad_arguments_in_one_line(tmp_path, capsys):
    from ib2c.cli.main import main

    assert main(["emulate", ROBOT, "--period", "0"]) == 2
    assert main(["emulate", str(tmp_path / "none.yaml")]) == 1
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 2 and all(line.startswith("ib2c: ") for line in lines)
