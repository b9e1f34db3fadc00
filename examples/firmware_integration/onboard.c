/* A generated controller on the microcontroller next to the reference firmware: onboard.h. */
#include "onboard.h"

#include <math.h>
#include <string.h>

/* The panel of the host: COMMAND's table. */
enum { PANEL_RUN, PANEL_PARAM, PANEL_VALUE, PANEL_COUNT };

/* Indices into `values` after the inputs, outputs and motors. */
static size_t state_at(const onboard_binding *b) {
  return (size_t)b->input_count + 2u * b->output_count;
}

static void stop_robot(onboard *board) {
  const uint8_t count = board->binding->output_count;
  for (uint8_t k = 0; k < count; k++) board->motors[k] = 0.0f;
  board->robot->motors(board->robot->context, board->motors, count);
}

static void publish(onboard *board, int driving) {
  const onboard_binding *b = board->binding;
  float *values = board->values;
  memcpy(values, board->inputs, sizeof(float) * b->input_count);
  memcpy(values + b->input_count, board->outputs, sizeof(float) * b->output_count);
  memcpy(values + b->input_count + b->output_count, board->motors, sizeof(float) * b->output_count);
  const size_t at = state_at(b);
  values[at] = (float)((board->running ? ONBOARD_RUNNING : 0) |
                       (board->link.estop ? ONBOARD_ESTOP : 0) |
                       (board->fault ? ONBOARD_FAULT : 0) | (driving ? ONBOARD_DRIVING : 0));
  float value = 0.0f;
  if (board->param >= 0 && board->controller != NULL)
    b->controller->get_param_at(board->controller, board->param, &value);
  values[at + 1] = (float)(board->param + 1);
  values[at + 2] = value;
  board->counts[0] = (int32_t)board->cycle;
  memcpy(board->counts + 1, board->encoders, sizeof(int32_t) * b->encoder_count);
}

/* ---- the link's HAL: the panel in, the telemetry out, the rest the robot's ---- */

static void panel(void *context, const float *commands, uint8_t count) {
  onboard *board = (onboard *)context;
  (void)count;
  /* every command 0 is the firmware stopping: init, HELLO, ESTOP, the deadman */
  const int run = commands[PANEL_RUN] >= 0.5f;
  if (board->running && !run) stop_robot(board);
  board->running = run;
  const float param = commands[PANEL_PARAM];
  if (param >= 1.0f && param < 65536.0f && board->controller != NULL &&
      board->binding->controller->set_param_at(board->controller, (long)param - 1,
                                               commands[PANEL_VALUE]) == 0)
    board->param = (long)param - 1;
}

static void telemetry_encoders(void *context, int32_t *counts) {
  onboard *board = (onboard *)context;
  memcpy(counts, board->counts, sizeof(int32_t) * (1u + board->binding->encoder_count));
}

static void telemetry_values(void *context, float *values) {
  onboard *board = (onboard *)context;
  memcpy(values, board->values, sizeof(float) * (state_at(board->binding) + 3u));
}

static uint32_t clock_ms(void *context) {
  const ib2c_hal *robot = ((onboard *)context)->robot;
  return robot->clock_ms(robot->context);
}

static size_t serial_read(void *context, uint8_t *buffer, size_t capacity) {
  const ib2c_hal *robot = ((onboard *)context)->robot;
  return robot->serial_read(robot->context, buffer, capacity);
}

static void serial_write(void *context, const uint8_t *data, size_t length) {
  const ib2c_hal *robot = ((onboard *)context)->robot;
  robot->serial_write(robot->context, data, length);
}

/* ---- the control cycle ---- */

static void fail(onboard *board) {
  board->fault = 1;
  if (!board->link.estop) ib2c_firmware_estop(&board->link, IB2C_REASON_ROBOT_FAULT);
}

static void control(onboard *board) {
  const onboard_binding *b = board->binding;
  const ib2c_hal *robot = board->robot;
  if (b->sensor_count) robot->sensors(robot->context, board->sensors);
  if (b->encoder_count) robot->encoders(robot->context, board->encoders);
  for (uint8_t k = 0; k < b->input_count; k++) {
    const onboard_input *input = &b->inputs[k];
    board->inputs[k] = input->source == IB2C_ENCODER ? (float)board->encoders[input->index]
                                                     : board->sensors[input->index];
  }
  int healthy = board->controller != NULL &&
                b->controller->step(board->controller, board->inputs, b->input_count,
                                    board->outputs, b->output_count) == 0;
  for (uint8_t k = 0; healthy && k < b->output_count; k++) healthy = isfinite(board->outputs[k]);
  if (board->fault && !board->link.estop) board->fault = 0; /* a HELLO cleared the e-stop */
  if (!healthy) fail(board);
  board->cycle++;
  const int driving = healthy && board->running && !board->link.estop;
  if (driving) {
    const float limit = b->output_limit;
    for (uint8_t k = 0; k < b->output_count; k++) {
      const float value = board->outputs[k];
      board->motors[k] = limit > 0.0f && value > limit    ? limit
                         : limit > 0.0f && value < -limit ? -limit
                                                          : value;
    }
    robot->motors(robot->context, board->motors, b->output_count);
  } else {
    stop_robot(board);
  }
  publish(board, driving);
}

/* ---- the public interface ---- */

static void add_reading(onboard *board, const char *name, char type, uint8_t source,
                        size_t index) {
  ib2c_reading *reading = &board->telemetry[board->link_config.reading_count++];
  reading->name = name;
  reading->type = type;
  reading->count = 1;
  reading->source = source;
  reading->index = (uint16_t)index;
}

int onboard_start(onboard *board, const onboard_binding *b, const ib2c_hal *robot) {
  memset(board, 0, sizeof *board);
  board->binding = b;
  board->robot = robot;
  board->param = -1;
  if (b->input_count > ONBOARD_MAX_INPUTS || b->output_count > ONBOARD_MAX_OUTPUTS ||
      b->encoder_count > IB2C_MAX_ENCODERS - 1 || b->sensor_count > IB2C_MAX_SENSORS ||
      state_at(b) + 3u > IB2C_MAX_SENSORS)
    return ONBOARD_TOO_LARGE;
  for (uint8_t k = 0; k < b->input_count; k++) {
    const onboard_input *input = &b->inputs[k];
    const unsigned limit = input->source == IB2C_ENCODER ? b->encoder_count : b->sensor_count;
    if (input->index >= limit) return ONBOARD_BAD_INPUT;
  }
  stop_robot(board);
  static const char *const panel_names[PANEL_COUNT] = {"run", "param", "value"};
  for (int k = 0; k < PANEL_COUNT; k++) {
    board->panel[k].name = panel_names[k];
    board->panel[k].type = 'f';
    board->panel[k].limit = 0.0f;
  }
  const size_t at = state_at(b);
  add_reading(board, "cycle", 'I', IB2C_ENCODER, 0);
  add_reading(board, "state", 'B', IB2C_SENSOR, at);
  for (uint8_t k = 0; k < b->input_count; k++)
    add_reading(board, b->inputs[k].name, 'f', IB2C_SENSOR, k);
  for (uint8_t k = 0; k < b->output_count; k++)
    add_reading(board, b->outputs[k], 'f', IB2C_SENSOR, (size_t)b->input_count + k);
  for (uint8_t k = 0; k < b->output_count; k++)
    add_reading(board, b->motor_names[k], 'f', IB2C_SENSOR,
                (size_t)b->input_count + b->output_count + k);
  for (uint8_t k = 0; k < b->encoder_count; k++)
    add_reading(board, b->encoder_names[k], 'i', IB2C_ENCODER, 1u + k);
  add_reading(board, "param", 'h', IB2C_SENSOR, at + 1);
  add_reading(board, "value", 'f', IB2C_SENSOR, at + 2);
  board->link_config.robot = b->robot;
  board->link_config.commands = board->panel;
  board->link_config.command_count = PANEL_COUNT;
  board->link_config.readings = board->telemetry;
  board->link_config.sensor_count = (uint16_t)(at + 3u);
  board->link_config.encoder_count = (uint8_t)(1u + b->encoder_count);
  const ib2c_hal link = {board, panel, telemetry_encoders, telemetry_values,
                         clock_ms, serial_read, serial_write};
  board->link_hal = link;
  const int status = ib2c_firmware_init(&board->link, &board->link_config, &board->link_hal);
  if (status != IB2C_OK) return status;
  board->controller = b->controller->init(b->storage, b->storage_size);
  if (board->controller == NULL ||
      b->controller->set_period(board->controller, (float)b->period_ms / 1000.0f) != 0) {
    board->controller = NULL;
    fail(board);
  }
  board->last_cycle_ms = robot->clock_ms(robot->context);
  publish(board, 0);
  return ONBOARD_OK;
}

void onboard_poll(onboard *board) {
  ib2c_firmware_poll(&board->link);
  const uint32_t now = board->robot->clock_ms(board->robot->context);
  const uint32_t period = board->binding->period_ms;
  const uint32_t since = now - board->last_cycle_ms;
  if (since < period) return;
  /* keep the period's phase; after a long stall restart it rather than run a burst */
  board->last_cycle_ms = since >= 2u * period ? now : board->last_cycle_ms + period;
  control(board);
}
