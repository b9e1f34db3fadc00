// Reference firmware for `ib2c run`: the robot side of the serial line protocol, version 1
// (docs/serial-protocol.md), for the differential drive of examples/hardware/robot.yaml:
// two DC motors on an H-bridge (PWM + direction), two quadrature encoders, a bumper switch
// and an HC-SR04 ultrasonic sensor. Written for an Arduino Uno/Nano at 115200 baud.
//
// Announces  commands=left,right  [rad/s wheel spin rates]
//            readings=sonar,bumper,wheels.left,wheels.right  [m, 0/1, cumulative ticks]
// Streams an `S` line every period the host asks for in its `H` line and follows each `C`
// line with a PI speed loop per wheel. Stops the motors on a hello, and on its own when no
// valid command has arrived for COMMAND_TIMEOUT_MS (the robot-side watchdog).

#include <Arduino.h>
#include <stdlib.h>
#include <string.h>

// ---- wiring and robot constants (match examples/hardware/robot.yaml) ----
const uint8_t PWM_PIN[2] = {5, 6};        // left, right motor PWM
const uint8_t DIR_PIN[2] = {4, 7};        // left, right motor direction
const uint8_t ENC_A_PIN[2] = {2, 3};      // encoder channel A on the two interrupt pins
const uint8_t ENC_B_PIN[2] = {A0, A1};    // encoder channel B gives the direction
const uint8_t BUMPER_PIN = 8;             // switch to ground, pressed = LOW
const uint8_t TRIG_PIN = 9, ECHO_PIN = 10;
const float TICKS_PER_REV = 360.0f;       // counted on A rising edges only
const float KP = 12.0f, KI = 60.0f;       // PWM per rad/s, PWM per rad
const unsigned long COMMAND_TIMEOUT_MS = 300;
const unsigned long SONAR_PERIOD_MS = 100;
const size_t LINE_MAX = 128;

volatile long ticks[2] = {0, 0};
float target[2] = {0, 0};                 // commanded spin rates [rad/s]
float integral[2] = {0, 0};
long lastTicks[2] = {0, 0};
float sonarRange = 4.0f;                  // [m], held between measurements
unsigned long periodMs = 0;               // 0: not streaming (no hello yet)
unsigned long lastSend = 0, lastCommand = 0, lastControl = 0, lastSonar = 0;
uint16_t sequence = 0;
char line[LINE_MAX + 1];
size_t lineLength = 0;
bool overlong = false;

void countLeft() { ticks[0] += digitalRead(ENC_B_PIN[0]) ? -1 : 1; }
void countRight() { ticks[1] += digitalRead(ENC_B_PIN[1]) ? 1 : -1; }  // mirrored motor

// CRC-8/SMBUS: polynomial 0x07, init 0, unreflected; crc8("123456789") == 0xF4.
uint8_t crc8(const char *s, size_t n) {
  uint8_t crc = 0;
  while (n--) {
    crc ^= (uint8_t)*s++;
    for (uint8_t i = 0; i < 8; i++) crc = (crc & 0x80) ? (uint8_t)((crc << 1) ^ 0x07) : (uint8_t)(crc << 1);
  }
  return crc;
}

// Send `payload` framed as "payload *CC\n".
void sendLine(const char *payload) {
  char tail[6];
  snprintf(tail, sizeof tail, " *%02X", crc8(payload, strlen(payload)));
  Serial.print(payload);
  Serial.println(tail);  // println ends in "\r\n"; the host drops the "\r"
}

void setMotor(uint8_t side, float pwm) {
  int value = (int)constrain(pwm, -255.0f, 255.0f);
  digitalWrite(DIR_PIN[side], value < 0 ? HIGH : LOW);
  analogWrite(PWM_PIN[side], abs(value));
}

void stopMotors() {
  for (uint8_t side = 0; side < 2; side++) {
    target[side] = 0;
    integral[side] = 0;
    setMotor(side, 0);
  }
}

// Returns the payload (line without " *CC") if the checksum is valid, else NULL.
char *checkedPayload(char *text) {
  char *star = strrchr(text, '*');
  if (star == NULL || star == text || star[-1] != ' ' || strlen(star + 1) != 2) return NULL;
  char *end;
  long expected = strtol(star + 1, &end, 16);
  if (*end != '\0') return NULL;
  star[-1] = '\0';
  return crc8(text, strlen(text)) == expected ? text : NULL;
}

void handleLine(char *text) {
  char *payload = checkedPayload(text);
  if (payload == NULL) return;                       // bad checksum: never act on it
  char *kind = strtok(payload, " ");
  if (kind == NULL) return;
  if (strcmp(kind, "H") == 0) {                      // H <version> <period_ms>
    char *version = strtok(NULL, " "), *period = strtok(NULL, " ");
    if (version == NULL || period == NULL || atoi(version) != 1) return;
    stopMotors();
    periodMs = max(1L, atol(period));
    sequence = 0;
    sendLine("I 1 diff_serial commands=left,right readings=sonar,bumper,wheels.left,wheels.right");
  } else if (strcmp(kind, "C") == 0) {               // C <seq> left=<rad/s> right=<rad/s>
    if (strtok(NULL, " ") == NULL) return;           // the host's sequence number
    float next[2] = {target[0], target[1]};
    uint8_t seen = 0;
    for (char *pair = strtok(NULL, " "); pair != NULL; pair = strtok(NULL, " ")) {
      char *equals = strchr(pair, '=');
      if (equals == NULL) return;
      *equals = '\0';
      char *end;
      float value = (float)strtod(equals + 1, &end);
      if (*end != '\0' || isnan(value)) return;       // malformed: keep the old command
      if (strcmp(pair, "left") == 0) { next[0] = value; seen |= 1; }
      else if (strcmp(pair, "right") == 0) { next[1] = value; seen |= 2; }
    }
    if (seen != 3) return;
    target[0] = next[0];
    target[1] = next[1];
    lastCommand = millis();
  }
}

void readSerial() {
  while (Serial.available()) {
    char c = (char)Serial.read();
    if (c == '\n') {
      line[lineLength] = '\0';
      if (!overlong && lineLength > 0) handleLine(line);
      lineLength = 0;
      overlong = false;
    } else if (c != '\r') {
      if (lineLength < LINE_MAX) line[lineLength++] = c;
      else overlong = true;                          // dropped up to its end
    }
  }
}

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

void sendReadings(unsigned long now) {
  char payload[LINE_MAX], range[12];
  noInterrupts();
  long left = ticks[0], right = ticks[1];
  interrupts();
  dtostrf(sonarRange, 1, 3, range);
  snprintf(payload, sizeof payload, "S %u %lu sonar=%s bumper=%d wheels.left=%ld wheels.right=%ld",
           sequence++, now, range, digitalRead(BUMPER_PIN) == LOW ? 1 : 0, left, right);
  sendLine(payload);
}

void setup() {
  for (uint8_t side = 0; side < 2; side++) {
    pinMode(PWM_PIN[side], OUTPUT);
    pinMode(DIR_PIN[side], OUTPUT);
    pinMode(ENC_A_PIN[side], INPUT_PULLUP);
    pinMode(ENC_B_PIN[side], INPUT_PULLUP);
  }
  pinMode(BUMPER_PIN, INPUT_PULLUP);
  pinMode(TRIG_PIN, OUTPUT);
  pinMode(ECHO_PIN, INPUT);
  attachInterrupt(digitalPinToInterrupt(ENC_A_PIN[0]), countLeft, RISING);
  attachInterrupt(digitalPinToInterrupt(ENC_A_PIN[1]), countRight, RISING);
  stopMotors();
  Serial.begin(115200);
}

void loop() {
  unsigned long now = millis();
  readSerial();
  if (now - lastCommand > COMMAND_TIMEOUT_MS) stopMotors();  // robot-side watchdog
  control(now);
  measureSonar(now);
  if (periodMs != 0 && now - lastSend >= periodMs) {
    lastSend = now;
    sendReadings(now);
  }
}
