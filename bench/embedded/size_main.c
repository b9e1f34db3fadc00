/* One cycle of a generated controller through its float C ABI, so that the link keeps all
 * the code a cycle can reach; built with -DBASELINE it is the same image without the
 * controller, the other half of the size difference bench.bench_embedded reports. */
#include <stddef.h>
#include <stdint.h>

#include "replay_inputs.h"

#ifndef BASELINE
static uint64_t storage[STORAGE_WORDS];
static float outputs[N_OUTPUTS > 0 ? N_OUTPUTS : 1];
#endif

int main(void) {
#ifdef BASELINE
  return 0;
#else
  void* controller = F(init)(storage, sizeof storage);
  return F(step)(controller, kInputs[0], N_INPUTS, outputs, N_OUTPUTS);
#endif
}
