/* The wiring of the `sonar_cruise` controller: sonar_cruise_binding.h. */
#include "sonar_cruise_binding.h"

#include "sonar_cruise_c.h"

/* 8-aligned storage for Controller<float>; onboard_start faults if the controller needs more */
static uint64_t storage[64];

static const onboard_controller CONTROLLER = {
    ib2c_sonar_cruise_f_init, ib2c_sonar_cruise_f_step, ib2c_sonar_cruise_f_set_param_at,
    ib2c_sonar_cruise_f_get_param_at, ib2c_sonar_cruise_f_set_period};
/* the controller's inputs in its column order: sonar, bumper */
static const onboard_input INPUTS[] = {{"sonar", IB2C_SENSOR, 0}, {"bumper", IB2C_SENSOR, 1}};
static const char *const OUTPUTS[] = {"left", "right"};
static const char *const MOTORS[] = {"motor.left", "motor.right"};
static const char *const ENCODERS[] = {"wheels.left", "wheels.right"};

const onboard_binding SONAR_CRUISE = {
    "sonar_cruise_onboard", &CONTROLLER, storage, sizeof storage, INPUTS, 2, OUTPUTS, MOTORS, 2,
    12.0f, ENCODERS, 2, 2, 20};
