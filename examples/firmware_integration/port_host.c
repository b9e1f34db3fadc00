/* The port to a POSIX host: a pseudo-terminal as the serial link (its name printed as
 * `port /dev/pts/N` on stdout), the monotonic clock and the simulated robot of plant.h. The
 * same onboard code as on the microcontroller, for computers without QEMU. */
#define _DEFAULT_SOURCE
#define _XOPEN_SOURCE 600
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "onboard.h"
#include "plant.h"
#include "sonar_cruise_binding.h"

#define WALL 1.6f /* [m] ahead of the robot's start */

typedef struct {
  plant robot;
  int terminal; /* the pty's master side */
} port;

static uint32_t now_ms(void) {
  struct timespec now;
  clock_gettime(CLOCK_MONOTONIC, &now);
  return (uint32_t)((uint64_t)now.tv_sec * 1000u + (uint64_t)now.tv_nsec / 1000000u);
}

static uint32_t clock_ms(void *context) {
  (void)context;
  return now_ms();
}

static void motors(void *context, const float *commands, uint8_t count) {
  (void)count;
  plant_advance(&((port *)context)->robot, now_ms());
  plant_motors(&((port *)context)->robot, commands);
}

static void sensors(void *context, float *values) {
  plant_advance(&((port *)context)->robot, now_ms());
  plant_sensors(&((port *)context)->robot, values);
}

static void encoders(void *context, int32_t *counts) {
  plant_advance(&((port *)context)->robot, now_ms());
  plant_encoders(&((port *)context)->robot, counts);
}

static size_t serial_read(void *context, uint8_t *buffer, size_t capacity) {
  const ssize_t count = read(((port *)context)->terminal, buffer, capacity);
  return count > 0 ? (size_t)count : 0u; /* nothing yet, or no one has the port open */
}

static void serial_write(void *context, const uint8_t *data, size_t length) {
  const int terminal = ((port *)context)->terminal;
  while (length > 0) {
    const ssize_t count = write(terminal, data, length);
    if (count <= 0) return; /* no one listens: the frame is lost, as on a cut cable */
    data += count;
    length -= (size_t)count;
  }
}

int main(void) {
  static port host;
  static onboard board;
  host.terminal = posix_openpt(O_RDWR | O_NOCTTY);
  if (host.terminal < 0 || grantpt(host.terminal) != 0 || unlockpt(host.terminal) != 0) {
    perror("pty");
    return 1;
  }
  fcntl(host.terminal, F_SETFL, fcntl(host.terminal, F_GETFL) | O_NONBLOCK);
  /* raw from the start (no echo of the host's bytes back to us), and held open so the
   * master side never reads a hang-up while the host reconnects */
  const int line = open(ptsname(host.terminal), O_RDWR | O_NOCTTY);
  struct termios settings;
  if (line < 0 || tcgetattr(line, &settings) != 0) {
    perror("pty");
    return 1;
  }
  cfmakeraw(&settings);
  tcsetattr(line, TCSANOW, &settings);
  printf("port %s\n", ptsname(host.terminal));
  fflush(stdout);
  plant_start(&host.robot, WALL, now_ms());
  const ib2c_hal hal = {&host, motors, encoders, sensors, clock_ms, serial_read, serial_write};
  const int status = onboard_start(&board, &SONAR_CRUISE, &hal);
  if (status != ONBOARD_OK) {
    fprintf(stderr, "onboard_start: %d\n", status);
    return 1;
  }
  const struct timespec pause = {0, 200000}; /* 0.2 ms between polls */
  for (;;) {
    onboard_poll(&board);
    nanosleep(&pause, NULL);
  }
}
