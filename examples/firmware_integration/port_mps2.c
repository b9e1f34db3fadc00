/* The port to QEMU's mps2-an386 board (Cortex-M4F): the FPGA's prescaled counter as the
 * millisecond clock, UART0 (CMSDK APB UART at 0x40004000) as the serial link
 * and the simulated robot of plant.h as sensors and motors. On a real board only this file
 * changes: the HAL callbacks below would drive its pins, timers and UART, as
 * examples/hardware/firmware.ino does. The startup code (vector table, .data and .bss, the
 * FPU on, no C library start-up or static constructors) and the memory map are those of the
 * emulated benchmarks, bench/embedded/cortex_m_startup.c and mps2_an386.ld. */
#include <stddef.h>
#include <stdint.h>

#include "onboard.h"
#include "plant.h"
#include "sonar_cruise_binding.h"

#define UART0_DATA (*(volatile uint32_t *)0x40004000u)
#define UART0_STATE (*(volatile uint32_t *)0x40004004u)
#define UART0_CTRL (*(volatile uint32_t *)0x40004008u)
#define UART0_BAUDDIV (*(volatile uint32_t *)0x40004010u)
#define UART_TX_FULL 1u
#define UART_RX_FULL 2u
/* The FPGA's COUNTER counts the wraps of a prescaler running at the 25 MHz system clock.
 * QEMU computes it from its virtual clock on every read; a SysTick interrupt counter falls
 * behind there when the host is loaded (late ticks are merged, measured 3 s behind in 4). */
#define FPGA_COUNTER (*(volatile uint32_t *)0x40028018u)
#define FPGA_PRESCALE (*(volatile uint32_t *)0x4002801Cu)
#define SYSTEM_HZ 25000000u
#define WALL 1.6f        /* [m] ahead of the robot's start */

static plant robot;
static onboard board;

static uint32_t milliseconds(void) { return FPGA_COUNTER; }

static uint32_t clock_ms(void *context) {
  (void)context;
  return milliseconds();
}

static void motors(void *context, const float *commands, uint8_t count) {
  (void)count;
  plant_advance((plant *)context, milliseconds());
  plant_motors((plant *)context, commands);
}

static void sensors(void *context, float *values) {
  plant_advance((plant *)context, milliseconds());
  plant_sensors((plant *)context, values);
}

static void encoders(void *context, int32_t *counts) {
  plant_advance((plant *)context, milliseconds());
  plant_encoders((plant *)context, counts);
}

static size_t serial_read(void *context, uint8_t *buffer, size_t capacity) {
  (void)context;
  size_t count = 0;
  while (count < capacity && (UART0_STATE & UART_RX_FULL)) buffer[count++] = (uint8_t)UART0_DATA;
  return count;
}

static void serial_write(void *context, const uint8_t *data, size_t length) {
  (void)context;
  for (size_t k = 0; k < length; k++) {
    while (UART0_STATE & UART_TX_FULL) {
    }
    UART0_DATA = data[k];
  }
}

int main(void) {
  UART0_BAUDDIV = 16u; /* the smallest divisor the UART takes; QEMU sends at any rate */
  UART0_CTRL = 3u;     /* transmit and receive */
  FPGA_PRESCALE = SYSTEM_HZ / 1000u - 1u; /* COUNTER in milliseconds */
  plant_start(&robot, WALL, milliseconds());
  static const ib2c_hal hal = {&robot, motors, encoders, sensors, clock_ms, serial_read,
                               serial_write};
  if (onboard_start(&board, &SONAR_CRUISE, &hal) != ONBOARD_OK) {
    for (;;) {
    }
  }
  for (;;) onboard_poll(&board);
}
