/* Replays recorded inputs through the float C ABI of a generated controller, one cycle per
 * row of kInputs (replay_inputs.h, written by bench.embedded_targets), and prints every
 * output as the hexadecimal bits of its float, one cycle per line. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

/* the controller's C header, F(name) for its float C ABI, the sizes and kInputs */
#include "replay_inputs.h"

void semihost_write(const char* text);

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
  char line[9 * N_OUTPUTS + 2];
  for (size_t cycle = 0; cycle < N_CYCLES; ++cycle) {
    if (F(step)(controller, kInputs[cycle], N_INPUTS, outputs, N_OUTPUTS) != 0) return 3;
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
  return 0;
}
