"""examples/firmware_integration: the compiled float controller on the microcontroller itself.

The example's Cortex-M4F image runs under QEMU's mps2-an386 board with its UART on a TCP
socket (and its host build on a pseudo-terminal, where no QEMU is needed); the host side is
the example's panel.py, which sends only the panel (run, param, value) and e-stops and reads
only telemetry. Every telemetry row's outputs equal the interpreter's for the row's inputs and
params within FLOAT_TOLERANCE; the host falling silent stops the motors by the firmware's
deadman; a host e-stop stops them and stays latched while the host keeps saying run; a NaN
output of the controller stops them and latches an e-stop sent to the host.
"""

from __future__ import annotations

import importlib.util
import shutil
import socket
import subprocess
import sys
from contextlib import contextmanager
from pathlib import Path

import pytest

from bench.embedded_targets import have_arm, have_qemu
from ib2c.codegen.writer import render, write
from ib2c.designer.execution.interpreter import Interpreter
from ib2c.runtime.serial_messages import FLAG_ESTOP, Hello, Reason, encode_hello
from ib2c.runtime.serial_protocol import COMMAND, ESTOP, HELLO, VERSION, FrameDecoder, encode_frame
from tests.test_codegen_embedded import FLOAT_TOLERANCE
from tests.test_codegen_support import ROOT, load_ir

EXAMPLE = ROOT / "examples" / "firmware_integration"
NETWORK = ROOT / "examples" / "hardware" / "network.yaml"


def _panel_module():
    spec = importlib.util.spec_from_file_location("firmware_integration_panel",
                                                  EXAMPLE / "panel.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


panel_module = _panel_module()


@pytest.fixture(scope="module")
def controller(tmp_path_factory) -> Path:
    """The generated C++ folder of examples/hardware/network.yaml."""
    directory = tmp_path_factory.mktemp("controller")
    write(render(load_ir(NETWORK), "cpp"), directory)
    return directory


def _make(target: str, controller: Path, build: Path) -> None:
    result = subprocess.run(["nice", "make", "-C", str(EXAMPLE), f"CONTROLLER={controller}",
                             f"BUILD={build}", target], capture_output=True, text=True)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]


@contextmanager
def _on_qemu(image: Path):
    """A link to the image's UART: QEMU connects to a socket of ours."""
    server = socket.create_server(("127.0.0.1", 0))
    server.settimeout(60)
    port = server.getsockname()[1]
    process = subprocess.Popen(["qemu-system-arm", "-machine", "mps2-an386", "-display", "none",
                                "-monitor", "none", "-serial", f"tcp:127.0.0.1:{port}",
                                "-kernel", str(image)], stdin=subprocess.DEVNULL,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        connection, _ = server.accept()
        link = panel_module.socket_link(connection)
        yield link
        link.close()
    finally:
        process.kill()
        process.wait()
        server.close()


@contextmanager
def _on_host(program: Path):
    """A link to the host build's pseudo-terminal."""
    process = subprocess.Popen([str(program)], stdout=subprocess.PIPE, text=True)
    try:
        line = process.stdout.readline()
        assert line.startswith("port "), line
        link = panel_module.terminal_link(line.split()[1])
        yield link
        link.close()
    finally:
        process.kill()
        process.wait()


def _scenario(panel, index_of: dict[str, int]) -> dict[str, tuple[int, int]]:
    """Drive, set a param, fall silent, come back, e-stop; the rows of every phase."""
    phases = {}

    def phase(name: str, seconds: float, commands: bool = True) -> None:
        first = len(panel.rows)
        panel.serve(seconds, commands)
        phases[name] = (first, len(panel.rows))

    panel.run = True
    phase("drive", 1.2)
    panel.set_param(index_of["rate"], 3.0)
    phase("param", 1.0)
    phase("silent", 0.8, commands=False)
    phase("back", 0.8)
    panel.estop()
    panel.run = True  # the host keeps saying run: the e-stop holds until a HELLO
    phase("estop", 0.8)
    panel.finish()
    return phases


def _check(ir, panel, phases) -> None:
    rows = panel.rows
    outputs = ir.output_columns()
    assert outputs == ("left", "right")
    interpreter = Interpreter(ir)
    keys = [p.key for p in ir.params]
    compared = 0
    for row in rows[1:]:  # the first row is from before the first cycle
        if row["param"] > 0:
            interpreter.set_param(keys[int(row["param"]) - 1], row["value"])
        interpreter.step_values([row[name] for name in ir.input_columns()])
        for name in outputs:
            want = interpreter.outputs[name]
            assert abs(row[name] - want) <= FLOAT_TOLERANCE * max(1.0, abs(want)), (row, name)
        compared += 1
        driving = int(row["state"]) & panel_module.DRIVING
        motors = [row[f"motor.{name}"] for name in outputs]
        assert motors == ([min(max(row[n], -12.0), 12.0) for n in outputs] if driving
                          else [0.0, 0.0])
    assert compared >= 150
    # the param reached the controller: cruising at 3 rad/s after the set, at 6 before
    first, last = phases["drive"]
    assert any(row["left"] == 6.0 for row in rows[first:last])
    first, last = phases["param"]
    assert rows[last - 1]["left"] == 3.0 and rows[last - 1]["value"] == 3.0

    def state(k: int) -> int:
        return int(rows[k]["state"])

    # silent host (0.8 s): the deadman (200 ms asked) stops the motors for the rest of the
    # silence, and the next command moves the robot again. Rows and commands arrive late on a
    # loaded machine (QEMU's UART takes a byte per turn of its main loop), so the stop is
    # looked for up to the e-stop, and a late command may fire the deadman elsewhere too.
    first, _ = phases["silent"]
    _, last = phases["estop"]
    estopped = next(k for k in range(first, last) if state(k) & panel_module.ESTOPPED)
    stretch, longest, ended = None, 0.0, None
    for k in range(first, estopped):
        if state(k) & (panel_module.RUNNING | panel_module.DRIVING):
            stretch = None
            continue
        assert rows[k]["motor.left"] == rows[k]["motor.right"] == 0.0
        stretch = rows[k]["t_ms"] if stretch is None else stretch
        if rows[k]["t_ms"] - stretch > longest:
            longest, ended = rows[k]["t_ms"] - stretch, k
    assert longest >= 300.0
    assert any(state(k) & panel_module.DRIVING for k in range(ended, estopped)), \
        "a new command moves the robot again"
    # e-stop: motors 0 from the row that shows it, latched for the rest (at least 10 rows)
    # although the host keeps sending run
    first, last = phases["estop"]
    stopped = list(range(estopped, last))
    assert all(state(k) & panel_module.ESTOPPED for k in stopped) and len(stopped) >= 10
    assert all(not state(k) & panel_module.DRIVING for k in stopped)
    wheels = {rows[k]["wheels.left"] for k in stopped[1:]}
    assert len(wheels) == 1, "the wheels turned after the e-stop"
    assert rows[phases["drive"][1] - 1]["wheels.left"] > rows[1]["wheels.left"]
    assert panel.heartbeat_flags & FLAG_ESTOP


def _run(link) -> None:
    ir = load_ir(NETWORK)
    panel = panel_module.Panel(link)
    names = panel.connect(20, timeout=30)
    assert names == ("t_ms", "cycle", "state", "sonar", "bumper", "left", "right",
                     "motor.left", "motor.right", "wheels.left", "wheels.right", "param",
                     "value")
    phases = _scenario(panel, {p.key: k for k, p in enumerate(ir.params)})
    _check(ir, panel, phases)


@pytest.mark.skipif(not (have_arm() and have_qemu()), reason="arm-none-eabi-gcc or "
                    "qemu-system-arm not installed (make setup installs them)")
def test_the_controller_on_an_emulated_cortex_m4(controller, tmp_path):
    _make("cortex-m", controller, tmp_path)
    with _on_qemu(tmp_path / "onboard.elf") as link:
        _run(link)


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_the_controller_on_the_host_build_over_a_pty(controller, tmp_path):
    _make("host", controller, tmp_path)
    with _on_host(tmp_path / "onboard_host") as link:
        _run(link)


_FAULTS = r"""
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "onboard.h"

/* a controller that doubles its input, or gives NaN once `broken` is set, or never starts */
static int broken = 0, starts = 1;
static float factor = 2.0f;
static void *init(void *storage, size_t size) { (void)size; return starts ? storage : NULL; }
static int step(void *c, const float *in, size_t ni, float *out, size_t no) {
  (void)c; (void)ni; (void)no;
  out[0] = broken ? nanf("") : factor * in[0];
  return 0;
}
static int set_param(void *c, long k, float v) { (void)c; (void)k; factor = v; return 0; }
static int get_param(const void *c, long k, float *v) { (void)c; (void)k; *v = factor; return 0; }
static int set_period(void *c, float s) { (void)c; (void)s; return 0; }
static const onboard_controller CONTROLLER = {init, step, set_param, get_param, set_period};

static uint32_t now = 1000;
static float motor = -1.0f, sensor = 0.5f;
static const unsigned char *incoming;
static size_t incoming_left;
static unsigned char sent[4096];
static size_t sent_length;

static void motors(void *x, const float *c, uint8_t n) { (void)x; (void)n; motor = c[0]; }
static void encoders(void *x, int32_t *c) { (void)x; (void)c; }
static void sensors(void *x, float *v) { (void)x; v[0] = sensor; }
static uint32_t clock_ms(void *x) { (void)x; return now; }
static size_t serial_read(void *x, uint8_t *b, size_t capacity) {
  (void)x;
  size_t n = incoming_left < capacity ? incoming_left : capacity;
  memcpy(b, incoming, n);
  incoming += n;
  incoming_left -= n;
  return n;
}
static void serial_write(void *x, const uint8_t *d, size_t n) {
  (void)x;
  if (sent_length + n <= sizeof sent) memcpy(sent + sent_length, d, n);
  sent_length += n;
}

static const onboard_input INPUTS[] = {{"x", IB2C_SENSOR, 0}};
static const char *const OUTPUTS[] = {"y"};
static const char *const MOTORS[] = {"motor.y"};
static uint64_t storage[8];
static const onboard_binding BINDING = {"fake", &CONTROLLER, storage, sizeof storage, INPUTS, 1,
                                        OUTPUTS, MOTORS, 1, 0.75f, NULL, 1, 0, 20};
static const ib2c_hal HAL = {NULL, motors, encoders, sensors, clock_ms, serial_read,
                             serial_write};
static const unsigned char LINK[] = {BYTES};

static void cycles(onboard *board, int count, const char *what) {
  for (int k = 0; k < count; k++) {
    now += 20;
    onboard_poll(board);
  }
  printf("%s %g %d\n", what, motor, (int)board->values[3]);
}

int main(int argc, char **argv) {
  static onboard board;
  (void)argv;
  starts = argc < 2;
  incoming = LINK;
  incoming_left = sizeof LINK;
  if (onboard_start(&board, &BINDING, &HAL) != ONBOARD_OK) return 1;
  cycles(&board, 3, "driving");  /* 2 * 0.5, clamped to 0.75 */
  sensor = 0.25f;
  cycles(&board, 1, "moved");    /* 2 * 0.25 */
  broken = 1;
  cycles(&board, 1, "nan");
  broken = 0;
  cycles(&board, 3, "after");    /* latched: finite outputs again, motors still 0 */
  for (size_t k = 0; k < sent_length && k < sizeof sent; k++) printf("%02x", sent[k]);
  printf("\n");
  return 0;
}
"""


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_a_nan_output_or_a_controller_that_does_not_start_stops_and_latches(tmp_path):
    # the host greets and says run; the motors follow the (clamped) outputs until one is NaN,
    # then stay stopped with the e-stop latched and sent to the host as a robot fault
    link = (encode_frame(HELLO, 0, encode_hello(Hello(VERSION, 20, 200)))
            + encode_frame(COMMAND, 1, panel_module.PANEL_LAYOUT.pack((1.0, 0.0, 0.0))))
    source = tmp_path / "faults.c"
    source.write_text(_FAULTS.replace("BYTES", ", ".join(str(b) for b in link)))
    program = tmp_path / "faults"
    built = subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-Werror", f"-I{EXAMPLE}",
                            f"-I{ROOT / 'firmware'}", str(source), str(EXAMPLE / "onboard.c"),
                            str(ROOT / "firmware" / "ib2c_firmware.c"), "-lm", "-o",
                            str(program)], capture_output=True, text=True)
    assert built.returncode == 0, built.stderr
    # a controller that does not start latches at once, and again after the HELLO clears it
    for argv, expected, faults in (([], [("driving", 0.75), ("moved", 0.5), ("nan", 0.0),
                                         ("after", 0.0)], 1),
                                   (["no-start"], [("driving", 0.0), ("moved", 0.0),
                                                   ("nan", 0.0), ("after", 0.0)], 2)):
        result = subprocess.run([str(program), *argv], capture_output=True, text=True,
                                timeout=30)
        assert result.returncode == 0, result.stderr
        *lines, wire = result.stdout.splitlines()
        got = [(line.split()[0], float(line.split()[1])) for line in lines]
        assert got == expected
        states = [int(line.split()[2]) for line in lines]
        assert all(state & panel_module.ESTOPPED for state in states[2:])
        assert (states[0] & panel_module.DRIVING) == (0 if argv else panel_module.DRIVING)
        estops = [f.payload for f in FrameDecoder().feed(bytes.fromhex(wire)) if f.kind == ESTOP]
        assert estops == [bytes([Reason.ROBOT_FAULT])] * faults
