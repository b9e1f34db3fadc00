# expect: clean
# A differential-drive robot that visits goals through a house of rooms and doorways, safely,
# with its whole controller in the network: raw sensor readings in, wheel spin rates out.
#
# Sensing (library skills): clearances of named sectors from the laser scan and the sonar
# ring, fused sector by sector; wheel speeds from the encoder counts and the body motion from
# the differential drive's forward kinematics; the pose from an extended Kalman filter that
# predicts with that speed and the gyro's turn rate and corrects with the compass heading,
# starting from the pose the operator gives; the goal's distance and bearing from that
# estimate. No reading comes from the simulator's truth.
#
# Behaviours, layered by the design guidelines of book §8.3.5: every degree of freedom
# (forward speed v, yaw rate omega) is split into a positive and a negative path, each a
# behaviour of its own, fused by weighted average; each layer's behaviours inhibit the ones of
# the layer above that would drive the other way. From the top: goal seeking, wall following,
# obstacle avoidance, safety (slow down, emergency stop, back off). Two behaviours remember
# (book §8.3.5, behaviour signals over time): face_goal, once the goal lies behind, turns on the
# spot until it is ahead, inhibiting the avoidance and wall following that would balance the
# turn at a jamb; detour, once the front and both sides of it have been boxed in for t_stuck,
# follows the wall on the goal's side until the goal is nearer than where the detour began.
#
# Actuation: the differential drive's inverse kinematics turns the fused (v, omega) into
# wheel spin rates within the motors' limit.
ib2c: 1
network: flagship_explorer
doc: Explores a room with obstacles and doorways by goal seeking, wall following, obstacle avoidance and an emergency stop.
dt: 0.02
robot: ../robots/diff_explorer.yaml

inputs:
  laser:       {unit: m, range: [0, 6], shape: [robot.sensors.laser.beams],
                doc: "range of every laser beam, right to left"}
  sonar:       {unit: m, range: [0, 10.5], shape: [robot.sensors.sonar.count],
                doc: "range of every sonar of the ring, counter-clockwise from ahead"}
  wheels:      {unit: "1", shape: [2], doc: cumulative encoder counts of the left and right wheel}
  gyro:        {unit: rad/s, range: [-5.3, 5.3], doc: yaw rate}
  field_x:     {unit: T, doc: magnetic field along the body x axis (compass)}
  field_y:     {unit: T, doc: magnetic field along the body y axis (compass)}
  bumper:      {unit: "1", range: [0, 1]}
  goal_x:      {unit: m, doc: the mission's current goal in the world frame}
  goal_y:      {unit: m}
  start_x:     {unit: m, doc: "the pose the robot starts from, as the operator gives it"}
  start_y:     {unit: m}
  start_theta: {unit: rad}
  go:          {kind: activity}

params:
  v_max: 0.35        # cruising speed [m/s]
  w_max: 1.4         # turning rate [rad/s]
  w_follow: 0.6      # largest correction while following a wall [rad/s]
  d_halt: 0.07       # clearance of the emergency stop [m]
  d_stop: 0.12       # clearance where forward motion has stopped [m]
  d_slow: 0.65       # clearance where slowing down starts [m]
  d_turn: 0.40       # clearance where turning away starts [m]
  d_side: 0.30       # wall distance kept while following [m]
  d_follow: 0.55     # a wall nearer than this is followed [m]
  t_stuck: 2.0       # boxed in ahead this long: a deadlock [s]
  t_detour: 40.0     # longest detour along a wall [s]

sensing:
  # ---- perception: clearances of named sectors ---------------------------------------------
  laser_sectors:
    skill: sensing.scan_clearances
    inputs: {ranges: laser}
    params:
      first_angle: -robot.sensors.laser.field_of_view / 2
      angle_increment: robot.sensors.laser.field_of_view / (robot.sensors.laser.beams - 1)
      mount_x: robot.sensors.laser.pose[0]
      mount_y: robot.sensors.laser.pose[1]
      mount_yaw: robot.sensors.laser.pose[2]
      body_radius: robot.body.radius
  sonar_sectors:
    skill: sensing.ring_clearances
    inputs: {ranges: sonar}
    params:
      first_angle: robot.sensors.sonar.first_angle
      ring_radius: robot.sensors.sonar.radius
      body_radius: robot.body.radius
  clearance:                   # the nearer of laser and sonar in every sector
    skill: sensing.clearance_fusion
    inputs: {first: laser_sectors.sectors, second: sonar_sectors.sectors}

  # ---- localization: odometry, gyro and compass in an EKF ----------------------------------
  left_wheel:
    skill: sensing.encoder_speed
    inputs:
      ticks: wheels[0]
    params: {ticks_per_revolution: robot.sensors.wheels.ticks_per_revolution,
             wheel_radius: robot.drive.wheel_radius}
  right_wheel:
    skill: sensing.encoder_speed
    inputs:
      ticks: wheels[1]
    params: {ticks_per_revolution: robot.sensors.wheels.ticks_per_revolution,
             wheel_radius: robot.drive.wheel_radius}
  odometry:
    skill: kinematics.differential.forward
    inputs: {left: left_wheel.wheel_speed, right: right_wheel.wheel_speed}
    params: {track_width: robot.drive.track_width, wheel_radius: robot.drive.wheel_radius}
  heading_fix:
    skill: sensing.compass_heading
    inputs: {field_x: field_x, field_y: field_y}
    params: {declination: robot.sensors.compass.declination,
             hard_iron_x: "robot.sensors.compass.hard_iron[0]",
             hard_iron_y: "robot.sensors.compass.hard_iron[1]"}
  pose:
    skill: localization.ekf
    inputs: {v: odometry.v, omega: gyro, heading: heading_fix.heading,
             start_x: start_x, start_y: start_y, start_theta: start_theta}
    params: {speed_sigma: 0.02, turn_rate_sigma: 0.01, heading_sigma: 0.02,
             initial_position_sigma: 0.05, initial_heading_sigma: 0.05}
  goal:                        # the goal as the estimate sees it
    skill: kinematics.relative_target
    inputs: {target_x: goal_x, target_y: goal_y, x: pose.x, y: pose.y, theta: pose.theta}

behaviours:
  # ---- layer 1: goal seeking -------------------------------------------------------------
  approach_goal:               # v > 0
    stimulation: go
    inhibition: [slow_down, emergency_stop, face_goal]
    inputs: {d: goal.distance}
    outputs: {v: v_max}
    rating: ramp(d, 0, 1)
    activity: iota

  seek_left:                   # omega > 0 when the goal lies to the left
    stimulation: go
    inhibition: [avoid_right, follow_left_out, follow_right_in, detour]
    inputs: {b: goal.bearing}
    outputs: {omega: "clamp(2 * b, 0, w_max)"}
    rating: ramp(b, 0, 0.5)
    activity: iota * ramp(b, 0.02, 0.2)

  seek_right:                  # omega < 0 when the goal lies to the right
    stimulation: go
    inhibition: [avoid_left, follow_right_out, follow_left_in, detour]
    inputs: {b: goal.bearing}
    outputs: {omega: "-clamp(-2 * b, 0, w_max)"}
    rating: ramp(b, 0, -0.5)
    activity: iota * ramp(b, -0.02, -0.2)

  face_goal:                   # v = 0: turn on the spot towards a goal behind, until it is ahead
    stimulation: go
    inhibition: [detour]
    inputs: {b: goal.bearing}
    outputs: {v: 0}
    rating: max(ramp(abs(b), 1.6, 1.9), turning)
    activity: iota * rating
    state:
      turning:                 # 1 from a goal behind until it is ahead: the turn is finished
        init: 0
        next: select(abs(b) >= 1.6, 1, select(abs(b) <= 0.3, 0, turning))
        range: [0, 1]

  detour:                      # boxed in: follow the wall on the goal's side until nearer the goal
    stimulation: go
    inputs: {f: clearance.front, fl: clearance.front_left, fr: clearance.front_right,
             d: goal.distance, b: goal.bearing}
    # twice an avoidance turn: in the corner both avoidance turns are at 1 and cancel, and the
    # turn away from the goal's side has to outweigh the one that remains
    outputs: {omega: "select(side > 0, 2 * w_max, -2 * w_max)"}
    rating: on
    activity: iota * on
    derived:
      wall_right: activity * select(side > 0, 1, 0)   # the goal was to the right
      wall_left: activity * select(side > 0, 0, 1)
      turn: activity * ramp(max(f, max(fl, fr)), d_turn, d_stop)   # boxed in: turn away
    state:
      stuck:                   # how long the front and both sides of it have been boxed in [s]
        init: 0
        next: "select(on > 0.5, 0, select(max(f, max(fl, fr)) < d_turn, min(stuck + dt, t_stuck), 0))"
        range: [0, 10]
      on:                      # 1 while detouring
        init: 0
        next: "select(on > 0.5, select(d < reach - 0.3 or age >= t_detour, 0, 1), select(stuck >= t_stuck, 1, 0))"
        range: [0, 1]
      reach:                   # the goal's distance when the detour began [m]
        init: 0
        next: select(on > 0.5, reach, d)
      side:                    # 1: the goal was to the right, the wall is kept on the right
        init: 0
        next: "select(on > 0.5, side, select(b < 0, 1, -1))"
        range: [-1, 1]
      age:                     # time detouring [s]
        init: 0
        next: "select(on > 0.5, min(age + dt, t_detour), 0)"
        range: [0, 100]

  # ---- layer 2: wall following, while the goal lies behind the wall -------------------------
  follow_left_in:              # omega > 0: back towards a wall on the left that falls behind
    stimulation: go
    inhibition: [avoid_right, face_goal]
    inputs: {l: clearance.left, b: goal.bearing, detouring: detour.derived.wall_left}
    outputs: {omega: "clamp(2 * (l - d_side), 0, w_follow)"}
    rating: ramp(l, d_side, d_side + 0.1) * max(detouring, ramp(l, d_follow, d_side) * ramp(b, 0.3, 0.8) * ramp(b, 1.6, 1.3))
    activity: iota * rating

  follow_left_out:             # omega < 0: away from a wall on the left that comes too close
    stimulation: go
    inhibition: [face_goal]
    inputs: {l: clearance.left, b: goal.bearing, detouring: detour.derived.wall_left}
    outputs: {omega: "-clamp(2 * (d_side - l), 0, w_follow)"}
    rating: max(ramp(b, 0.3, 0.8) * ramp(b, 1.6, 1.3), detouring) * ramp(l, d_side, d_side - 0.1)
    activity: iota * rating

  follow_right_in:             # omega < 0: back towards a wall on the right
    stimulation: go
    inhibition: [avoid_left, face_goal]
    inputs: {r: clearance.right, b: goal.bearing, detouring: detour.derived.wall_right}
    outputs: {omega: "-clamp(2 * (r - d_side), 0, w_follow)"}
    rating: ramp(r, d_side, d_side + 0.1) * max(detouring, ramp(r, d_follow, d_side) * ramp(b, -0.3, -0.8) * ramp(b, -1.6, -1.3))
    activity: iota * rating

  follow_right_out:            # omega > 0: away from a wall on the right
    stimulation: go
    inhibition: [face_goal]
    inputs: {r: clearance.right, b: goal.bearing, detouring: detour.derived.wall_right}
    outputs: {omega: "clamp(2 * (d_side - r), 0, w_follow)"}
    rating: max(ramp(b, -0.3, -0.8) * ramp(b, -1.6, -1.3), detouring) * ramp(r, d_side, d_side - 0.1)
    activity: iota * rating

  # ---- layer 3: obstacle avoidance --------------------------------------------------------
  avoid_left:                  # omega > 0: turn away from obstacles on the right (or ahead)
    stimulation: 1
    inhibition: [face_goal]
    inputs: {f: clearance.front, fl: clearance.front_left, fr: clearance.front_right,
             r: clearance.right}
    outputs: {omega: w_max}
    rating: max(ramp(fr, d_turn, d_stop), 0.5 * ramp(r, d_side, d_halt), select(fr <= fl + 0.05, ramp(f, d_turn, d_stop), 0))
    activity: iota * rating

  avoid_right:                 # omega < 0: turn away from obstacles on the left (or ahead)
    stimulation: 1
    inhibition: [face_goal]
    inputs: {f: clearance.front, fl: clearance.front_left, fr: clearance.front_right,
             l: clearance.left}
    outputs: {omega: -w_max}
    rating: max(ramp(fl, d_turn, d_stop), 0.5 * ramp(l, d_side, d_halt), select(fr <= fl + 0.05, 0, ramp(f, d_turn, d_stop)))
    activity: iota * rating

  # ---- layer 4: safety ------------------------------------------------------------------
  slow_down:                   # v = 0 near obstacles ahead; inhibits approaching
    stimulation: 1
    inputs: {f: clearance.front, fl: clearance.front_left, fr: clearance.front_right}
    outputs: {v: 0}
    rating: ramp(min(f, 2 * min(fl, fr)), d_slow, d_stop)
    activity: iota * rating

  emergency_stop:              # v = 0 at once on contact or almost-contact
    stimulation: 1
    inputs: {f: clearance.front, fl: clearance.front_left, fr: clearance.front_right,
             b: bumper}
    outputs: {v: 0}
    rating: max(b, ramp(min(f, min(fl, fr)), d_halt + 0.03, d_halt))
    activity: iota * rating

  back_off:                    # v < 0 after a contact, if there is room behind
    stimulation: 1
    inputs: {f: clearance.front, b: bumper, rear: clearance.rear}
    outputs: {v: -0.08}
    rating: max(b, ramp(f, d_halt, 0.03))
    activity: iota * rating * ramp(rear, 0.05, 0.3)

  # ---- fallbacks: no stale command when nothing is active -----------------------------------
  hold_speed:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: 0.02 * iota

  hold_heading:
    stimulation: 1
    outputs: {omega: 0}
    rating: 0
    activity: 0.05 * iota

  # ---- fusion: one per degree of freedom --------------------------------------------------
  fuse_v:
    fusion: weighted_average
    channels: [approach_goal, face_goal, slow_down, emergency_stop, back_off, hold_speed]
    fuse: [v]
    stimulation: 1

  fuse_omega:
    fusion: weighted_average
    channels: [seek_left, seek_right, detour.derived.turn, follow_left_in, follow_left_out,
               follow_right_in, follow_right_out, avoid_left, avoid_right, hold_heading]
    fuse: [omega]
    stimulation: 1

actuation:
  drive:                       # body command → wheel spin rates, within the motors' limit
    skill: kinematics.differential.inverse
    inputs: {v: fuse_v.v, omega: fuse_omega.omega}
    params: {track_width: robot.drive.track_width, wheel_radius: robot.drive.wheel_radius,
             max_wheel_rate: robot.limits.max_wheel_rate}

outputs:
  left:  {from: drive.left, unit: rad/s}
  right: {from: drive.right, unit: rad/s}
