# expect: clean
# A differential-drive robot that visits goals through a house of rooms and doorways, safely.
# Layered by the design guidelines of book §8.3.5: every degree of freedom (forward speed v,
# yaw rate omega) is split into a positive and a negative path, each a behaviour of its own,
# fused by weighted average; each layer's behaviours inhibit the ones of the layer above that
# would drive the other way. From the top: goal seeking, wall following, obstacle avoidance,
# safety (slow down, emergency stop, back off).
ib2c: 1
network: flagship_explorer
doc: Explores a room with obstacles and doorways by goal seeking, wall following, obstacle avoidance and an emergency stop.
dt: 0.02
robot: ../robots/diff_explorer.yaml

inputs:
  front:         {unit: m, range: [0, 12], doc: clearance ahead (±25°)}
  front_left:    {unit: m, range: [0, 12]}
  front_right:   {unit: m, range: [0, 12]}
  left:          {unit: m, range: [0, 12]}
  right:         {unit: m, range: [0, 12]}
  rear:          {unit: m, range: [0, 12]}
  bump:          {unit: "1", range: [0, 1]}
  goal_bearing:  {unit: rad, range: [-3.1416, 3.1416]}
  goal_distance: {unit: m, range: [0, 30]}
  go:            {kind: activity}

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

behaviours:
  # ---- layer 1: goal seeking -------------------------------------------------------------
  approach_goal:               # v > 0
    stimulation: go
    inhibition: [slow_down, emergency_stop, face_goal]
    inputs: {d: goal_distance}
    outputs: {v: v_max}
    rating: ramp(d, 0, 1)
    activity: iota

  seek_left:                   # omega > 0 when the goal lies to the left
    stimulation: go
    inhibition: [avoid_right, follow_left_out, follow_right_in]
    inputs: {b: goal_bearing}
    outputs: {omega: clamp(2 * b, 0, w_max)}
    rating: ramp(b, 0, 0.5)
    activity: iota * ramp(b, 0.02, 0.2)

  seek_right:                  # omega < 0 when the goal lies to the right
    stimulation: go
    inhibition: [avoid_left, follow_right_out, follow_left_in]
    inputs: {b: goal_bearing}
    outputs: {omega: -clamp(-2 * b, 0, w_max)}
    rating: ramp(b, 0, -0.5)
    activity: iota * ramp(b, -0.02, -0.2)

  face_goal:                   # v = 0: turn on the spot towards a goal far off the heading
    stimulation: go
    inhibition: [avoid_left, avoid_right, follow_left_in, follow_left_out, follow_right_in,
                 follow_right_out]
    inputs: {b: goal_bearing}
    outputs: {v: 0}
    rating: ramp(abs(b), 0.6, 1.4)
    activity: iota * rating

  # ---- layer 2: wall following, while the goal lies behind the wall -------------------------
  follow_left_in:              # omega > 0: back towards a wall on the left that falls behind
    stimulation: go
    inhibition: [avoid_right]
    inputs: {l: left, b: goal_bearing}
    outputs: {omega: clamp(2 * (l - d_side), 0, w_follow)}
    rating: ramp(l, d_follow, d_side) * ramp(b, 0.3, 0.8) * ramp(l, d_side, d_side + 0.1)
    activity: iota * rating

  follow_left_out:             # omega < 0: away from a wall on the left that comes too close
    stimulation: go
    inputs: {l: left, b: goal_bearing}
    outputs: {omega: -clamp(2 * (d_side - l), 0, w_follow)}
    rating: ramp(b, 0.3, 0.8) * ramp(l, d_side, d_side - 0.1)
    activity: iota * rating

  follow_right_in:             # omega < 0: back towards a wall on the right
    stimulation: go
    inhibition: [avoid_left]
    inputs: {r: right, b: goal_bearing}
    outputs: {omega: -clamp(2 * (r - d_side), 0, w_follow)}
    rating: ramp(r, d_follow, d_side) * ramp(b, -0.3, -0.8) * ramp(r, d_side, d_side + 0.1)
    activity: iota * rating

  follow_right_out:            # omega > 0: away from a wall on the right
    stimulation: go
    inputs: {r: right, b: goal_bearing}
    outputs: {omega: clamp(2 * (d_side - r), 0, w_follow)}
    rating: ramp(b, -0.3, -0.8) * ramp(r, d_side, d_side - 0.1)
    activity: iota * rating

  # ---- layer 3: obstacle avoidance --------------------------------------------------------
  avoid_left:                  # omega > 0: turn away from obstacles on the right (or ahead)
    stimulation: 1
    inputs: {f: front, fl: front_left, fr: front_right, r: right}
    outputs: {omega: w_max}
    rating: max(ramp(fr, d_turn, d_stop), 0.5 * ramp(r, d_side, d_halt), select(fr <= fl + 0.05, ramp(f, d_turn, d_stop), 0))
    activity: iota * rating

  avoid_right:                 # omega < 0: turn away from obstacles on the left (or ahead)
    stimulation: 1
    inputs: {f: front, fl: front_left, fr: front_right, l: left}
    outputs: {omega: -w_max}
    rating: max(ramp(fl, d_turn, d_stop), 0.5 * ramp(l, d_side, d_halt), select(fr <= fl + 0.05, 0, ramp(f, d_turn, d_stop)))
    activity: iota * rating

  # ---- layer 4: safety ------------------------------------------------------------------
  slow_down:                   # v = 0 near obstacles ahead; inhibits approaching
    stimulation: 1
    inputs: {f: front, fl: front_left, fr: front_right}
    outputs: {v: 0}
    rating: ramp(min(f, 2 * min(fl, fr)), d_slow, d_stop)
    activity: iota * rating

  emergency_stop:              # v = 0 at once on contact or almost-contact
    stimulation: 1
    inputs: {f: front, fl: front_left, fr: front_right, b: bump}
    outputs: {v: 0}
    rating: max(b, ramp(min(f, min(fl, fr)), d_halt + 0.03, d_halt))
    activity: iota * rating

  back_off:                    # v < 0 after a contact, if there is room behind
    stimulation: 1
    inputs: {f: front, b: bump, rear: rear}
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
    channels: [seek_left, seek_right, follow_left_in, follow_left_out, follow_right_in,
               follow_right_out, avoid_left, avoid_right, hold_heading]
    fuse: [omega]
    stimulation: 1

outputs:
  v:     {from: fuse_v.v, unit: m/s}
  omega: {from: fuse_omega.omega, unit: rad/s}
