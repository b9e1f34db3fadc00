/* Reference firmware of the ib2c serial link, protocol version 3 (docs/serial-protocol.md).
 *
 * Portable C99, no allocation, no platform header. A port describes its robot in an
 * `ib2c_config` (name, command table with limits, reading table whose entries come from the
 * port's sensor values or encoder counts), supplies an `ib2c_hal` of callbacks and calls
 * `ib2c_firmware_poll` as often as it can (every millisecond or so). The firmware:
 *
 * - frames with COBS and CRC-32/ISO-HDLC, rejects and counts bad frames, never acts on one;
 * - numbers its frames, classifies the host's by sequence number and applies only new ones;
 * - answers HELLO with its IDENTITY, then streams READINGS every period and a HEARTBEAT every
 *   200 ms;
 * - applies a COMMAND only when every value is finite (clamped to the command's limit);
 * - stops the motors on its own min(deadman_ms, 250) ms after the last applied COMMAND and
 *   never resumes an old one;
 * - latches an e-stop (from the host's ESTOP frame or `ib2c_firmware_estop`) until the next
 *   HELLO.
 */
#ifndef IB2C_FIRMWARE_H
#define IB2C_FIRMWARE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define IB2C_PROTOCOL_VERSION 3
#ifndef IB2C_MAX_PAYLOAD
#define IB2C_MAX_PAYLOAD 250 /* largest payload accepted and sent [bytes], at most 1019 */
#endif
#ifndef IB2C_MAX_COMMANDS
#define IB2C_MAX_COMMANDS 8
#endif
#ifndef IB2C_MAX_SENSORS
#define IB2C_MAX_SENSORS 32 /* sensor values a port fills [floats] */
#endif
#ifndef IB2C_MAX_ENCODERS
#define IB2C_MAX_ENCODERS 4
#endif
#define IB2C_DEADMAN_MAX_MS 250u
#define IB2C_HEARTBEAT_MS 200u
#define IB2C_MAX_RAW (3 + IB2C_MAX_PAYLOAD + 4)
#define IB2C_MAX_WIRE (IB2C_MAX_RAW + IB2C_MAX_RAW / 254 + 2)

enum ib2c_frame_type {
  IB2C_HELLO = 0x01,
  IB2C_IDENTITY = 0x02,
  IB2C_COMMAND = 0x10,
  IB2C_READINGS = 0x20,
  IB2C_HEARTBEAT = 0x30,
  IB2C_ESTOP = 0x31
};

enum ib2c_flag { IB2C_FLAG_ESTOP = 1, IB2C_FLAG_DEADMAN = 2, IB2C_FLAG_STREAMING = 4 };

enum ib2c_reason {
  IB2C_REASON_END_OF_RUN = 1,
  IB2C_REASON_HOST_FAULT = 2,
  IB2C_REASON_OPERATOR = 3,
  IB2C_REASON_LINK_LOST = 4,
  IB2C_REASON_ROBOT_FAULT = 5
};

enum ib2c_source { IB2C_SENSOR = 0, IB2C_ENCODER = 1 };

/* A command: `type` 'f' (f32) or 'd' (f64); values beyond +-limit are clamped (limit 0: none). */
typedef struct {
  const char *name;
  char type;
  float limit;
} ib2c_command;

/* A reading: `count` consecutive values from the sensor values or encoder counts, starting at
 * `index`, sent as `type` ('B' 'b' 'H' 'h' 'I' 'i' 'f' 'd'; integers rounded and clamped). */
typedef struct {
  const char *name;
  char type;
  uint16_t count;
  uint8_t source;
  uint16_t index;
} ib2c_reading;

typedef struct {
  const char *robot;
  const ib2c_command *commands;
  uint8_t command_count;
  const ib2c_reading *readings;
  uint8_t reading_count;
  uint16_t sensor_count; /* values `sensors` fills */
  uint8_t encoder_count; /* counts `encoders` fills */
} ib2c_config;

typedef struct {
  void *context;
  /* Drive the actuators: `commands` in table order [rad/s, rad]; all 0 means stop. */
  void (*motors)(void *context, const float *commands, uint8_t count);
  /* Cumulative encoder counts. */
  void (*encoders)(void *context, int32_t *counts);
  /* Current sensor values [m, rad/s, ...]. */
  void (*sensors)(void *context, float *values);
  /* A monotonic millisecond clock (wrapping at 2^32 is fine). */
  uint32_t (*clock_ms)(void *context);
  /* Up to `capacity` received bytes without blocking; the number read. */
  size_t (*serial_read)(void *context, uint8_t *buffer, size_t capacity);
  void (*serial_write)(void *context, const uint8_t *data, size_t length);
} ib2c_hal;

typedef struct {
  uint16_t highest;
  uint8_t span; /* numbers from the first after a reset to `highest`, at most 64 */
  uint64_t seen;
} ib2c_window;

typedef struct {
  uint32_t frames;     /* valid frames received */
  uint32_t framing;    /* COBS errors, short or overlong frames */
  uint32_t crc;        /* CRC mismatches */
  uint32_t malformed;  /* unknown types, wrong lengths */
  uint32_t duplicates; /* frames seen before (ignored) */
  uint32_t late;       /* frames older than one already applied (ignored) */
  uint32_t stale;      /* frames too old to classify (ignored) */
  int32_t lost;        /* host frames that never arrived */
  uint32_t applied;    /* commands applied */
  uint32_t non_finite; /* commands refused for a NaN or infinite value */
  uint32_t deadman;    /* times the deadman stopped the motors */
  uint32_t sent;       /* frames sent */
} ib2c_counters;

typedef struct {
  const ib2c_config *config;
  const ib2c_hal *hal;
  uint8_t rx[IB2C_MAX_WIRE];
  size_t rx_length;
  int rx_skipping;
  uint8_t raw[IB2C_MAX_WIRE];
  uint8_t tx[IB2C_MAX_WIRE];
  float commands[IB2C_MAX_COMMANDS];
  float sensors[IB2C_MAX_SENSORS];
  int32_t encoders[IB2C_MAX_ENCODERS];
  int moving;        /* an applied command is being held */
  int estop;         /* latched until the next HELLO */
  int deadman_fired; /* the deadman stopped the motors since the last command */
  int greeted;       /* a HELLO arrived: streaming */
  int window_valid;
  ib2c_window window;
  uint16_t tx_sequence;
  uint16_t period_ms;
  uint16_t deadman_ms;
  uint32_t last_command_ms;
  uint32_t last_reading_ms;
  uint32_t last_heartbeat_ms;
  ib2c_counters counters;
} ib2c_firmware;

enum ib2c_init_error {
  IB2C_OK = 0,
  IB2C_TOO_MANY_COMMANDS = 1,
  IB2C_BAD_COMMAND = 2,
  IB2C_BAD_READING = 3,
  IB2C_TOO_LARGE = 4
};

/* Check the configuration and stop the motors; IB2C_OK or why the configuration is refused. */
int ib2c_firmware_init(ib2c_firmware *firmware, const ib2c_config *config, const ib2c_hal *hal);
/* Read what arrived, act on it, run the deadman, send what is due. Never blocks. */
void ib2c_firmware_poll(ib2c_firmware *firmware);
/* Latch an e-stop from the robot's side (a button, a fault): stop and tell the host. */
void ib2c_firmware_estop(ib2c_firmware *firmware, uint8_t reason);

/* For bindings that allocate the state themselves (the host emulator). */
size_t ib2c_firmware_size(void);
const ib2c_counters *ib2c_firmware_counters(const ib2c_firmware *firmware);

/* Building blocks, exposed for tests and other ports. */
/* CRC-32/ISO-HDLC as zlib's crc32: check value crc("123456789") = 0xCBF43926. */
uint32_t ib2c_crc32(const uint8_t *data, size_t length);
size_t ib2c_cobs_encode(const uint8_t *input, size_t length, uint8_t *output);
/* Decoded length, or -1 on a COBS error or an output longer than `capacity`. */
long ib2c_cobs_decode(const uint8_t *input, size_t length, uint8_t *output, size_t capacity);

#ifdef __cplusplus
}
#endif

#endif
