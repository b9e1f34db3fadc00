# expect: clean
# Superposition (book §8.3.4): every behaviour proposes a unit direction vector (ux forward, uy
# to the left, in the body frame) and its activity is the vector's scale; a weighted-sum fusion
# adds the vectors component by component, u = Σ a_c·u_c / max a_c (eq. 8.18), and a
# behaviour stimulated by the fusion turns the sum into a speed and a turn rate.
ib2c: 1
network: superposition
doc: Drives to the goal along the sum of an attraction to it and repulsions from obstacles.
dt: 0.05

inputs:
  goal_bearing:  {unit: rad, range: [-3.1416, 3.1416]}
  goal_distance: {unit: m, range: [0, 8]}
  ahead_left:    {unit: m, range: [0, 8]}
  ahead_right:   {unit: m, range: [0, 8]}
  front_left:    {unit: m, range: [0, 8]}
  front_right:   {unit: m, range: [0, 8]}

params:
  near: {value: 0.2, unit: m}    # a repulsion has its full scale at this clearance
  far: {value: 1.0, unit: m}     # ... and none from this clearance on
  # A repulsion pushes at right angles to the obstacle's bearing, away from its side (a
  # push straight back cancels the attraction in front of an obstacle and stalls the robot).
  ahead_push: {value: 1.3526, unit: rad}   # 90° − 12.5°, the ahead sectors' middle
  side_push: {value: 0.7418, unit: rad}    # 90° − 47.5°, the front_left sector's middle

behaviours:
  attract:                   # toward the goal, at half scale
    stimulation: 1
    inputs: {e: goal_bearing}
    outputs: {ux: cos(e), uy: sin(e)}
    rating: abs(e) / 3.1416
    activity: 0.5 * iota

  repel_ahead_left:          # an obstacle ahead on the left pushes to the right
    stimulation: 1
    inputs: {d: ahead_left}
    outputs: {ux: cos(ahead_push), uy: -sin(ahead_push)}
    rating: ramp(d, far, near)
    activity: iota * rating

  repel_ahead_right:         # ... and one ahead on the right to the left
    stimulation: 1
    inputs: {d: ahead_right}
    outputs: {ux: cos(ahead_push), uy: sin(ahead_push)}
    rating: ramp(d, far, near)
    activity: iota * rating

  repel_left:                # an obstacle on the front left pushes to the right
    stimulation: 1
    inputs: {d: front_left}
    outputs: {ux: cos(side_push), uy: -sin(side_push)}
    rating: ramp(d, far, near)
    activity: iota * rating

  repel_right:               # ... and one on the front right to the left
    stimulation: 1
    inputs: {d: front_right}
    outputs: {ux: cos(side_push), uy: sin(side_push)}
    rating: ramp(d, far, near)
    activity: iota * rating

  field:                     # the superposed vector
    fusion: weighted_sum
    channels: [attract, repel_ahead_left, repel_ahead_right, repel_left, repel_right]
    fuse: [ux, uy]
    stimulation: 1

  follow:                    # the sum as a command: turn toward it, drive along its forward part
    stimulation: field
    inputs: {ux: field.ux, uy: field.uy, d: goal_distance}
    params: {v_max: 0.3, turn_gain: 1.5, omega_max: 1.5, arrive: 0.1, slow: 0.5}
    outputs:
      v: v_max * clamp(ux, 0, 1) * ramp(d, arrive, slow)
      omega: clamp(turn_gain * atan2(uy, ux), -omega_max, omega_max)
    rating: ramp(hypot(ux, uy), 1, 0)
    activity: iota

  halt:                      # fallback: standstill if the field ever had no say
    stimulation: 1
    outputs: {v: 0, omega: 0}
    rating: 0
    activity: 0.02 * iota

  drive:
    fusion: maximum
    channels: [follow, halt]
    fuse: [v, omega]
    stimulation: 1

outputs:
  v:     {from: drive.v, unit: m/s}
  omega: {from: drive.omega, unit: rad/s}
