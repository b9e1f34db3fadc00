/* Reference firmware of the ib2c serial link, protocol version 3: see ib2c_firmware.h. */
#include "ib2c_firmware.h"

#include <math.h>
#include <string.h>

#define SEQUENCE_HALF 32768u
#define WINDOW 64u

enum verdict { VERDICT_NEW, VERDICT_DUPLICATE, VERDICT_LATE, VERDICT_STALE };

/* CRC-32/ISO-HDLC (zlib's crc32), four bits a step: a 64-byte table, no 1 KiB one. */
static const uint32_t CRC_NIBBLES[16] = {
    0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
    0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
    0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};

uint32_t ib2c_crc32(const uint8_t *data, size_t length) {
  uint32_t crc = 0xFFFFFFFFu;
  while (length--) {
    crc ^= *data++;
    crc = (crc >> 4) ^ CRC_NIBBLES[crc & 15u];
    crc = (crc >> 4) ^ CRC_NIBBLES[crc & 15u];
  }
  return crc ^ 0xFFFFFFFFu;
}

size_t ib2c_cobs_encode(const uint8_t *input, size_t length, uint8_t *output) {
  size_t code_at = 0, out = 1;
  uint8_t code = 1;
  for (size_t i = 0; i < length; i++) {
    if (input[i] == 0) {
      output[code_at] = code;
      code_at = out++;
      code = 1;
      continue;
    }
    output[out++] = input[i];
    if (++code == 0xFF && i + 1 < length) {
      output[code_at] = code;
      code_at = out++;
      code = 1;
    }
  }
  output[code_at] = code;
  return out;
}

long ib2c_cobs_decode(const uint8_t *input, size_t length, uint8_t *output, size_t capacity) {
  size_t in = 0, out = 0;
  while (in < length) {
    uint8_t code = input[in++];
    if (code == 0 || in + code - 1u > length) return -1;
    if (out + code > capacity + 1u) return -1;
    for (uint8_t k = 1; k < code; k++) output[out++] = input[in++];
    if (code < 0xFF && in < length) {
      if (out >= capacity) return -1;
      output[out++] = 0;
    }
  }
  return (long)out;
}

/* ---- little-endian fields, independent of the host's byte order ---- */

static void put_u16(uint8_t *at, uint16_t value) {
  at[0] = (uint8_t)value;
  at[1] = (uint8_t)(value >> 8);
}

static void put_u32(uint8_t *at, uint32_t value) {
  for (int k = 0; k < 4; k++) at[k] = (uint8_t)(value >> (8 * k));
}

static uint16_t get_u16(const uint8_t *at) { return (uint16_t)(at[0] | (at[1] << 8)); }

static uint32_t get_u32(const uint8_t *at) {
  return (uint32_t)at[0] | ((uint32_t)at[1] << 8) | ((uint32_t)at[2] << 16) |
         ((uint32_t)at[3] << 24);
}

static int type_size(char type) {
  switch (type) {
    case 'B': case 'b': return 1;
    case 'H': case 'h': return 2;
    case 'I': case 'i': case 'f': return 4;
    case 'd': return sizeof(double) == 8 ? 8 : 0; /* no f64 where double is 32-bit (AVR) */
    default: return 0;
  }
}

static double clamp(double value, double low, double high) {
  if (!(value == value)) return 0.0; /* NaN cannot be an integer */
  return value < low ? low : value > high ? high : value;
}

static double round_half_away(double value) { return value < 0 ? ceil(value - 0.5) : floor(value + 0.5); }

/* Write `value` as `type` at `at`; returns the bytes written. */
static int put_value(uint8_t *at, char type, double value) {
  switch (type) {
    case 'B': at[0] = (uint8_t)clamp(round_half_away(value), 0, 255); return 1;
    case 'b': at[0] = (uint8_t)(int8_t)clamp(round_half_away(value), -128, 127); return 1;
    case 'H': put_u16(at, (uint16_t)clamp(round_half_away(value), 0, 65535)); return 2;
    case 'h': put_u16(at, (uint16_t)(int16_t)clamp(round_half_away(value), -32768, 32767)); return 2;
    case 'I': put_u32(at, (uint32_t)clamp(round_half_away(value), 0, 4294967295.0)); return 4;
    case 'i':
      put_u32(at, (uint32_t)(int32_t)clamp(round_half_away(value), -2147483648.0, 2147483647.0));
      return 4;
    case 'f': {
      float single = (float)value;
      uint32_t bits;
      memcpy(&bits, &single, 4);
      put_u32(at, bits);
      return 4;
    }
    case 'd': {
      double full = value;
      uint8_t bytes[sizeof(double)];
      uint16_t probe = 1;
      memcpy(bytes, &full, sizeof(double));
      if (*(uint8_t *)&probe == 1) {
        memcpy(at, bytes, 8);
      } else {
        for (int k = 0; k < 8; k++) at[k] = bytes[7 - k];
      }
      return 8;
    }
    default: return 0;
  }
}

/* Read a float command value of `type` at `at`. */
static double get_real(const uint8_t *at, char type) {
  if (type == 'f') {
    uint32_t bits = get_u32(at);
    float single;
    memcpy(&single, &bits, 4);
    return single;
  }
  uint8_t bytes[8];
  uint16_t probe = 1;
  for (int k = 0; k < 8; k++) bytes[k] = at[*(uint8_t *)&probe == 1 ? k : 7 - k];
  double full;
  memcpy(&full, bytes, 8);
  return full;
}

static size_t command_size(const ib2c_config *config) {
  size_t size = 0;
  for (uint8_t k = 0; k < config->command_count; k++) size += (size_t)type_size(config->commands[k].type);
  return size;
}

static size_t readings_size(const ib2c_config *config) {
  size_t size = 4;
  for (uint8_t k = 0; k < config->reading_count; k++) {
    size += (size_t)type_size(config->readings[k].type) * config->readings[k].count;
  }
  return size;
}

static size_t identity_size(const ib2c_config *config) {
  size_t size = 3 + 1 + strlen(config->robot) + 2;
  for (uint8_t k = 0; k < config->command_count; k++) size += 4 + strlen(config->commands[k].name);
  for (uint8_t k = 0; k < config->reading_count; k++) size += 4 + strlen(config->readings[k].name);
  return size;
}

/* ---- sending ---- */

static void send_frame(ib2c_firmware *fw, uint8_t type, const uint8_t *payload, size_t length) {
  uint8_t *raw = fw->raw; /* reused: a frame is sent only after the received one is handled */
  raw[0] = type;
  put_u16(raw + 1, fw->tx_sequence++);
  memmove(raw + 3, payload, length);
  put_u32(raw + 3 + length, ib2c_crc32(raw, 3 + length));
  size_t wire = ib2c_cobs_encode(raw, 3 + length + 4, fw->tx);
  fw->tx[wire++] = 0;
  fw->hal->serial_write(fw->hal->context, fw->tx, wire);
  fw->counters.sent++;
}

static void send_heartbeat(ib2c_firmware *fw, uint32_t now) {
  uint8_t payload[7];
  const ib2c_counters *c = &fw->counters;
  uint8_t flags = (uint8_t)((fw->estop ? IB2C_FLAG_ESTOP : 0) |
                            (fw->deadman_fired ? IB2C_FLAG_DEADMAN : 0) |
                            (fw->greeted ? IB2C_FLAG_STREAMING : 0));
  put_u32(payload, now);
  payload[4] = flags;
  put_u16(payload + 5, (uint16_t)(c->framing + c->crc + c->malformed));
  send_frame(fw, IB2C_HEARTBEAT, payload, sizeof payload);
  fw->last_heartbeat_ms = now;
}

static size_t put_name(uint8_t *at, const char *name) {
  size_t length = strlen(name);
  at[0] = (uint8_t)length;
  memcpy(at + 1, name, length);
  return length + 1;
}

static void send_identity(ib2c_firmware *fw) {
  const ib2c_config *config = fw->config;
  uint8_t *payload = fw->rx; /* the received frame is already decoded into `raw` */
  size_t at = 0;
  payload[at++] = IB2C_PROTOCOL_VERSION;
  put_u16(payload + at, IB2C_MAX_PAYLOAD);
  at += 2;
  at += put_name(payload + at, config->robot);
  payload[at++] = config->command_count;
  payload[at++] = config->reading_count;
  for (uint8_t k = 0; k < config->command_count; k++) {
    payload[at++] = (uint8_t)config->commands[k].type;
    put_u16(payload + at, 1);
    at += 2;
    at += put_name(payload + at, config->commands[k].name);
  }
  for (uint8_t k = 0; k < config->reading_count; k++) {
    payload[at++] = (uint8_t)config->readings[k].type;
    put_u16(payload + at, config->readings[k].count);
    at += 2;
    at += put_name(payload + at, config->readings[k].name);
  }
  send_frame(fw, IB2C_IDENTITY, payload, at);
}

static void send_readings(ib2c_firmware *fw, uint32_t now) {
  const ib2c_config *config = fw->config;
  uint8_t *payload = fw->rx;
  size_t at = 4;
  if (config->sensor_count) fw->hal->sensors(fw->hal->context, fw->sensors);
  if (config->encoder_count) fw->hal->encoders(fw->hal->context, fw->encoders);
  put_u32(payload, now);
  for (uint8_t k = 0; k < config->reading_count; k++) {
    const ib2c_reading *reading = &config->readings[k];
    for (uint16_t e = 0; e < reading->count; e++) {
      uint16_t index = (uint16_t)(reading->index + e);
      double value = reading->source == IB2C_ENCODER ? (double)fw->encoders[index]
                                                      : (double)fw->sensors[index];
      at += (size_t)put_value(payload + at, reading->type, value);
    }
  }
  send_frame(fw, IB2C_READINGS, payload, at);
}

/* ---- receiving ---- */

static void stop_motors(ib2c_firmware *fw) {
  for (uint8_t k = 0; k < fw->config->command_count; k++) fw->commands[k] = 0.0f;
  fw->hal->motors(fw->hal->context, fw->commands, fw->config->command_count);
  fw->moving = 0;
}

static enum verdict classify(ib2c_firmware *fw, uint16_t sequence) {
  ib2c_window *w = &fw->window;
  if (!fw->window_valid) {
    fw->window_valid = 1;
    w->highest = sequence;
    w->seen = 1;
    w->span = 1;
    return VERDICT_NEW;
  }
  uint16_t ahead = (uint16_t)(sequence - w->highest);
  if (ahead != 0 && ahead < SEQUENCE_HALF) {
    fw->counters.lost += (int32_t)ahead - 1;
    w->seen = ahead >= WINDOW ? 1u : ((w->seen << ahead) | 1u);
    w->highest = sequence;
    w->span = (uint8_t)(w->span + ahead > WINDOW ? WINDOW : w->span + ahead);
    return VERDICT_NEW;
  }
  uint16_t behind = (uint16_t)(w->highest - sequence);
  if (behind >= w->span) {
    fw->counters.stale++;
    return VERDICT_STALE;
  }
  if ((w->seen >> behind) & 1u) {
    fw->counters.duplicates++;
    return VERDICT_DUPLICATE;
  }
  w->seen |= (uint64_t)1 << behind;
  fw->counters.lost--;
  fw->counters.late++;
  return VERDICT_LATE;
}

static void handle_hello(ib2c_firmware *fw, const uint8_t *payload, uint32_t now) {
  /* Read the hello before answering: sending reuses the buffer it is in. */
  uint8_t version = payload[0];
  uint16_t period = get_u16(payload + 1), deadman = get_u16(payload + 3);
  stop_motors(fw);
  fw->estop = 0;
  fw->deadman_fired = 0;
  fw->tx_sequence = 0;
  send_identity(fw);
  if (version != IB2C_PROTOCOL_VERSION) {
    fw->greeted = 0; /* the host refuses our identity; stay quiet */
    return;
  }
  fw->period_ms = period ? period : 1;
  fw->deadman_ms = (uint16_t)(deadman == 0 || deadman > IB2C_DEADMAN_MAX_MS ? IB2C_DEADMAN_MAX_MS : deadman);
  fw->greeted = 1;
  fw->last_reading_ms = now - fw->period_ms;
  send_heartbeat(fw, now);
}

static void handle_command(ib2c_firmware *fw, const uint8_t *payload, uint32_t now) {
  const ib2c_config *config = fw->config;
  float next[IB2C_MAX_COMMANDS];
  size_t at = 0;
  if (!fw->greeted || fw->estop) return;
  for (uint8_t k = 0; k < config->command_count; k++) {
    const ib2c_command *command = &config->commands[k];
    double value = get_real(payload + at, command->type);
    at += (size_t)type_size(command->type);
    if (!isfinite(value)) {
      fw->counters.non_finite++;
      return; /* keep the old command; the deadman stops it in time */
    }
    if (command->limit > 0.0f) value = clamp(value, -command->limit, command->limit);
    next[k] = (float)value;
  }
  memcpy(fw->commands, next, sizeof(float) * config->command_count);
  fw->hal->motors(fw->hal->context, fw->commands, config->command_count);
  fw->moving = 1;
  fw->deadman_fired = 0;
  fw->last_command_ms = now;
  fw->counters.applied++;
}

static void handle_frame(ib2c_firmware *fw, size_t encoded_length, uint32_t now) {
  long decoded = ib2c_cobs_decode(fw->rx, encoded_length, fw->raw, sizeof fw->raw);
  if (decoded < 7) {
    fw->counters.framing++;
    return;
  }
  size_t length = (size_t)decoded;
  if (ib2c_crc32(fw->raw, length - 4) != get_u32(fw->raw + length - 4)) {
    fw->counters.crc++;
    return;
  }
  uint8_t type = fw->raw[0];
  uint16_t sequence = get_u16(fw->raw + 1);
  const uint8_t *payload = fw->raw + 3;
  size_t payload_length = length - 7;
  size_t expected;
  switch (type) {
    case IB2C_HELLO: expected = 5; break;
    case IB2C_COMMAND: expected = command_size(fw->config); break;
    case IB2C_HEARTBEAT: expected = 7; break;
    case IB2C_ESTOP: expected = 1; break;
    default: fw->counters.malformed++; return;
  }
  if (payload_length != expected) {
    fw->counters.malformed++;
    return;
  }
  fw->counters.frames++;
  if (type == IB2C_HELLO) {
    fw->window_valid = 0; /* the host restarts its numbering with a hello */
    classify(fw, sequence);
    handle_hello(fw, payload, now);
    return;
  }
  enum verdict verdict = classify(fw, sequence);
  if (type == IB2C_ESTOP) { /* acted on even when repeated: stopping is always right */
    fw->estop = 1;
    stop_motors(fw);
    send_heartbeat(fw, now);
    return;
  }
  if (verdict != VERDICT_NEW) return;
  if (type == IB2C_COMMAND) handle_command(fw, payload, now);
}

static void receive(ib2c_firmware *fw, uint32_t now) {
  uint8_t chunk[32];
  size_t count;
  while ((count = fw->hal->serial_read(fw->hal->context, chunk, sizeof chunk)) > 0) {
    for (size_t i = 0; i < count; i++) {
      uint8_t byte = chunk[i];
      if (byte == 0) {
        if (!fw->rx_skipping && fw->rx_length > 0) handle_frame(fw, fw->rx_length, now);
        fw->rx_skipping = 0;
        fw->rx_length = 0;
      } else if (!fw->rx_skipping) {
        if (fw->rx_length >= sizeof fw->rx) {
          fw->counters.framing++;
          fw->rx_skipping = 1; /* overlong: drop up to the next delimiter */
          fw->rx_length = 0;
        } else {
          fw->rx[fw->rx_length++] = byte;
        }
      }
    }
  }
}

/* ---- the public interface ---- */

int ib2c_firmware_init(ib2c_firmware *fw, const ib2c_config *config, const ib2c_hal *hal) {
  memset(fw, 0, sizeof *fw);
  fw->config = config;
  fw->hal = hal;
  if (config->command_count > IB2C_MAX_COMMANDS || config->sensor_count > IB2C_MAX_SENSORS ||
      config->encoder_count > IB2C_MAX_ENCODERS) {
    return IB2C_TOO_MANY_COMMANDS;
  }
  for (uint8_t k = 0; k < config->command_count; k++) {
    char type = config->commands[k].type;
    if ((type != 'f' && type != 'd') || type_size(type) == 0) return IB2C_BAD_COMMAND;
  }
  for (uint8_t k = 0; k < config->reading_count; k++) {
    const ib2c_reading *reading = &config->readings[k];
    unsigned limit = reading->source == IB2C_ENCODER ? config->encoder_count : config->sensor_count;
    if (type_size(reading->type) == 0 || reading->count == 0 ||
        (unsigned)reading->index + reading->count > limit) {
      return IB2C_BAD_READING;
    }
  }
  if (command_size(config) > IB2C_MAX_PAYLOAD || readings_size(config) > IB2C_MAX_PAYLOAD ||
      identity_size(config) > IB2C_MAX_PAYLOAD) {
    return IB2C_TOO_LARGE;
  }
  fw->deadman_ms = IB2C_DEADMAN_MAX_MS;
  stop_motors(fw);
  return IB2C_OK;
}

void ib2c_firmware_estop(ib2c_firmware *fw, uint8_t reason) {
  fw->estop = 1;
  stop_motors(fw);
  send_frame(fw, IB2C_ESTOP, &reason, 1);
}

void ib2c_firmware_poll(ib2c_firmware *fw) {
  uint32_t now = fw->hal->clock_ms(fw->hal->context);
  receive(fw, now);
  now = fw->hal->clock_ms(fw->hal->context);
  if (fw->moving && (uint32_t)(now - fw->last_command_ms) >= fw->deadman_ms) {
    stop_motors(fw); /* the deadman: no new valid command in time */
    fw->deadman_fired = 1;
    fw->counters.deadman++;
  }
  if (!fw->greeted) return;
  uint32_t since = now - fw->last_reading_ms;
  if (since >= fw->period_ms) {
    /* Keep the period's phase; after a long stall restart it rather than send a burst. */
    fw->last_reading_ms = since >= 2u * fw->period_ms ? now : fw->last_reading_ms + fw->period_ms;
    send_readings(fw, now);
  }
  if ((uint32_t)(now - fw->last_heartbeat_ms) >= IB2C_HEARTBEAT_MS) send_heartbeat(fw, now);
}

size_t ib2c_firmware_size(void) { return sizeof(ib2c_firmware); }

const ib2c_counters *ib2c_firmware_counters(const ib2c_firmware *fw) { return &fw->counters; }
