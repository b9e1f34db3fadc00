# expect: clean
# The mapping explorer (06) that plans its way: the occupancy grid it builds from its laser scan
# feeds a global planner (book §7.1.1: A* on the grid, 8-connected, octile heuristic, obstacles
# grown by the robot's radius, cells never observed taken as free), and the Ljapunov-stable path
# tracker (book §7.3) follows the plan's current segment instead of the flagship's goal seeking
# and wall following. A wall the robot has not seen yet does not stop the plan; once the laser
# has seen it, the next plan, a second later, goes round it — through the doorway, if the robot
# has looked through it. Obstacle avoidance and safety stay reactive, on the sector clearances,
# as in the flagship, and inhibit the tracker where they act.
#
# `ib2c sim` draws the first and the last plan on the trajectory plot and reports the distance
# driven against the first plan and against the shortest path the world allows the body.
ib2c: 1
network: planned_explorer
doc: The mapping explorer steering to the waypoints an A* planner finds on the occupancy grid it builds.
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
  d_halt: 0.07       # clearance of the emergency stop [m]
  d_stop: 0.12       # clearance where forward motion has stopped [m]
  d_slow: 0.65       # clearance where slowing down starts [m]
  d_turn: 0.40       # clearance where turning away starts [m]
  d_side: 0.30       # side clearance where turning away starts [m]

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
  # ---- mapping: the house as an occupancy grid and a sector map, from the estimate ----------
  occupancy:                   # 170 × 130 cells of 5 cm over the house, at the laser's 10 Hz
    skill: mapping.occupancy_grid
    every: 5
    inputs: {ranges: laser, x: pose.x, y: pose.y, theta: pose.theta}
    params:
      columns: 170
      rows: 130
      resolution: 0.05
      origin_x: -0.225
      origin_y: -0.225
      max_range: robot.sensors.laser.max_range
      first_angle: -robot.sensors.laser.field_of_view / 2
      angle_increment: robot.sensors.laser.field_of_view / (robot.sensors.laser.beams - 1)
      mount_x: robot.sensors.laser.pose[0]
      mount_y: robot.sensors.laser.pose[1]
      mount_yaw: robot.sensors.laser.pose[2]
  plan:                        # A* on the grid, a new plan every second, waypoints 0.4 m apart
    skill: navigation.grid_planner
    every: 5
    inputs: {occupancy: occupancy.occupancy, x: pose.x, y: pose.y, theta: pose.theta,
             goal_x: goal_x, goal_y: goal_y}
    params: {columns: 170, rows: 130, resolution: 0.05, origin_x: -0.225, origin_y: -0.225,
             waypoints: 64, method: 0, robot_radius: 0.24, occupied_threshold: 0.65,
             unknown_blocked: 0, waypoint_spacing: 0.4, waypoint_reach: 0.3, replan_every: 10,
             goal_tolerance: 0.45}

behaviours:
  # ---- layer 1: following the plan ------------------------------------------------------
  track:                       # (v, omega) onto the plan's current segment (book §7.3)
    skill: navigation.path_tracker
    stimulation: go
    inhibition: [slow_down, emergency_stop, avoid_left, avoid_right]
    inputs: {x: pose.x, y: pose.y, heading: pose.theta, from_x: plan.from_x,
             from_y: plan.from_y, to_x: plan.to_x, to_y: plan.to_y}
    params: {path_speed: 0.35, max_speed: 0.35, min_speed: 0.05, max_rate: 1.4, lead: 0.5,
             q0: 1.0, q1: 2.0, error_tolerance: 0.5}

  # ---- layer 3: obstacle avoidance --------------------------------------------------------
  avoid_left:                  # omega > 0: turn away from obstacles on the right (or ahead)
    stimulation: 1
    inputs: {f: clearance.front, fl: clearance.front_left, fr: clearance.front_right,
             r: clearance.right}
    outputs: {omega: w_max}
    rating: max(ramp(fr, d_turn, d_stop), 0.5 * ramp(r, d_side, d_halt), select(fr <= fl + 0.05, ramp(f, d_turn, d_stop), 0))
    activity: iota * rating

  avoid_right:                 # omega < 0: turn away from obstacles on the left (or ahead)
    stimulation: 1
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
    channels: [track, slow_down, emergency_stop, back_off, hold_speed]
    fuse: [v]
    stimulation: 1

  fuse_omega:
    fusion: weighted_average
    channels: [track, avoid_left, avoid_right, hold_heading]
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
