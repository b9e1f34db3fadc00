/* The wiring of examples/hardware/network.yaml (`sonar_cruise`) to the robot of
 * examples/hardware/robot.yaml: sensor value 0 is the sonar [m], 1 the bumper (0/1); encoder
 * counts 0 and 1 the left and right wheel; motor commands left, right [rad/s], at most 12. */
#ifndef SONAR_CRUISE_BINDING_H
#define SONAR_CRUISE_BINDING_H

#include "onboard.h"

extern const onboard_binding SONAR_CRUISE;

#endif
