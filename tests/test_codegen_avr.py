"""The generated C++ controller on an 8-bit AVR: avr-gcc 5.4, avr-libc, no libstdc++, C++14.

Every example whose float controller fits the ATmega2560's 8 KB of RAM cross-compiles
warning-free against the stand-ins of `include/ib2c/freestanding` and needs no heap, operator
new or exception support; the flagship's float controller replays recorded simulation inputs
on simavr's ATmega2560 at 16 MHz and agrees with the interpreter within the Cortex-M4F's
FLOAT_TOLERANCE (avr-gcc's double is a 32-bit float; 200 cycles stay below 5e-6 relative,
measured).
"""

from __future__ import annotations

import math
import random
import struct

import pytest

from bench.avr_targets import (
    AVR_COMPILE,
    AVR_LEFT_OUT,
    AVR_NM,
    AVR_RAM,
    avr_objects,
    float_words,
    forbidden_symbols,
    freestanding,
    have_avr,
    have_simavr,
    link_avr_program,
    link_avr_replay,
    run_simavr,
    simavr_lines,
    undefined_symbols,
)
from bench.embedded_targets import float_literal, generate, have_arm, storage_bytes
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


_ROUNDING = r"""
#include <cmath>
#include <cstdint>
#include <cstring>

#include "avr_usart.h"

static const float kPairs[][2] = {PAIRS};
static const float kValues[] = {VALUES};

static void put_float(float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  put_hex(bits);
  put(' ');
}

int main() {
  usart_start();
  for (const auto& pair : kPairs) put_float(std::remainder(pair[0], pair[1]));
  put('\n');
  for (float value : kValues) put_float(std::nearbyint(value));
  put('\n');
  halt();
}
"""


def _single(value: float) -> float:
    return struct.unpack("<f", struct.pack("<f", value))[0]


@needs_avr
@pytest.mark.skipif(not have_simavr(), reason="simavr not installed")
def test_the_stand_ins_round_like_ieee_754_on_a_simulated_atmega2560(tmp_path):
    # remainder and nearbyint are written out in freestanding/cmath (avr-libc lacks them)
    generator = random.Random(7)
    pairs = [(7.0, 2.0), (5.0, 2.0), (-5.0, 2.0), (3.0, 2.0), (1.0, 2.0), (-7.0, 2.0),
             (10.0, 2 * math.pi), (-3 * math.pi, 2 * math.pi), (1e30, 3.0), (0.25, 1e-3)]
    pairs += [(generator.uniform(-100, 100), generator.choice([1.0, 2 * math.pi, 0.3]))
              for _ in range(40)]
    pairs = [(_single(x), _single(y)) for x, y in pairs]
    values = [0.5, 1.5, 2.5, -0.5, -1.5, -2.5, 3.49, -3.51, 8388609.0, 1e20]
    values += [generator.uniform(-50, 50) for _ in range(40)]
    values += [k + 0.5 for k in range(-6, 6)]
    values = [_single(v) for v in values]
    ir = load_ir(ROOT / "examples" / "01_turn_and_stop" / "network.yaml")
    directory = generate(ir, tmp_path)
    text = (_ROUNDING
            .replace("PAIRS", ", ".join(f"{{{float_literal(x)}, {float_literal(y)}}}"
                                         for x, y in pairs))
            .replace("VALUES", ", ".join(float_literal(v) for v in values)))
    source = tmp_path / "rounding.cpp"
    source.write_text(text)
    remainders, nearest = (float_words(line)
                           for line in simavr_lines(link_avr_program(directory, source)))
    # remainder is exact, so its float result is the double one; round() is half to even
    assert remainders == [math.remainder(x, y) for x, y in pairs]
    assert nearest == [float(round(v)) for v in values]
