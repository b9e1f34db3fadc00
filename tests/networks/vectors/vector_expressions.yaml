# expect: clean
# Vector inputs read by behaviours through constant indices, slices and reductions, and
# handed to a network output element by element.
ib2c: 1
network: vector_expressions
params:
  mid: 2
inputs:
  scan: {unit: m, range: [0, 5], shape: [5]}
  go: {kind: activity}
  d: {unit: m, range: [0, 5]}
behaviours:
  near:
    stimulation: go
    inputs:
      s: scan
      f: scan[2]
      part: scan[1:4]
    outputs:
      v: min_of(s) + f - max_of(s[mid:])
    rating: ramp(mean_of(part), 2, 0.5)
    activity: iota * rating
  far:
    stimulation: 1
    inhibition: near
    inputs: {x: d, y: "scan[4]"}
    outputs: {v: x - y}
    rating: ramp(y, 1, 4)
    activity: iota
  fuse:
    fusion: weighted_average
    channels: [near, far]
    fuse: [v]
    stimulation: 1
outputs:
  v: fuse.v
