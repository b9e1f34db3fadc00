# expect: clean
# A car parks forwards in a bay on the right of its street (book §7.2.8 and §7.3): the plan is
# two straight legs — the street's lane, then the bay's centre line — joined by the
# curvature-steady trigonometric turn of radius R (C19.4), chosen for the car's footprint
# (C19.5, checked in the README and the test); the Ljapunov-stable path tracker drives the legs
# (C20) and `navigation.curvature_turn` the turn; Ackermann inverse kinematics (book §2.3.3)
# turns the fused (v, omega) into the steering angle and the drive's spin rate.
ib2c: 1
network: ackermann_parking
doc: Parks a car-like robot forwards in a bay along a planned path of two legs and a curvature-steady turn.
dt: 0.02
robot: robot.yaml

inputs:
  x:       {unit: m, range: [-1, 6], doc: rear-axle midpoint east}
  y:       {unit: m, range: [-3, 1], doc: rear-axle midpoint north}
  theta:   {unit: rad, range: [-3.1416, 3.1416], doc: heading}
  goal_x:  {unit: m, range: [-1, 6], doc: the parking point in the bay from the mission}
  goal_y:  {unit: m, range: [-3, 1]}
  start_x: {unit: m, range: [-1, 6], doc: where the car started from (the street leg begins there)}

params:
  lane_y: 0.0              # the street's lane, the first leg [m]
  bay_heading: -1.5708     # heading of the second leg, into the bay: a right turn [rad]
  heading_band: 0.15       # heading error to the bay's leg at which its tracking starts [rad]
  d_slow: 0.25             # distance before the parking point at which slowing down starts [m]
  d_stop: 0.005            # distance before it from which the car stands [m]

behaviours:
  # ---- the plan: two legs meeting at the corner (goal_x, lane_y), a turn between them ------
  turn_plan:                   # where the turn leaves the lane: a leg length p before the corner
    stimulation: 1
    inputs: {gx: goal_x}
    params:                    # R: the car's smallest radius l / tan(max_steer) and a margin
      turn_radius: robot.drive.wheelbase / tan(robot.limits.max_steer) + 0.05
    outputs:
      # α = half the heading change; x0 = (π/2) R tan α (7.24); p = x0 / cos α
      start_x: gx - 1.5707963 * turn_radius * tan(0.5 * abs(bay_heading)) / cos(0.5 * abs(bay_heading))
    rating: 0
    activity: iota

  plan:                        # the leg to track, and which part of the path the car is on
    stimulation: turn_plan
    inputs: {px: x, h: theta, gx: goal_x, gy: goal_y, sx: turn_plan.start_x, x0: start_x}
    state:                     # latched, so a heading corrected in the bay never restarts the turn
      turning: {init: 0, range: [0, 1], next: "select(px >= sx, 1, turning)"}
      in_bay: {init: 0, range: [0, 1], next: "select(turning > 0.5 and abs(wrap_angle(h - bay_heading)) <= heading_band, 1, in_bay)"}
    outputs:
      from_x: select(in_bay > 0.5, gx, x0)
      from_y: lane_y
      to_x: gx
      to_y: select(in_bay > 0.5, gy, lane_y)
      turn: wrap_angle(bay_heading)
    derived:
      street: iota * (1 - turning)
      curve: iota * turning * (1 - in_bay)
      bay: iota * in_bay
    rating: 0
    activity: iota

  # ---- driving the plan ---------------------------------------------------------------------
  track:                       # (v, omega) onto the current leg (book §7.3)
    skill: navigation.path_tracker
    stimulation: plan
    inhibition: [plan.derived.curve, park]
    inputs: {x: x, y: y, heading: theta, from_x: plan.from_x, from_y: plan.from_y,
             to_x: plan.to_x, to_y: plan.to_y}
    params: {path_speed: 0.3, max_speed: 0.3, min_speed: 0.2, max_rate: 0.45, lead: 0.3,
             q0: 4.0, q1: 4.0, error_tolerance: 0.3}

  turn:                        # the trigonometric curve between the legs (book §7.2.8)
    skill: navigation.curvature_turn
    stimulation: plan.derived.curve
    inputs: {angle: plan.turn}
    params: {speed: 0.3, radius: robot.drive.wheelbase / tan(robot.limits.max_steer) + 0.05,
             start_threshold: 0.5}

  park:                        # v = omega = 0 at the parking point, growing as it comes near
    stimulation: plan.derived.bay
    inputs: {px: x, py: y, gx: goal_x, gy: goal_y}
    outputs: {v: 0, omega: 0}
    # the distance still to go along the bay's leg, negative past the parking point; the
    # slowing down alone would only approach it, so the car stands within d_stop of it
    rating: select((gx - px) * cos(bay_heading) + (gy - py) * sin(bay_heading) <= d_stop, 1, ramp((gx - px) * cos(bay_heading) + (gy - py) * sin(bay_heading), d_slow, 0))
    activity: iota * rating

  # ---- fallbacks: no stale command when nothing is active -----------------------------------
  hold_v:
    stimulation: 1
    inhibition: [track, turn]
    outputs: {v: 0}
    rating: 0
    activity: 0.02 * iota

  hold_omega:
    stimulation: 1
    inhibition: [track, turn]
    outputs: {omega: 0}
    rating: 0
    activity: 0.02 * iota

  # ---- fusion: one per degree of freedom --------------------------------------------------
  fuse_v:
    fusion: weighted_average
    channels: [track, turn, park, hold_v]
    fuse: [v]
    stimulation: 1

  fuse_omega:
    fusion: weighted_average
    channels: [track, turn, park, hold_omega]
    fuse: [omega]
    stimulation: 1

actuation:
  wheels:
    skill: kinematics.ackermann.inverse
    inputs: {v: fuse_v.v, omega: fuse_omega.omega}
    params: {wheelbase: robot.drive.wheelbase, wheel_radius: robot.drive.wheel_radius,
             max_wheel_rate: robot.limits.max_wheel_rate, max_steer: robot.limits.max_steer}

outputs:
  steer: {from: wheels.steer, unit: rad}
  speed: {from: wheels.speed, unit: rad/s}
