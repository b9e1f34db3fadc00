# expect: clean
# Voting (book §8.3.4, fig. 8.13): every voting behaviour gives each of five driving directions
# (-60°, -30°, 0°, 30°, 60° of the heading) a vote in [0, 1]; a weighted-average fusion weighs
# the votes by the voters' activities, and a mapping behaviour stimulated by the fusion turns
# the direction with the highest weighted vote into a command.
ib2c: 1
network: voting
doc: Steers toward the goal in the direction that wins the vote of goal seeking and avoidance.
dt: 0.05

inputs:
  goal_bearing:  {unit: rad, range: [-3.1416, 3.1416]}
  goal_distance: {unit: m, range: [0, 8]}
  right_60:      {unit: m, range: [0, 8]}
  right_30:      {unit: m, range: [0, 8]}
  ahead:         {unit: m, range: [0, 8]}
  left_30:       {unit: m, range: [0, 8]}
  left_60:       {unit: m, range: [0, 8]}

params:
  direction_0: {value: -1.0472, unit: rad}  # the options, right to left
  direction_1: {value: -0.5236, unit: rad}
  direction_2: {value: 0, unit: rad}
  direction_3: {value: 0.5236, unit: rad}
  direction_4: {value: 1.0472, unit: rad}

behaviours:
  seek_goal:                 # votes for the directions near the goal's
    stimulation: 1
    inputs: {e: goal_bearing}
    params: {weight: 0.5}
    outputs:
      vote_0: max(cos(e - direction_0), 0)
      vote_1: max(cos(e - direction_1), 0)
      vote_2: max(cos(e - direction_2), 0)
      vote_3: max(cos(e - direction_3), 0)
      vote_4: max(cos(e - direction_4), 0)
    rating: abs(e) / 3.1416
    activity: iota * weight

  avoid:                     # votes for the free directions, louder the nearer an obstacle
    stimulation: 1
    inputs: {c0: right_60, c1: right_30, c2: ahead, c3: left_30, c4: left_60}
    params: {near: 0.3, far: 1.0}
    outputs:                 # a direction is as free as its sector and the neighbouring ones
      vote_0: ramp(min(c0, c1), near, far)
      vote_1: ramp(min(c0, c1, c2), near, far)
      vote_2: ramp(min(c1, c2, c3), near, far)
      vote_3: ramp(min(c2, c3, c4), near, far)
      vote_4: ramp(min(c3, c4), near, far)
    rating: ramp(min(c0, c1, c2, c3, c4), far, near)
    activity: iota * (0.2 + 0.8 * rating)

  tally:                     # the weighted votes of every direction
    fusion: weighted_average
    channels: [seek_goal, avoid]
    fuse: [vote_0, vote_1, vote_2, vote_3, vote_4]
    stimulation: 1

  steer:                     # the mapping behaviour: the best-rated direction as a command
    stimulation: tally
    inputs:
      w0: tally.vote_0
      w1: tally.vote_1
      w2: tally.vote_2
      w3: tally.vote_3
      w4: tally.vote_4
      d: goal_distance
    params: {v_max: 0.3, turn_gain: 1.5, arrive: 0.1, slow: 0.5}
    outputs:
      omega: turn_gain * select(w2 >= max(w0, w1, w3, w4), direction_2,
                         select(w1 >= max(w0, w3, w4), direction_1,
                         select(w3 >= max(w0, w4), direction_3,
                         select(w0 >= w4, direction_0, direction_4))))
      v: v_max * max(w0, w1, w2, w3, w4) * ramp(d, arrive, slow)
    rating: 1 - clamp(max(w0, w1, w2, w3, w4), 0, 1)
    activity: iota

  halt:                      # fallback: standstill if the vote ever had no say
    stimulation: 1
    outputs: {v: 0, omega: 0}
    rating: 0
    activity: 0.02 * iota

  drive:
    fusion: maximum
    channels: [steer, halt]
    fuse: [v, omega]
    stimulation: 1

outputs:
  v:     {from: drive.v, unit: m/s}
  omega: {from: drive.omega, unit: rad/s}
