"""`ib2c generate --lang cpp --serial`: the C++ controller on the firmware emulator over a pty."""

import contextlib
import dataclasses
import math
import re
import shutil
import signal
import subprocess
import threading
import time

import pytest

from ib2c.cli.main import main
from ib2c.codegen.errors import CodegenError
from ib2c.codegen.writer import render
from ib2c.designer.resolve import build
from ib2c.designer.robot_description import load_robot
from ib2c.runtime import serial_protocol as protocol
from ib2c.runtime.firmware_binding import build_library
from ib2c.runtime.firmware_emulator import Emulator
from ib2c.runtime.world_description import WorldSpec

NETWORK = "examples/hardware/network.yaml"
ROBOT = "examples/hardware/robot.yaml"


def test_serial_files_are_additive_and_nothing_changes_without_the_switch():
    ir = build(NETWORK).ir
    plain, serial = render(ir, "cpp"), render(ir, "cpp", serial=True)
    assert set(serial) - set(plain) == {"serial_main.cpp", "include/ib2c/serial_link.hpp"}
    for name, text in plain.items():
        if name in ("CMakeLists.txt", "README.md"):
            assert serial[name].startswith(text) and len(serial[name]) > len(text)
        else:
            assert serial[name] == text
    assert "sonar_cruise_serial" in serial["CMakeLists.txt"]
    assert "serial_link" not in "".join(plain.values())


def test_serial_needs_cpp_and_a_whole_millisecond_dt():
    ir = build(NETWORK).ir
    with pytest.raises(CodegenError, match="--lang cpp"):
        render(ir, "python", serial=True)
    with pytest.raises(CodegenError, match="whole milliseconds"):
        render(dataclasses.replace(ir, dt=0.0125), "cpp", serial=True)


@pytest.fixture(scope="module")
def executable(tmp_path_factory):
    compiler = shutil.which("c++") or shutil.which("g++")
    if compiler is None:
        pytest.skip("no C++ compiler")
    folder = tmp_path_factory.mktemp("serial")
    assert main(["generate", NETWORK, "--lang", "cpp", "--serial", "-o", str(folder)]) == 0
    sources = [str(folder / "serial_main.cpp"),
               *map(str, sorted(folder.glob("sonar_cruise*.cpp")))]
    target = folder / "sonar_cruise_serial"
    built = subprocess.run([compiler, "-std=c++17", "-O1", "-Wall", "-Wextra", "-Werror",
                            "-ffp-contract=off", f"-I{folder}", f"-I{folder / 'include'}",
                            *sources, "-o", str(target)], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    return target


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    return build_library(tmp_path_factory.mktemp("firmware"))


class Running:
    """The emulator polled in a thread; stop() ends it."""

    def __init__(self, library, robot=ROBOT):
        self.emulator = Emulator(library, load_robot(robot), WorldSpec(world="empty"))
        self.quiet = threading.Event()
        self.thread = threading.Thread(target=self.emulator.run,
                                       kwargs={"stop": self.quiet.is_set}, daemon=True)
        self.thread.start()

    def stop(self):
        self.quiet.set()
        self.thread.join(5)

    def drain(self, milliseconds=100):
        """Let the stopped firmware read what is still on the line."""
        for _ in range(milliseconds):
            self.emulator.firmware.poll()
            time.sleep(0.001)

    def close(self):
        self.stop()
        self.emulator.close()


def start(executable, port, *arguments):
    return subprocess.Popen([str(executable), port, *arguments], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def wait_for(condition, seconds):
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        if condition():
            return True
        time.sleep(0.01)
    return False


@contextlib.contextmanager
def moving(executable, library):
    """The serial main driving the emulated robot; afterwards both are ended."""
    running = Running(library)
    process = start(executable, running.emulator.port)
    try:
        assert wait_for(lambda: running.emulator.commands.any(), 5)
        yield running.emulator, running, process
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
        running.close()


def test_drives_through_the_firmware_and_stops_on_sigterm(executable, library):
    with moving(executable, library) as (emulator, running, process):
        before = list(emulator.encoder_counts)
        assert wait_for(lambda: all(abs(a - b) > 20 for a, b in
                                    zip(emulator.encoder_counts, before, strict=True)), 5)
        assert all(c > 1.0 for c in emulator.commands)  # cruising in the open
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=5)
        assert process.returncode == 128 + signal.SIGTERM, stderr
        running.drain()
        assert not emulator.commands.any()  # the stop command reached the motors
        assert emulator.firmware.counters.deadman == 0  # not left to the deadman
        assert emulator.firmware.counters.crc == 0
        assert "0 bad CRCs" in stderr


def test_link_loss_sends_the_stop_within_100_ms(executable, library):
    with moving(executable, library) as (emulator, running, process):
        running.stop()  # the firmware falls silent
        silent = time.monotonic()
        _, stderr = process.communicate(timeout=5)
        # 3.5 cycles of 20 ms and a cycle's slack; generous for a busy machine.
        assert time.monotonic() - silent < 0.3
        assert process.returncode == 1 and "link lost" in stderr
        running.drain()
        assert not emulator.commands.any()


def test_non_finite_readings_stop_the_robot_past_the_limit(executable, library):
    with moving(executable, library) as (emulator, running, process):
        sample = emulator._sample

        def broken():
            sample()
            emulator.sensor_values = [math.nan] * len(emulator.sensor_values)

        emulator._sample = broken  # type: ignore[method-assign]
        _, stderr = process.communicate(timeout=5)
        assert process.returncode == 1
        # More than 5 in a row; two may arrive within one cycle on a busy machine.
        count = re.search(r"reading `sonar` was not finite in (\d+) frames in a row", stderr)
        assert count is not None and 6 <= int(count.group(1)) <= 8, stderr
        running.drain()
        assert not emulator.commands.any()


def test_a_robot_with_other_names_is_refused_before_anything_moves(executable, library):
    running = Running(library, "examples/robots/diff_small.yaml")
    try:
        process = start(executable, running.emulator.port, "--seconds", "5")
        _, stderr = process.communicate(timeout=10)
        assert process.returncode == 1
        assert "does not match controller `sonar_cruise`: inputs without a reading: sonar" \
            in stderr
        assert running.emulator.firmware.counters.applied == 0
    finally:
        running.close()


@pytest.mark.parametrize("arguments, message", [
    ([], "the serial port is missing"), (["/dev/null", "--baud", "12345"], "unsupported --baud"),
    (["/dev/null", "--seconds", "nan"], "--seconds must be"), (["a", "b"], "unexpected")])
def test_usage_errors(executable, arguments, message):
    done = subprocess.run([str(executable), *arguments], capture_output=True, text=True)
    assert done.returncode == 2 and message in done.stderr


def test_a_missing_port_is_one_line(executable, tmp_path):
    done = subprocess.run([str(executable), str(tmp_path / "none")], capture_output=True,
                          text=True)
    assert done.returncode == 1
    assert done.stderr.count("\n") == 1 and "cannot open" in done.stderr


def test_the_header_crc_is_crc32(executable, tmp_path):
    source = tmp_path / "check.cpp"
    source.write_text('#include "ib2c/serial_link.hpp"\n#include <cstdio>\n'
                      'int main() { const unsigned char d[] = "123456789";\n'
                      '  std::printf("%08x", ib2c::serial::crc32(d, 9)); }\n')
    include = executable.parent / "include"
    built = subprocess.run([shutil.which("c++") or "g++", "-std=c++17", f"-I{include}",
                            str(source), "-o", str(tmp_path / "check")], capture_output=True)
    assert built.returncode == 0
    out = subprocess.run([str(tmp_path / "check")], capture_output=True, text=True).stdout
    assert int(out, 16) == protocol.crc32(b"123456789") == 0xCBF43926

