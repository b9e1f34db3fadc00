# expect: clean
# a = iota * d / 5 exceeds iota for d > 5, but d is declared in [0, 5]: proved, not refuted.
ib2c: 1
network: safe_on_declared_range
inputs:
  go: {kind: activity}
  d: {unit: m, range: [0, 5]}
behaviours:
  push:
    stimulation: go
    inputs: {d: d}
    outputs: {v: 0.1}
    rating: d / 5
    activity: iota * rating
  fuse:
    fusion: maximum
    channels: [push]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
