# expect: clean
# The same behaviour with a fixed gain of 0.9 (no range): the proof holds.
ib2c: 1
network: fixed_gain_ok
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  push:
    stimulation: 1
    inputs: {d: d}
    params: {gain: 0.9}
    outputs: {v: 0.1}
    rating: ramp(d, 2.0, 0.5)
    activity: iota * gain * rating
  fuse:
    fusion: weighted_sum
    channels: [push]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
