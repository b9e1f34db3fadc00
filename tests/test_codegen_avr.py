"""The generated C++ controller on an 8-bit AVR: avr-gcc 5.4, avr-libc, no libstdc++, C++14.

Every example whose float controller fits the ATmega2560's 8 KB of RAM cross-compiles
warning-free against the stand-ins of `include/ib2c/freestanding` and needs no heap, operator
new or exception support; the flagship's float controller replays recorded simulation inputs
on simavr's ATmega2560 at 16 MHz and agrees with the interpreter within the Cortex-M4F's
FLOAT_TOLERANCE (avr-gcc's double is a 32-bit float; 200 cycles stay below 5e-6 relative,
measured).
"""

from __future__ import annotations

import pytest

from bench.avr_targets import (
    AVR_COMPILE,
    AVR_LEFT_OUT,
    AVR_NM,
    AVR_RAM,
    avr_objects,
    forbidden_symbols,
    freestanding,
    have_avr,
    have_simavr,
    link_avr_replay,
    run_simavr,
    undefined_symbols,
)
from bench.embedded_targets import generate, have_arm, storage_bytes
from ib2c.designer.execution.interpreter import Interpreter
from tests.test_codegen_embedded import EXAMPLES, FLAGSHIP, _assert_close, recorded_inputs
from tests.test_codegen_support import ROOT, load_ir

__all__ = ["recorded_inputs"]  # the fixture, shared with the Cortex-M4F replay

FITTING = [name for name in EXAMPLES if name not in AVR_LEFT_OUT]
REPLAY_CYCLES = 200
"""Cycles replayed on simavr: 205 float inputs a cycle take 164 KB of the 256 KB of flash."""

needs_avr = pytest.mark.skipif(not have_avr(), reason="avr-g++ and avr-libc not installed")


@needs_avr
@pytest.mark.parametrize("example", FITTING)
def test_every_fitting_example_cross_compiles_for_the_atmega2560(example, tmp_path):
    ir = load_ir(ROOT / "examples" / example / "network.yaml")
    directory = generate(ir, tmp_path)
    objects = avr_objects(ir, directory)
    assert objects
    assert forbidden_symbols(undefined_symbols(objects)) == []
    storage = storage_bytes(ir, directory, freestanding(directory), AVR_COMPILE, AVR_NM)
    assert 0 < storage < AVR_RAM // 2


@pytest.mark.skipif(not have_arm(), reason="arm-none-eabi-g++ not installed (make setup "
                    "installs it)")
@pytest.mark.parametrize("example", AVR_LEFT_OUT)
def test_the_examples_left_out_need_more_than_the_ram_of_an_atmega2560(example, tmp_path):
    # measured on the Cortex-M4F, whose float has the AVR's size (AVR objects end at 32 KB)
    ir = load_ir(ROOT / "examples" / example / "network.yaml")
    assert storage_bytes(ir, generate(ir, tmp_path)) > AVR_RAM


@needs_avr
@pytest.mark.skipif(not have_simavr(), reason="simavr not installed")
def test_the_flagship_float_controller_on_a_simulated_atmega2560(recorded_inputs, tmp_path):
    ir = load_ir(FLAGSHIP)
    rows = recorded_inputs[:REPLAY_CYCLES]
    assert len(rows) == REPLAY_CYCLES
    replay = run_simavr(link_avr_replay(ir, generate(ir, tmp_path), rows))
    assert replay.cycles > 0
    _assert_close(ir, rows, replay.outputs)
    # single precision indeed: some output differs from the double result
    interpreter = Interpreter(ir)
    exact = []
    for row in rows:
        interpreter.step_values(row)
        exact.append(interpreter.row()[:len(ir.output_columns())])
    assert replay.outputs != exact
