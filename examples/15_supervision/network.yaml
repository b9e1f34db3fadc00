# expect: clean
# Goal seeking with symmetric obstacle avoidance, supervised by its behaviour signals (book
# §8.3.5, "behavior signal usage: deadlock detection by supervising obstacle detection
# behaviors"): between two pillars the two avoidances are equally active, their turns cancel
# in the fusion and the stop ahead holds the speed at 0. The deadlock detector sees both
# highly active while the fused command stands still; its activity stimulates a detour that
# inhibits the goal seeking and the right-turning avoidance, so the left-turning one wins and
# carries the robot around the left pillar.
ib2c: 1
network: supervision
doc: Seeks the goal, avoids obstacles on either side, and escapes a deadlock its supervisor detects.
dt: 0.02
robot: robot.yaml

inputs:
  front:        {unit: m, range: [0, 12], doc: clearance ahead (±25°)}
  front_left:   {unit: m, range: [0, 12], doc: clearance 25°…70° to the left}
  front_right:  {unit: m, range: [0, 12], doc: clearance 25°…70° to the right}
  goal_bearing: {unit: rad, range: [-3.1416, 3.1416]}
  left_ticks:   {unit: "1", doc: cumulative count of the left wheel encoder}
  right_ticks:  {unit: "1", doc: cumulative count of the right wheel encoder}
  go:           {kind: activity}

params:
  v_cruise: 0.3        # cruising speed [m/s]
  d_veer: 0.55         # clearance at which turning away from a side starts [m]
  d_close: 0.2         # clearance at which turning away is at full strength [m]
  omega_veer: 1.0      # turn rate away from a side [rad/s]
  d_keep: 0.45         # clearance kept to the obstacle on the right while detouring [m]
  react: {value: 1, range: [0, 1]}   # 1: the detour answers the supervisor; 0: it only watches
  fade_time: 1.0       # the detour fades out over the last fade_time of the hold [s]

sensing:                       # the robot's own motion, from the wheel encoders
  left_wheel:
    skill: sensing.encoder_speed
    inputs: {ticks: left_ticks}
    params: {ticks_per_revolution: 2048, wheel_radius: 0.05}
  right_wheel:
    skill: sensing.encoder_speed
    inputs: {ticks: right_ticks}
    params: {ticks_per_revolution: 2048, wheel_radius: 0.05}
  motion:
    skill: kinematics.differential.forward
    inputs: {left: left_wheel.wheel_speed, right: right_wheel.wheel_speed}
    params: {track_width: 0.30, wheel_radius: 0.05}

behaviours:
  # ---- layer 1: goal seeking ----------------------------------------------------------------
  seek:                        # omega toward the goal, silenced while detouring
    skill: behaviour.turn_to_bearing
    stimulation: go
    inhibition: [detour]
    inputs: {bearing: goal_bearing}
    params: {beta_max: 0.6, omega_max: 1.0}

  cruise:                      # v > 0
    stimulation: go
    inhibition: [stop_ahead]
    outputs: {v: v_cruise}
    rating: 0
    activity: iota

  # ---- layer 2: obstacle detection to either side, and the turn away from it -----------------
  see_left:                    # discontent with something close on the front left
    stimulation: 1
    inputs: {d: front_left}
    outputs: {clearance: d}
    rating: ramp(d, d_veer, d_close)
    activity: iota * rating

  see_right:                   # discontent with something close on the front right
    stimulation: 1
    inputs: {d: front_right}
    outputs: {clearance: d}
    rating: ramp(d, d_veer, d_close)
    activity: iota * rating

  veer_left:                   # omega > 0: away from what is seen on the front right
    stimulation: see_right
    inputs: {d: see_right.clearance}
    outputs: {omega: omega_veer}
    rating: ramp(d, d_veer, d_close)
    activity: iota

  veer_right:                  # omega < 0: away from what is seen on the front left
    stimulation: see_left
    inhibition: [detour]
    inputs: {d: see_left.clearance}
    outputs: {omega: -omega_veer}
    rating: ramp(d, d_veer, d_close)
    activity: iota

  # ---- layer 3: safety ----------------------------------------------------------------------
  stop_ahead:                  # v = 0, growing as the obstacle ahead comes near
    skill: behaviour.stop_at_distance
    stimulation: 1
    inputs: {distance: front}
    params: {d_stop: 0.3, d_slow: 0.7}

  # ---- supervision: the obstacle detections' activities and the measured motion ----------
  deadlock:
    skill: behaviour.deadlock_detection
    stimulation: go
    inputs: {first_activity: see_left.activity, second_activity: see_right.activity,
             speed: motion.v, turn_rate: motion.omega}
    params: {activity_threshold: 0.3, speed_tolerance: 0.02, turn_rate_tolerance: 0.1,
             detection_time: 1.5, hold_time: 5.0}

  detour:                      # the reaction: go round with the obstacle kept on the right
    stimulation: deadlock
    inputs: {d: front_right, held: deadlock.hold_remaining}
    outputs: {omega: "clamp(2 * (d_keep - d), -omega_veer, omega_veer)"}
    rating: react * min(held / fade_time, 1)   # content as the hold runs out: fades out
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

  # ---- fusion: one per degree of freedom ----------------------------------------------------
  fuse_v:
    fusion: weighted_average
    channels: [cruise, stop_ahead, hold_speed]
    fuse: [v]
    stimulation: 1

  fuse_omega:
    fusion: weighted_average
    channels: [seek, veer_left, veer_right, detour, hold_heading]
    fuse: [omega]
    stimulation: 1

outputs:
  v:     {from: fuse_v.v, unit: m/s}
  omega: {from: fuse_omega.omega, unit: rad/s}
