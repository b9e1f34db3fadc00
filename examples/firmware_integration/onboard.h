/* A generated controller running on the robot's microcontroller, next to the reference
 * firmware (firmware/ib2c_firmware.h, protocol version 3, docs/serial-protocol.md).
 *
 * Portable C99, no allocation, no platform header. The port supplies the robot's `ib2c_hal`
 * (motors, sensors, encoders, clock, serial), exactly as it would for the reference firmware
 * alone; `onboard_start` wires it to the controller of an `onboard_binding` and to a firmware
 * instance that keeps the link, and `onboard_poll` runs both from the main loop. Every
 * `period_ms` one control cycle reads the controller's inputs from the robot's sensor values
 * and encoder counts, steps the controller (its float C ABI) and gives its outputs to the
 * motors. The serial link carries only the host's panel and telemetry:
 *
 * - COMMAND is the panel `run` (1 run, 0 stop), `param` (k + 1 sets param k of the
 *   controller's C ABI to `value`; 0 sets none) and `value`, all f32;
 * - READINGS is the telemetry of the last cycle: `cycle`, `state` (ONBOARD_* bits), every
 *   input and output as the controller saw and gave it, what the motors got (`motor.NAME`),
 *   the encoder counts, `param` and `value` read back (the param the host set last).
 *
 * The motors follow the outputs only while the panel says run and nothing stopped them. They
 * stop (every command 0) on the host's ESTOP, latched until the next HELLO; on the firmware's
 * deadman, min(deadman_ms, 250) ms after the last valid COMMAND, until a new one; and on a
 * fault — a controller that failed to start or step, or a NaN or infinite output — which
 * latches an e-stop of reason IB2C_REASON_ROBOT_FAULT, sent to the host.
 */
#ifndef ONBOARD_H
#define ONBOARD_H

#include <stddef.h>
#include <stdint.h>

#include "ib2c_firmware.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ONBOARD_MAX_INPUTS 16
#define ONBOARD_MAX_OUTPUTS IB2C_MAX_COMMANDS
/* telemetry values: inputs, outputs, motors, state, param, value */
#define ONBOARD_MAX_VALUES (ONBOARD_MAX_INPUTS + 2 * ONBOARD_MAX_OUTPUTS + 3)
#define ONBOARD_MAX_READINGS (ONBOARD_MAX_VALUES + 1 + IB2C_MAX_ENCODERS)

enum onboard_state {
  ONBOARD_RUNNING = 1, /* the panel says run */
  ONBOARD_ESTOP = 2,   /* an e-stop is latched (host, fault or the robot's own) */
  ONBOARD_FAULT = 4,   /* the controller failed or gave a non-finite output since the HELLO */
  ONBOARD_DRIVING = 8  /* the motors got the controller's outputs this cycle */
};

/* The float C ABI of one generated controller (ib2c_NETWORK_f_*). */
typedef struct {
  void *(*init)(void *storage, size_t size);
  int (*step)(void *controller, const float *inputs, size_t input_count, float *outputs,
              size_t output_count);
  int (*set_param_at)(void *controller, long index, float value);
  int (*get_param_at)(const void *controller, long index, float *value);
  int (*set_period)(void *controller, float seconds);
} onboard_controller;

/* Where a controller input comes from: the robot's sensor values or encoder counts. */
typedef struct {
  const char *name; /* the input's column name, for the telemetry */
  uint8_t source;   /* IB2C_SENSOR or IB2C_ENCODER */
  uint16_t index;
} onboard_input;

typedef struct {
  const char *robot; /* the name announced to the host */
  const onboard_controller *controller;
  void *storage; /* for the controller, aligned to 8 */
  size_t storage_size;
  const onboard_input *inputs; /* controller input k, in the C ABI's column order */
  uint8_t input_count;
  const char *const *outputs;       /* output column names; output k drives motor k */
  const char *const *motor_names;   /* telemetry names of the motors (`motor.left`) */
  uint8_t output_count;
  float output_limit;               /* motor commands are clamped to +-limit (0: none) */
  const char *const *encoder_names; /* telemetry names of the robot's encoders */
  uint16_t sensor_count;            /* values the robot's `sensors` fills */
  uint8_t encoder_count;            /* counts the robot's `encoders` fills */
  uint16_t period_ms;               /* the controller's cycle (the network's dt) */
} onboard_binding;

typedef struct {
  const onboard_binding *binding;
  const ib2c_hal *robot;
  void *controller; /* null: the controller did not start (a fault) */
  ib2c_firmware link;
  ib2c_hal link_hal;
  ib2c_config link_config;
  ib2c_command panel[3];
  ib2c_reading telemetry[ONBOARD_MAX_READINGS];
  float sensors[IB2C_MAX_SENSORS];
  int32_t encoders[IB2C_MAX_ENCODERS];
  float inputs[ONBOARD_MAX_INPUTS];
  float outputs[ONBOARD_MAX_OUTPUTS];
  float motors[ONBOARD_MAX_OUTPUTS];
  float values[ONBOARD_MAX_VALUES];   /* the link's sensor values: the telemetry */
  int32_t counts[1 + IB2C_MAX_ENCODERS]; /* the link's encoder counts: cycle, encoders */
  int running;
  int fault;
  long param; /* the param the host set last, -1 none */
  uint32_t cycle;
  uint32_t last_cycle_ms;
} onboard;

enum onboard_error {
  ONBOARD_OK = 0,
  ONBOARD_TOO_LARGE = 16, /* more inputs, outputs or telemetry than the maxima above */
  ONBOARD_BAD_INPUT = 17  /* an input reads beyond the robot's values */
};

/* Stop the motors, start the controller and the link; ONBOARD_OK, an onboard_error or the
 * firmware's ib2c_init_error. A controller that does not start is a fault (latched e-stop),
 * not an error: the link still runs, so the host hears of it. */
int onboard_start(onboard *board, const onboard_binding *binding, const ib2c_hal *robot);
/* Serve the link and run the control cycle when it is due. Never blocks. */
void onboard_poll(onboard *board);

#ifdef __cplusplus
}
#endif

#endif
