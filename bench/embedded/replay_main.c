/* Replays recorded inputs through the float C ABI of a generated controller, one cycle per
 * row of kInputs (replay_inputs.h, written by bench.embedded_targets), and prints every
 * output as the hexadecimal bits of its float, one cycle per line. Then `ticks STEPS LOOP`:
 * the SysTick counts spent in all steps and in a calibration loop of 2 * CALIBRATION
 * instructions, so that under QEMU's -icount the instructions per step can be computed. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* the controller's C header, F(name) for its float C ABI, the sizes and kInputs */
#include "replay_inputs.h"

void semihost_write(const char* text);

#define SYST_CSR (*(volatile uint32_t*)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t*)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t*)0xE000E018u)
#define CALIBRATION 100000u

/* SysTick counts down from 2^24 - 1; the ticks since `start` (less than one wrap). */
static uint32_t ticks_since(uint32_t start) { return (start - SYST_CVR) & 0xFFFFFFu; }

static void put_decimal(char* text, uint32_t value) {
  char digits[11];
  int n = 0;
  do {
    digits[n++] = (char)('0' + value % 10u);
    value /= 10u;
  } while (value != 0u);
  while (n > 0) *text++ = digits[--n];
  *text = '\0';
}

static uint64_t storage[STORAGE_WORDS];
static float outputs[N_OUTPUTS];

static void put_hex(char* text, uint32_t bits) {
  static const char digits[] = "0123456789abcdef";
  for (int k = 7; k >= 0; --k) text[7 - k] = digits[(bits >> (4 * k)) & 0xFu];
}

int main(void) {
  void* controller = F(init)(storage, sizeof storage);
  if (controller == NULL) {
    semihost_write("storage too small\n");
    return 2;
  }
  SYST_RVR = 0xFFFFFFu;
  SYST_CVR = 0u;
  SYST_CSR = 5u; /* enabled, processor clock, no interrupt */
  uint32_t step_ticks = 0u;
  char line[9 * N_OUTPUTS + 2];
  for (size_t cycle = 0; cycle < N_CYCLES; ++cycle) {
    const uint32_t start = SYST_CVR;
    const int code = F(step)(controller, kInputs[cycle], N_INPUTS, outputs, N_OUTPUTS);
    step_ticks += ticks_since(start);
    if (code != 0) return 3;
    for (size_t k = 0; k < N_OUTPUTS; ++k) {
      uint32_t bits;
      memcpy(&bits, &outputs[k], sizeof bits);
      put_hex(line + 9 * k, bits);
      line[9 * k + 8] = ' ';
    }
    line[9 * N_OUTPUTS] = '\n';
    line[9 * N_OUTPUTS + 1] = '\0';
    semihost_write(line);
  }
  const uint32_t start = SYST_CVR;
  uint32_t count = CALIBRATION;
  __asm__ volatile("1: subs %0, #1\n\tbne 1b" : "+r"(count) : : "cc");
  const uint32_t loop_ticks = ticks_since(start);
  char number[12];
  semihost_write("ticks ");
  put_decimal(number, step_ticks);
  semihost_write(number);
  semihost_write(" ");
  put_decimal(number, loop_ticks);
  semihost_write(number);
  semihost_write("\n");
  return 0;
}
