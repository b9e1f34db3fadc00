# expect: clean
# The explorer: a robot put into a building it has no map of, with no goals and no access to its
# true pose. It localizes and maps at once (SLAM): an EKF of wheel odometry, gyro and compass
# corrected by scan-to-map position fixes (`slam.map_matcher`: each scan registered by ICP on
# the map of the scans before, §6.2.2), and an occupancy grid (book §5.2) built from that
# estimate. It chooses where to go by points of interest on the grid (book §7.2.5, Algorithm
# 7.11: the nearest frontier between explored and unexplored cells, found by flooding the
# explored free cells, §7.2.2), plans its way there by A* (§7.1.1) and follows the plan with
# the Ljapunov-stable path tracker (§7.3). Turning towards the plan, side clearance keeping,
# obstacle avoidance and safety stay reactive and fuse with the tracker per degree of freedom;
# a deadlock supervisor (book §8.3.5) backs the robot away when the turns hold it in balance.
# When no reachable frontier is left the output `explored` turns 1 and the robot stops:
# `ib2c sim --until explored` ends there and reports how much of the building the laser has
# seen.
ib2c: 1
network: explorer
doc: Explores an unknown building - EKF pose with scan-to-map fixes, occupancy grid, frontier points of interest, A* plans, reactive safety.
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
  start_x:     {unit: m, doc: "the pose the robot starts from, as the operator gives it"}
  start_y:     {unit: m}
  start_theta: {unit: rad}
  go:          {kind: activity}

params:
  v_max: 0.35        # cruising speed [m/s]
  w_max: 1.4         # turning rate [rad/s]
  w_look: 0.6        # turning rate while looking round without a plan [rad/s]
  w_follow: 0.6      # largest correction away from a wall alongside [rad/s]
  d_halt: 0.07       # clearance of the emergency stop [m]
  d_stop: 0.12       # clearance where forward motion has stopped [m]
  d_slow: 0.65       # clearance where slowing down starts [m]
  d_turn: 0.40       # clearance where turning away starts [m]
  d_side: 0.30       # side clearance where turning away starts [m]
  d_keep: 0.22       # side clearance kept while driving along a wall [m]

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

  # ---- localization: an EKF of wheel odometry, gyro and compass, with the map's fixes ------
  # (the fixes correct x and y only, the compass keeps the heading; ICP against keyframe
  # scans as in 07 made the pose worse: see the README)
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
  wheel_odometry:
    skill: kinematics.differential.forward
    inputs: {left: left_wheel.wheel_speed, right: right_wheel.wheel_speed}
    params: {track_width: robot.drive.track_width, wheel_radius: robot.drive.wheel_radius}
  heading_fix:
    skill: sensing.compass_heading
    inputs: {field_x: field_x, field_y: field_y}
    params: {declination: robot.sensors.compass.declination,
             hard_iron_x: "robot.sensors.compass.hard_iron[0]",
             hard_iron_y: "robot.sensors.compass.hard_iron[1]"}
  scan_fix:                    # the scan registered on the map: a position fix (§6.2.2)
    skill: slam.map_matcher
    inputs: {ranges: laser, x: {from: pose.x, delay: 1, init: .nan},
             y: {from: pose.y, delay: 1, init: .nan},
             theta: {from: pose.theta, delay: 1, init: .nan},
             v: wheel_odometry.v, omega: gyro}
    params:
      columns: 200               # the occupancy grid's cells, origin and resolution
      rows: 150
      resolution: 0.05
      origin_x: -0.25
      origin_y: -0.25
      max_range: robot.sensors.laser.max_range
      first_angle: -robot.sensors.laser.field_of_view / 2
      angle_increment: robot.sensors.laser.field_of_view / (robot.sensors.laser.beams - 1)
      mount_x: robot.sensors.laser.pose[0]
      mount_y: robot.sensors.laser.pose[1]
      mount_yaw: robot.sensors.laser.pose[2]
  pose:                        # odometry, gyro and compass in an EKF (book §4.7), corrected
    skill: localization.ekf    # by the map's position fixes (x and y only: Schmidt update)
    inputs: {v: wheel_odometry.v, omega: gyro, heading: heading_fix.heading,
             start_x: start_x, start_y: start_y, start_theta: start_theta,
             fix_x: scan_fix.x, fix_y: scan_fix.y, fix_sigma: scan_fix.sigma}
    params: {turn_rate_sigma: 0.01, heading_sigma: 0.02,
             initial_position_sigma: 0.05, initial_heading_sigma: 0.05,
             # the odometry's own error [m/s]: 2 cm/s, or the share of ticks the encoders
             # lose times 1 m/s when that is more (a robot file with a worn drive says so)
             speed_sigma: "max(0.02, robot.sensors.wheels.missed_tick_probability * 1.0)"}
  # ---- mapping: the building as an occupancy grid, from the estimated pose ----------------
  occupancy:                   # 200 × 150 cells of 5 cm: buildings up to 9.75 m × 7.25 m
    skill: mapping.occupancy_grid
    every: 5
    inputs: {ranges: laser, x: pose.x, y: pose.y, theta: pose.theta}
    params:
      columns: 200
      rows: 150
      resolution: 0.05
      origin_x: -0.25
      origin_y: -0.25
      max_range: robot.sensors.laser.max_range
      first_angle: -robot.sensors.laser.field_of_view / 2
      angle_increment: robot.sensors.laser.field_of_view / (robot.sensors.laser.beams - 1)
      mount_x: robot.sensors.laser.pose[0]
      mount_y: robot.sensors.laser.pose[1]
      mount_yaw: robot.sensors.laser.pose[2]

  # ---- exploration: the next point of interest, once a second ---------------------------
  explore:
    skill: navigation.frontier_explorer
    every: 50
    inputs: {occupancy: occupancy.occupancy, x: pose.x, y: pose.y}
    params: {columns: 200, rows: 150, resolution: 0.05, origin_x: -0.25, origin_y: -0.25,
             points: 64, robot_radius: 0.30, clearance: 0.35, min_unknown: 3,
             visited_radius: 0.5, reach: 0.35,
             choose_every: 1, patience: 6, give_up: 30}   # 30 s no nearer: abandoned;
             # 6 s without a frontier (look_round turns 3.6 rad meanwhile): explored
  plan:                        # A* to the point of interest, waypoints 0.4 m apart
    skill: navigation.grid_planner
    every: 5
    inputs: {occupancy: occupancy.occupancy, x: pose.x, y: pose.y, theta: pose.theta,
             goal_x: explore.goal_x, goal_y: explore.goal_y}
    # obstacles grown by 0.30 m: the body (0.18 m) keeps d_stop (0.12 m) on the plan, where
    # the avoidance lets the robot drive; grown by 0.24 m, the plan ran 0.05 m past a table's
    # edge and the avoidance held the robot against turning onto it (see the README)
    params: {columns: 200, rows: 150, resolution: 0.05, origin_x: -0.25, origin_y: -0.25,
             waypoints: 64, method: 0, robot_radius: 0.30, occupied_threshold: 0.65,
             unknown_blocked: 0, waypoint_spacing: 0.4, waypoint_reach: 0.3, replan_every: 10,
             goal_tolerance: 0.3}

behaviours:
  # ---- layer 1: following the plan to the point of interest --------------------------------
  track:                       # (v, omega) onto the plan's current segment (book §7.3)
    skill: navigation.path_tracker
    stimulation: go
    inhibition: [face_plan, look_round, finished, slow_down, emergency_stop, avoid_left,
                 avoid_right, unwedge]
    inputs: {x: pose.x, y: pose.y, heading: pose.theta, from_x: plan.from_x,
             from_y: plan.from_y, to_x: plan.to_x, to_y: plan.to_y}
    params: {path_speed: 0.3, max_speed: 0.3, min_speed: 0.05, max_rate: 1.4, lead: 0.5,
             q0: 1.0, q1: 2.0, error_tolerance: 0.5}

  face_plan:                   # v = 0: turn on the spot towards a waypoint far off the heading
    stimulation: go             # the round body turns on the spot safely: avoidance gives way
    inhibition: [finished]
    inputs: {b: plan.bearing, found: plan.found}   # b is NaN without a plan
    outputs: {v: 0, omega: "clamp(2 * select(found > 0.5, b, 0), -w_max, w_max)"}
    rating: ramp(abs(select(found > 0.5, b, 0)), 0.6, 1.4)
    activity: iota * rating

  look_round:                  # no plan yet (or none to this point): turn on the spot and look
    stimulation: go             # round (the side keeping and the avoidance give way, as to face_plan)
    inhibition: [finished]
    inputs: {found: plan.found}
    outputs: {v: 0, omega: w_look}
    rating: 1 - found
    activity: iota * (1 - found)

  finished:                    # nothing reachable is left to explore: stand still
    stimulation: go
    inputs: {done: explore.explored}
    outputs: {v: 0, omega: 0, explored: done}
    rating: done
    activity: iota * done

  # ---- layer 2: keeping off a wall alongside ------------------------------------------------
  keep_left:                   # omega < 0: away from a wall on the left that comes too close
    stimulation: go
    inhibition: [face_plan, look_round]
    inputs: {l: clearance.left}
    outputs: {omega: "-clamp(3 * (d_keep - l), 0, w_follow)"}
    rating: ramp(l, d_keep, d_keep - 0.1)
    activity: iota * rating

  keep_right:                  # omega > 0: away from a wall on the right
    stimulation: go
    inhibition: [face_plan, look_round]
    inputs: {r: clearance.right}
    outputs: {omega: "clamp(3 * (d_keep - r), 0, w_follow)"}
    rating: ramp(r, d_keep, d_keep - 0.1)
    activity: iota * rating

  # ---- layer 3: obstacle avoidance --------------------------------------------------------
  avoid_left:                  # omega > 0: turn away from obstacles on the right (or ahead)
    stimulation: 1
    inhibition: [face_plan, look_round]     # else both sides blocked cancel it, and face_plan, for good
    inputs: {f: clearance.front, fl: clearance.front_left, fr: clearance.front_right,
             r: clearance.right}
    outputs: {omega: w_max}
    rating: max(ramp(fr, d_turn, d_stop), 0.5 * ramp(r, d_side, d_halt), select(fr <= fl + 0.05, ramp(f, d_turn, d_stop), 0))
    activity: iota * rating

  avoid_right:                 # omega < 0: turn away from obstacles on the left (or ahead)
    stimulation: 1
    inhibition: [face_plan, look_round]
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

  # ---- supervision: a balance of the turns that holds the robot (book §8.3.5) ---------------
  deadlock:                    # two of face_plan, avoid_left, avoid_right active at once
    skill: behaviour.deadlock_detection   # while the robot neither drives nor turns
    stimulation: go
    inputs: {first_activity: face_plan.activity, second_activity: avoid_left.activity,
             third_activity: avoid_right.activity, speed: wheel_odometry.v, turn_rate: gyro}
    params: {activity_threshold: 0.3, speed_tolerance: 0.02, turn_rate_tolerance: 0.1,
             detection_time: 3.0, hold_time: 3.0}

  unwedge:                     # the reaction: back away from what holds the robot, if there
    stimulation: deadlock      # is room behind; the turns that cancel go on, the tracker waits
    inputs: {held: deadlock.hold_remaining, rear: clearance.rear}
    outputs: {v: -0.08, omega: 0}
    rating: min(held / 0.5, 1) * ramp(rear, 0.05, 0.3)
    activity: iota * rating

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

  hold_explored:               # the mission is not over until `finished` says so
    stimulation: 1
    outputs: {explored: 0}
    rating: 0
    activity: 0.02 * iota

  # ---- fusion: one per degree of freedom, and the mission's end ---------------------------
  fuse_v:
    fusion: weighted_average
    channels: [track, face_plan, look_round, finished, slow_down, emergency_stop, back_off,
               unwedge, hold_speed]
    fuse: [v]
    stimulation: 1

  fuse_omega:
    fusion: weighted_average
    channels: [track, face_plan, look_round, finished, keep_left, keep_right, avoid_left,
               avoid_right, unwedge, hold_heading]
    fuse: [omega]
    stimulation: 1

  fuse_explored:
    fusion: maximum
    channels: [finished, hold_explored]
    fuse: [explored]
    stimulation: 1

actuation:
  drive:                       # body command → wheel spin rates, within the motors' limit
    skill: kinematics.differential.inverse
    inputs: {v: fuse_v.v, omega: fuse_omega.omega}
    params: {track_width: robot.drive.track_width, wheel_radius: robot.drive.wheel_radius,
             max_wheel_rate: robot.limits.max_wheel_rate}

outputs:
  left:     {from: drive.left, unit: rad/s}
  right:    {from: drive.right, unit: rad/s}
  explored: {from: fuse_explored.explored, unit: "1", doc: 1 once no reachable frontier is left}
