# expect: clean
# An omnidirectional base with three steered wheels (CROMSCI, book §2.2.2) tours four goals on
# straight lines while it keeps facing a pillar: translation and rotation are independent, so
# each of the three degrees of freedom (vx, vy, omega) has its own task, a positive and a
# negative path and one fusion (book §8.3.5). The inverse kinematics of the three steered
# wheels (eqs. 2.25–2.27) turns the fused body velocity into rolling directions and spin rates.
ib2c: 1
network: omni_steered
doc: Drives an omnidirectional base with three steered wheels straight from goal to goal while it keeps facing a pillar.
dt: 0.02
robot: robot.yaml

inputs:
  goal_distance: {unit: m, range: [0, 8], doc: distance to the current goal}
  goal_bearing:  {unit: rad, range: [-3.1416, 3.1416], doc: direction of the goal in the body frame}
  x:             {unit: m, range: [-3, 3], doc: position east}
  y:             {unit: m, range: [-3, 3], doc: position north}
  heading:       {unit: rad, range: [-3.1416, 3.1416], doc: compass heading}
  go:            {kind: activity, doc: 1 while a goal remains}

params:
  v_max: 0.4            # cruising speed along the straight line [m/s]
  k_goal: 1.2           # speed per metre of goal distance near the goal [1/s]
  axis_band: 0.05       # share of the speed at which an axis is driven at full strength [1]
  pillar_x: 0.0         # the pillar the base keeps facing [m]
  pillar_y: 0.0
  k_face: 6.0           # yaw rate per radian of the pillar's bearing [1/s]
  omega_max: 1.2        # largest yaw rate [rad/s]
  face_band: 0.05       # pillar bearing at which turning is at full strength [rad]

behaviours:
  # ---- vx and vy: straight to the goal, the velocity split along the body axes ------------
  approach_ahead:              # vx > 0: the goal lies in front of the lateral axis
    stimulation: go
    inputs: {d: goal_distance, b: goal_bearing}
    outputs:
      vx: min(v_max, k_goal * d) * max(cos(b), 0)
    rating: ramp(cos(b), 0, axis_band)
    activity: iota * rating

  approach_behind:             # vx < 0: the goal lies behind
    stimulation: go
    inputs: {d: goal_distance, b: goal_bearing}
    outputs:
      vx: -min(v_max, k_goal * d) * max(-cos(b), 0)
    rating: ramp(-cos(b), 0, axis_band)
    activity: iota * rating

  approach_left:               # vy > 0: the goal lies to the left
    stimulation: go
    inputs: {d: goal_distance, b: goal_bearing}
    outputs:
      vy: min(v_max, k_goal * d) * max(sin(b), 0)
    rating: ramp(sin(b), 0, axis_band)
    activity: iota * rating

  approach_right:              # vy < 0: the goal lies to the right
    stimulation: go
    inputs: {d: goal_distance, b: goal_bearing}
    outputs:
      vy: -min(v_max, k_goal * d) * max(-sin(b), 0)
    rating: ramp(-sin(b), 0, axis_band)
    activity: iota * rating

  hold_vx:
    stimulation: 1
    outputs: {vx: 0}
    rating: 0
    activity: 0.02 * iota

  hold_vy:
    stimulation: 1
    outputs: {vy: 0}
    rating: 0
    activity: 0.02 * iota

  # ---- omega: face the pillar, whatever the translation does -------------------------------
  face_left:                   # omega > 0: the pillar lies to the left of the heading
    stimulation: 1
    inputs: {px: x, py: y, h: heading}
    outputs:
      omega: min(k_face * max(wrap_angle(atan2(pillar_y - py, pillar_x - px) - h), 0), omega_max)
    rating: ramp(wrap_angle(atan2(pillar_y - py, pillar_x - px) - h), 0, face_band)
    activity: iota * rating

  face_right:                  # omega < 0: the pillar lies to the right
    stimulation: 1
    inputs: {px: x, py: y, h: heading}
    outputs:
      omega: -min(k_face * max(wrap_angle(h - atan2(pillar_y - py, pillar_x - px)), 0), omega_max)
    rating: ramp(wrap_angle(h - atan2(pillar_y - py, pillar_x - px)), 0, face_band)
    activity: iota * rating

  hold_omega:
    stimulation: 1
    outputs: {omega: 0}
    rating: 0
    activity: 0.02 * iota

  # ---- fusion: one per degree of freedom --------------------------------------------------
  fuse_vx:
    fusion: weighted_average
    channels: [approach_ahead, approach_behind, hold_vx]
    fuse: [vx]
    stimulation: 1

  fuse_vy:
    fusion: weighted_average
    channels: [approach_left, approach_right, hold_vy]
    fuse: [vy]
    stimulation: 1

  fuse_omega:
    fusion: weighted_average
    channels: [face_left, face_right, hold_omega]
    fuse: [omega]
    stimulation: 1

actuation:
  wheels:
    skill: kinematics.omni_steered.inverse
    inputs: {vx: fuse_vx.vx, vy: fuse_vy.vy, omega: fuse_omega.omega}
    params: {wheel_distance: 0.22, wheel_radius: 0.06, max_wheel_rate: 10.0}

outputs:
  steer1: {from: wheels.steer1, unit: rad}
  steer2: {from: wheels.steer2, unit: rad}
  steer3: {from: wheels.steer3, unit: rad}
  speed1: {from: wheels.speed1, unit: rad/s}
  speed2: {from: wheels.speed2, unit: rad/s}
  speed3: {from: wheels.speed3, unit: rad/s}
