# expect: P1 at 13
# The gain may be tuned live up to 1.2 (its declared range), so a = iota * gain * r can exceed iota.
ib2c: 1
network: tunable_gain_corner
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  push:
    stimulation: 1
    inputs: {d: d}
    params: {gain: {value: 0.9, range: [0.5, 1.2]}}
    outputs: {v: 0.1}
    activity: iota * gain * rating
    rating: ramp(d, 2.0, 0.5)
outputs:
  v: {from: push.v}
