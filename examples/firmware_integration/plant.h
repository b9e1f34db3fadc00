/* A simulated robot behind the HAL of the emulated and host builds (no real sensors there):
 * the differential drive of examples/hardware/robot.yaml in a corridor, facing a wall.
 *
 * Wheel spin rates [rad/s] move it (no slip, no inertia); the sonar [m] sees the wall ahead,
 * the bumper is 1 once the body touches it (and the robot stays there); the encoders count
 * 360 ticks a wheel revolution. Time comes from the port's millisecond clock.
 */
#ifndef PLANT_H
#define PLANT_H

#include <stdint.h>

typedef struct {
  float x;         /* the body's centre along the corridor [m] */
  float wall;      /* where the wall is [m] */
  float angle[2];  /* wheel angles, left and right [rad] */
  float rate[2];   /* commanded spin rates [rad/s] */
  uint32_t last_ms; /* the clock at the last update [ms] */
} plant;

void plant_start(plant *robot, float wall, uint32_t now_ms);
/* Move by the rates commanded until now. */
void plant_advance(plant *robot, uint32_t now_ms);
void plant_motors(plant *robot, const float *rates);
/* Sonar range [m] and bumper (0/1). */
void plant_sensors(const plant *robot, float *values);
void plant_encoders(const plant *robot, int32_t *counts);

#endif
