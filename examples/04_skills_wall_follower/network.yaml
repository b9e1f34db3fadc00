# expect: clean
# Follows the wall on its right at a set distance and stops before the obstacle ahead, built
# from library skills: odometry (sensing) → behaviour skills coordinated by fusion behaviours →
# differential inverse kinematics (actuation) → wheel spin rates. Layered by the design
# guidelines of book §8.3.5: one fusion per degree of freedom (forward speed v, yaw rate
# omega), each degree of freedom with a positive and a negative path, safety behaviours
# inhibiting the layer above, fallbacks so that no stale command survives.
ib2c: 1
network: skills_wall_follower
doc: Follows the wall on its right at a set distance with library skills and stops safely before obstacles.
dt: 0.02
robot: robot.yaml

inputs:
  front:       {unit: m, range: [0, 12], doc: clearance ahead (±25°)}
  front_left:  {unit: m, range: [0, 12]}
  front_right: {unit: m, range: [0, 12]}
  wall:        {unit: m, range: [0, 12], doc: clearance to the followed wall on the right}
  rear:        {unit: m, range: [0, 12]}
  bump:        {unit: "1", range: [0, 1]}
  left_ticks:  {unit: "1", doc: cumulative count of the left wheel encoder}
  right_ticks: {unit: "1", doc: cumulative count of the right wheel encoder}
  go:          {kind: activity}

params:
  v_cruise: 0.3         # cruising speed [m/s]
  d_seen: 0.75          # a wall nearer than this is fully followed [m]
  d_lost: 1.5           # a wall farther than this is not followed [m]
  wall_direction: 0.0   # direction of the wall in the odometry frame (the start heading) [rad]
  d_veer: 0.22          # clearance at which turning away from a side starts [m]
  d_close: 0.10         # clearance at which turning away is at full strength [m]

sensing:
  odometry:
    skill: localization.odometry
    inputs: {left_ticks: left_ticks, right_ticks: right_ticks}
    params: {ticks_per_revolution: 2048, wheel_radius: 0.05, track_width: 0.30}

behaviours:
  # ---- perception: where the wall is, and how well it is seen ------------------------------
  see_wall:                    # discontent when no wall is in view; stimulates the follower
    stimulation: go
    inputs: {d: wall, theta: odometry.theta}
    outputs:
      distance: d
      angle: wrap_angle(wall_direction - theta)
    rating: ramp(d, d_seen, d_lost)
    activity: iota * (1 - rating)

  # ---- layer 1: wall following (yaw rate) ------------------------------------------------
  follow_wall:                 # omega of either sign: a feedback law on distance and angle
    skill: behaviour.keep_wall_distance
    stimulation: see_wall
    inhibition: [veer_left, veer_right]
    inputs: {wall_distance: see_wall.distance, wall_angle: see_wall.angle}
    params: {d_target: 0.45, side: -1, k_distance: 3.0, k_angle: 1.5, omega_max: 0.8,
             distance_tolerance: 0.2, angle_tolerance: 0.4}

  # ---- layer 1: cruising (forward speed) ---------------------------------------------------
  cruise:                      # v > 0
    stimulation: go
    inhibition: [stop_ahead, emergency_stop]
    outputs: {v: v_cruise}
    rating: 0
    activity: iota

  # ---- layer 2: obstacle avoidance (yaw rate) ----------------------------------------------
  veer_left:                   # omega > 0: away from something close on the front right
    stimulation: 1
    inputs: {fr: front_right}
    outputs: {omega: 1.2}
    rating: ramp(fr, d_veer, d_close)
    activity: iota * rating

  veer_right:                  # omega < 0: away from something close on the front left
    stimulation: 1
    inputs: {fl: front_left}
    outputs: {omega: -1.2}
    rating: ramp(fl, d_veer, d_close)
    activity: iota * rating

  # ---- layer 3: safety (forward speed) -----------------------------------------------------
  stop_ahead:                  # v = 0, growing as the obstacle ahead comes near
    skill: behaviour.stop_at_distance
    stimulation: 1
    inputs: {distance: front}
    params: {d_stop: 0.25, d_slow: 0.9}

  emergency_stop:              # v = 0 at once when any sector is almost touched
    skill: behaviour.emergency_stop
    stimulation: 1
    inputs: {distance_left: front_left, distance_front: front, distance_right: front_right}
    params: {stop_distance: 0.10, margin: 0.04}

  back_off:                    # v < 0 after a contact, if there is room behind
    stimulation: 1
    inputs: {b: bump, r: rear}
    outputs: {v: -0.08}
    rating: b
    activity: iota * rating * ramp(r, 0.05, 0.3)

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
    channels: [cruise, stop_ahead, emergency_stop, back_off, hold_speed]
    fuse: [v]
    stimulation: 1

  fuse_omega:
    fusion: weighted_average
    channels: [follow_wall, veer_left, veer_right, hold_heading]
    fuse: [omega]
    stimulation: 1

actuation:
  wheels:
    skill: kinematics.differential.inverse
    inputs: {v: fuse_v.v, omega: fuse_omega.omega}
    params: {track_width: 0.30, wheel_radius: 0.05}

outputs:
  left:  {from: wheels.left, unit: rad/s}
  right: {from: wheels.right, unit: rad/s}
