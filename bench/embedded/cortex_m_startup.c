/* Bare Cortex-M startup for emulated runs: the vector table, copying .data, zeroing .bss,
 * the FPU on, then main(); no C library start-up and no static constructors, as on a
 * firmware whose startup code runs none. Output and exit go through semihosting. */
#include <stdint.h>

extern uint32_t __data_load[], __data_start[], __data_end[], __bss_start[], __bss_end[];
extern uint32_t __stack_top[];
int main(void);

static int semihost(int operation, const void* argument) {
  register int r0 __asm__("r0") = operation;
  register const void* r1 __asm__("r1") = argument;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void semihost_write(const char* text) { semihost(0x04, text); /* SYS_WRITE0 */ }

_Noreturn void semihost_exit(int code) {
  /* SYS_EXIT with ADP_Stopped_ApplicationExit; QEMU takes the status from the block */
  const uint32_t block[2] = {0x20026u, (uint32_t)code};
  semihost(0x20, block); /* SYS_EXIT_EXTENDED */
  for (;;) {
  }
}

_Noreturn void reset_handler(void) {
  for (uint32_t *from = __data_load, *to = __data_start; to < __data_end;) *to++ = *from++;
  for (uint32_t* to = __bss_start; to < __bss_end;) *to++ = 0u;
  /* CP10 and CP11 full access: the FPU */
  *(volatile uint32_t*)0xE000ED88u |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb");
  semihost_exit(main());
}

static void fault_handler(void) { semihost_write("fault\n"); semihost_exit(99); }

#define HANDLER(function) ((uintptr_t)(function))
__attribute__((section(".vectors"), used)) static const uintptr_t vectors[16] = {
    (uintptr_t)__stack_top,  HANDLER(reset_handler), HANDLER(fault_handler),
    HANDLER(fault_handler),  HANDLER(fault_handler), HANDLER(fault_handler),
    HANDLER(fault_handler),  0, 0, 0, 0, HANDLER(fault_handler), HANDLER(fault_handler), 0,
    HANDLER(fault_handler),  HANDLER(fault_handler)};
