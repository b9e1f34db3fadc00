/* The simulated robot of the emulated and host builds: plant.h. Single precision, as a
 * Cortex-M4F computes it in hardware. */
#include "plant.h"

#include <math.h>

#define WHEEL_RADIUS 0.035f /* [m] */
#define BODY_RADIUS 0.12f   /* [m] */
#define SONAR_MOUNT 0.10f   /* ahead of the centre [m] */
#define TICKS_PER_RADIAN (360.0f / 6.28318531f)

void plant_start(plant *robot, float wall, uint32_t now_ms) {
  robot->x = 0.0f;
  robot->wall = wall;
  robot->angle[0] = robot->angle[1] = 0.0f;
  robot->rate[0] = robot->rate[1] = 0.0f;
  robot->last_ms = now_ms;
}

void plant_advance(plant *robot, uint32_t now_ms) {
  const float dt = (float)(uint32_t)(now_ms - robot->last_ms) / 1000.0f;
  robot->last_ms = now_ms;
  for (int k = 0; k < 2; k++) robot->angle[k] += robot->rate[k] * dt;
  const float forward = WHEEL_RADIUS * 0.5f * (robot->rate[0] + robot->rate[1]) * dt;
  const float limit = robot->wall - BODY_RADIUS; /* the wall stops the body */
  robot->x = robot->x + forward > limit ? limit : robot->x + forward;
}

void plant_motors(plant *robot, const float *rates) {
  robot->rate[0] = rates[0];
  robot->rate[1] = rates[1];
}

void plant_sensors(const plant *robot, float *values) {
  const float range = robot->wall - robot->x - SONAR_MOUNT;
  values[0] = range < 0.02f ? 0.02f : range > 4.0f ? 4.0f : range;
  values[1] = robot->x >= robot->wall - BODY_RADIUS ? 1.0f : 0.0f;
}

void plant_encoders(const plant *robot, int32_t *counts) {
  for (int k = 0; k < 2; k++) counts[k] = (int32_t)floorf(robot->angle[k] * TICKS_PER_RADIAN);
}
