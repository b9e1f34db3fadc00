// Arduino port of the ib2c reference firmware (firmware/ib2c_firmware.{h,c}, protocol
// version 3, docs/serial-protocol.md) for the differential drive of
// examples/hardware/robot.yaml: two DC motors on an H-bridge (PWM + direction), two quadrature
// encoders, a bumper switch and an HC-SR04 ultrasonic sensor, on an Arduino Uno/Nano at
// 115200 baud. Copy firmware/ib2c_firmware.h and firmware/ib2c_firmware.c next to this sketch
// (the Arduino IDE compiles the files of the sketch folder).
//
// Announces  commands  left f32, right f32            [rad/s wheel spin rates, clamped to 12]
//            readings  sonar f32, bumper u8, wheels.left i32, wheels.right i32   [m, 0/1, ticks]
// Everything about the link — framing, sequence numbers, the 250 ms motor deadman, NaN
// commands, e-stop — is in the portable firmware; this file only wires the HAL to the pins and
// runs a PI speed loop per wheel towards the commanded rates.

#include <Arduino.h>

// The default frame buffers (payloads up to 250 bytes) take about 800 bytes of the Uno's 2 KB
// and the CRC-32's nibble table 64 more;
// to shrink them, define IB2C_MAX_PAYLOAD as a build flag so every file sees the same value.
#include "ib2c_firmware.h"

// ---- wiring and robot constants (match examples/hardware/robot.yaml) ----
const uint8_t PWM_PIN[2] = {5, 6};        // left, right motor PWM
const uint8_t DIR_PIN[2] = {4, 7};        // left, right motor direction
const uint8_t ENC_A_PIN[2] = {2, 3};      // encoder channel A on the two interrupt pins
const uint8_t ENC_B_PIN[2] = {A0, A1};    // encoder channel B gives the direction
const uint8_t BUMPER_PIN = 8;             // switch to ground, pressed = LOW
const uint8_t ESTOP_PIN = 11;             // optional e-stop button to ground, pressed = LOW
const uint8_t TRIG_PIN = 9, ECHO_PIN = 10;
const float TICKS_PER_REV = 360.0f;       // counted on A rising edges only
const float KP = 12.0f, KI = 60.0f;       // PWM per rad/s, PWM per rad
const unsigned long SONAR_PERIOD_MS = 100;

volatile long ticks[2] = {0, 0};
float target[2] = {0, 0};                 // commanded spin rates [rad/s]
float integral[2] = {0, 0};
long lastTicks[2] = {0, 0};
float sonarRange = 4.0f;                  // [m], held between measurements
unsigned long lastControl = 0, lastSonar = 0;
ib2c_firmware link;

void countLeft() { ticks[0] += digitalRead(ENC_B_PIN[0]) ? -1 : 1; }
void countRight() { ticks[1] += digitalRead(ENC_B_PIN[1]) ? 1 : -1; }  // mirrored motor

void setMotor(uint8_t side, float pwm) {
  int value = (int)constrain(pwm, -255.0f, 255.0f);
  digitalWrite(DIR_PIN[side], value < 0 ? HIGH : LOW);
  analogWrite(PWM_PIN[side], abs(value));
}

// ---- the HAL ----
void halMotors(void *, const float *commands, uint8_t) {
  for (uint8_t side = 0; side < 2; side++) {
    target[side] = commands[side];
    if (commands[side] == 0.0f) {  // stop at once, not through the speed loop
      integral[side] = 0;
      setMotor(side, 0);
    }
  }
}

void halEncoders(void *, int32_t *counts) {
  noInterrupts();
  counts[0] = ticks[0];
  counts[1] = ticks[1];
  interrupts();
}

void halSensors(void *, float *values) {
  values[0] = sonarRange;
  values[1] = digitalRead(BUMPER_PIN) == LOW ? 1.0f : 0.0f;
}

uint32_t halClock(void *) { return millis(); }

size_t halRead(void *, uint8_t *buffer, size_t capacity) {
  size_t count = 0;
  while (count < capacity && Serial.available() > 0) buffer[count++] = (uint8_t)Serial.read();
  return count;
}

void halWrite(void *, const uint8_t *data, size_t length) { Serial.write(data, length); }

const ib2c_command COMMANDS[] = {{"left", 'f', 12.0f}, {"right", 'f', 12.0f}};
const ib2c_reading READINGS[] = {
    {"sonar", 'f', 1, IB2C_SENSOR, 0},
    {"bumper", 'B', 1, IB2C_SENSOR, 1},
    {"wheels.left", 'i', 1, IB2C_ENCODER, 0},
    {"wheels.right", 'i', 1, IB2C_ENCODER, 1},
};
const ib2c_config CONFIG = {"diff_serial", COMMANDS, 2, READINGS, 4, 2, 2};
const ib2c_hal HAL = {NULL, halMotors, halEncoders, halSensors, halClock, halRead, halWrite};

// PI speed loop on the encoder rates, every 10 ms.
void control(unsigned long now) {
  float dt = (now - lastControl) / 1000.0f;
  if (dt < 0.01f) return;
  lastControl = now;
  for (uint8_t side = 0; side < 2; side++) {
    noInterrupts();
    long count = ticks[side];
    interrupts();
    float rate = (count - lastTicks[side]) * (2.0f * PI / TICKS_PER_REV) / dt;
    lastTicks[side] = count;
    float error = target[side] - rate;
    integral[side] = constrain(integral[side] + error * dt, -4.0f, 4.0f);
    setMotor(side, target[side] == 0 ? 0 : KP * error + KI * integral[side]);
  }
}

void measureSonar(unsigned long now) {
  if (now - lastSonar < SONAR_PERIOD_MS) return;
  lastSonar = now;
  digitalWrite(TRIG_PIN, HIGH);
  delayMicroseconds(10);
  digitalWrite(TRIG_PIN, LOW);
  unsigned long echo = pulseIn(ECHO_PIN, HIGH, 25000UL);  // blocks at most 25 ms (≈ 4 m)
  sonarRange = echo == 0 ? 4.0f : echo * 1.715e-4f;       // 343 m/s, there and back
}

void setup() {
  for (uint8_t side = 0; side < 2; side++) {
    pinMode(PWM_PIN[side], OUTPUT);
    pinMode(DIR_PIN[side], OUTPUT);
    pinMode(ENC_A_PIN[side], INPUT_PULLUP);
    pinMode(ENC_B_PIN[side], INPUT_PULLUP);
  }
  pinMode(BUMPER_PIN, INPUT_PULLUP);
  pinMode(ESTOP_PIN, INPUT_PULLUP);
  pinMode(TRIG_PIN, OUTPUT);
  pinMode(ECHO_PIN, INPUT);
  attachInterrupt(digitalPinToInterrupt(ENC_A_PIN[0]), countLeft, RISING);
  attachInterrupt(digitalPinToInterrupt(ENC_A_PIN[1]), countRight, RISING);
  Serial.begin(115200);
  ib2c_firmware_init(&link, &CONFIG, &HAL);  // stops the motors
}

void loop() {
  unsigned long now = millis();
  ib2c_firmware_poll(&link);  // link, deadman, readings, heartbeats
  if (digitalRead(ESTOP_PIN) == LOW && !link.estop) ib2c_firmware_estop(&link, IB2C_REASON_OPERATOR);
  control(now);
  measureSonar(now);
}
