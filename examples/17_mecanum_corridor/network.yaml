# expect: clean
# A Mecanum platform slides sideways through a corridor barely deeper than it is long: three
# degrees of freedom (vx, vy, omega), each with a positive and a negative path and one fusion
# per degree of freedom (book §8.3.5), then the Mecanum inverse kinematics (book §2.2.3,
# corrected) to the four wheels. vy carries the task; vx centres the body between the walls
# ahead and behind; omega holds the heading along the corridor.
ib2c: 1
network: mecanum_corridor
doc: Slides a Mecanum base sideways along a corridor, centred and at a constant heading, and stops before its end.
dt: 0.02
robot: robot.yaml

inputs:
  front:   {unit: m, range: [0, 8], doc: clearance ahead (±25°) to a corridor wall}
  rear:    {unit: m, range: [0, 8], doc: clearance behind to the other corridor wall}
  travel:  {unit: m, range: [0, 8], doc: clearance in the direction of travel (left)}
  heading: {unit: rad, range: [-3.1416, 3.1416], doc: compass heading}
  go:      {kind: activity}

params:
  v_slide: 0.35          # sideways cruising speed [m/s]
  d_slow: 0.7            # clearance ahead at which slowing down starts [m]
  d_stop: 0.25           # clearance ahead at which the platform stands [m]
  d_close: 0.12          # clearance ahead at which backing off is at full strength [m]
  k_centre: 1.5          # forward speed per metre of off-centre [1/s]
  centre_band: 0.10      # off-centre at which centring is at full strength [m]
  corridor_heading: 0.0  # heading that keeps the body across the corridor [rad]
  k_heading: 2.0         # yaw rate per radian of heading error [1/s]
  heading_band: 0.1      # heading error at which turning is at full strength [rad]

behaviours:
  # ---- vy: the task -----------------------------------------------------------------------
  slide_left:                  # vy > 0: along the corridor
    stimulation: go
    inhibition: [stop_at_end]
    outputs: {vy: v_slide}
    rating: 0
    activity: iota

  stop_at_end:                 # vy = 0, growing as the end wall comes near
    stimulation: 1
    inputs: {d: travel}
    outputs: {vy: 0}
    rating: ramp(d, d_slow, d_stop)
    activity: iota * rating

  back_off_right:              # vy < 0: away from an end wall that came too close
    stimulation: 1
    inputs: {d: travel}
    outputs: {vy: -0.08}
    rating: ramp(d, d_stop, d_close)
    activity: iota * rating

  hold_vy:
    stimulation: 1
    outputs: {vy: 0}
    rating: 0
    activity: 0.02 * iota

  # ---- vx: centred between the walls ahead and behind -------------------------------------
  centre_forward:              # vx > 0 when the wall behind is nearer than the one ahead
    stimulation: 1
    inputs: {f: front, b: rear}
    outputs:
      vx: k_centre * max(0.5 * (f - b), 0)
    rating: ramp(0.5 * (f - b), 0, centre_band)
    activity: iota * rating

  centre_backward:             # vx < 0 when the wall ahead is nearer
    stimulation: 1
    inputs: {f: front, b: rear}
    outputs:
      vx: -k_centre * max(0.5 * (b - f), 0)
    rating: ramp(0.5 * (b - f), 0, centre_band)
    activity: iota * rating

  hold_vx:
    stimulation: 1
    outputs: {vx: 0}
    rating: 0
    activity: 0.05 * iota

  # ---- omega: the heading along the corridor ----------------------------------------------
  turn_left:                   # omega > 0 when the heading lags the corridor's
    stimulation: 1
    inputs: {h: heading}
    outputs:
      omega: k_heading * max(wrap_angle(corridor_heading - h), 0)
    rating: ramp(wrap_angle(corridor_heading - h), 0, heading_band)
    activity: iota * rating

  turn_right:                  # omega < 0 when the heading leads the corridor's
    stimulation: 1
    inputs: {h: heading}
    outputs:
      omega: -k_heading * max(wrap_angle(h - corridor_heading), 0)
    rating: ramp(wrap_angle(h - corridor_heading), 0, heading_band)
    activity: iota * rating

  hold_omega:
    stimulation: 1
    outputs: {omega: 0}
    rating: 0
    activity: 0.05 * iota

  # ---- fusion: one per degree of freedom --------------------------------------------------
  fuse_vx:
    fusion: weighted_average
    channels: [centre_forward, centre_backward, hold_vx]
    fuse: [vx]
    stimulation: 1

  fuse_vy:
    fusion: weighted_average
    channels: [slide_left, stop_at_end, back_off_right, hold_vy]
    fuse: [vy]
    stimulation: 1

  fuse_omega:
    fusion: weighted_average
    channels: [turn_left, turn_right, hold_omega]
    fuse: [omega]
    stimulation: 1

actuation:
  wheels:
    skill: kinematics.mecanum.inverse
    inputs: {vx: fuse_vx.vx, vy: fuse_vy.vy, omega: fuse_omega.omega}
    params: {half_length: 0.20, half_width: 0.17, wheel_radius: 0.05, max_wheel_rate: 12.0}

outputs:
  front_left:  {from: wheels.front_left, unit: rad/s}
  front_right: {from: wheels.front_right, unit: rad/s}
  rear_left:   {from: wheels.rear_left, unit: rad/s}
  rear_right:  {from: wheels.rear_right, unit: rad/s}
