# expect: P1 at 13
# a = iota * d / 4.99 stays below iota except in the corner d > 4.99 of the declared range.
ib2c: 1
network: fails_at_range_corner
inputs:
  go: {kind: activity}
  d: {unit: m, range: [0, 5]}
behaviours:
  push:
    stimulation: go
    inputs: {d: d}
    outputs: {v: 0.1}
    activity: iota * d / 4.99
    rating: 0
outputs:
  v: {from: push.v}
