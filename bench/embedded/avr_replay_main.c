/* Replays recorded inputs through the float C ABI of a generated controller on an ATmega2560
 * (simavr), one cycle per row of replay_inputs (replay_inputs.S, written by bench.avr_targets),
 * and prints every output as the hexadecimal bits of its float on USART0, one cycle per line.
 * Then `cycles N`: the CPU cycles spent in all steps, read from Timer1 counting at the CPU
 * clock (its overflows counted in an interrupt), less the cost of reading it. */
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/pgmspace.h>
#include <avr/sleep.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* the controller's C header, F(name) for its float C ABI and the sizes */
#include "replay_inputs.h"
#include "avr_usart.h"

/* N_CYCLES rows of N_INPUTS floats in flash: far more than the 8 KB of RAM, and maybe beyond
 * the 64 KB that near program-memory reads reach. */
extern const char replay_inputs[];

static volatile uint16_t overflows;

ISR(TIMER1_OVF_vect) { ++overflows; }

/* Timer1 and its overflows as one count; an overflow not yet served is counted when the low
 * half has already wrapped. (simavr updates TCNT1 only while the timer runs: it never stops.) */
static uint32_t now(void) {
  cli();
  const uint16_t low = TCNT1;
  uint32_t high = overflows;
  if ((TIFR1 & (1 << TOV1)) && low < 0x8000u) ++high;
  sei();
  return (high << 16) | low;
}

static uint64_t storage[STORAGE_WORDS];
static float inputs[N_INPUTS > 0 ? N_INPUTS : 1];
static float outputs[N_OUTPUTS];

int main(void) {
  usart_start();
  void* controller = F(init)(storage, sizeof storage);
  if (controller == NULL) {
    put_text("storage too small\n");
    halt();
  }
  TCCR1A = 0;
  TCNT1 = 0;
  TIMSK1 = (1 << TOIE1);
  TCCR1B = (1 << CS10); /* count at the CPU clock */
  sei();
  const uint32_t before = now();
  const uint32_t reading = now() - before;
  uint32_t step_cycles = 0;
  const uint_farptr_t table = pgm_get_far_address(replay_inputs);
  for (uint16_t cycle = 0; cycle < N_CYCLES; ++cycle) {
    for (uint16_t k = 0; k < N_INPUTS; ++k) {
      const uint32_t bits = pgm_read_dword_far(table + 4u * ((uint32_t)cycle * N_INPUTS + k));
      memcpy(&inputs[k], &bits, sizeof bits);
    }
    const uint32_t start = now();
    const int code = F(step)(controller, inputs, N_INPUTS, outputs, N_OUTPUTS);
    step_cycles += now() - start - reading;
    if (code != 0) {
      put_text("step failed\n");
      halt();
    }
    for (size_t k = 0; k < N_OUTPUTS; ++k) {
      uint32_t bits;
      memcpy(&bits, &outputs[k], sizeof bits);
      put_hex(bits);
      put(' ');
    }
    put('\n');
  }
  put_text("cycles ");
  put_decimal(step_cycles);
  put('\n');
  halt();
  return 0;
}
