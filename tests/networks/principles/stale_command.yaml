# expect: clean
# warns: W405 at 27
# Both channels are idle for 1 <= d <= 2: the fused output is left with no active behaviour.
ib2c: 1
network: stale_command
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  near:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: -0.1}
    rating: ramp(d, 1.0, 0.5)
    activity: iota * rating
  far:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0.4}
    rating: ramp(d, 2.0, 3.0)
    activity: iota * rating
  fuse:
    fusion: weighted_average
    channels: [near, far]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
