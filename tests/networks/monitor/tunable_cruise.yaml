# expect: clean
ib2c: 1
network: tunable_cruise
doc: The turn-and-stop example with a cruising speed tunable live within its range.
dt: 0.02

inputs:
  bearing:  {unit: rad, range: [-3.1416, 3.1416]}
  distance: {unit: m, range: [0, 4]}
  go:       {kind: activity}

params:
  beta_max: 0.8
  v_cruise: {value: 0.4, range: [0.1, 0.5], unit: m/s}

behaviours:
  turn_to_target:
    stimulation: go
    inhibition: [stop]
    inputs: {beta: bearing}
    outputs:
      rot: clamp(beta / beta_max, -1, 1)
    rating: min(abs(beta) / beta_max, 1)
    activity: iota * rating

  stop:
    stimulation: 1
    inputs: {d: distance}
    params: {d_stop: 0.3, d_slow: 1.0}
    outputs: {v: 0}
    rating: ramp(d, d_slow, d_stop)
    activity: iota * rating

  cruise:
    stimulation: 1
    inhibition: [stop]
    outputs: {v: v_cruise}
    rating: 0
    activity: iota

  fuse_v:
    fusion: maximum
    channels: [stop, cruise]
    fuse: [v]
    stimulation: 1

  hold_heading:
    stimulation: 1
    inhibition: [turn_to_target]
    outputs: {rot: 0}
    rating: 0
    activity: iota

  fuse_rot:
    fusion: weighted_average
    channels: [turn_to_target, hold_heading]
    fuse: [rot]
    stimulation: 1

outputs:
  v:   {from: fuse_v.v, unit: m/s}
  rot: {from: fuse_rot.rot}
