# expect: clean
# warns: W401 at 9
# left and right inhibit each other (one edge delayed): an activity-flow cycle, oscillation risk.
ib2c: 1
network: mutual_inhibition_cycle
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  left:
    stimulation: 1
    inhibition: [{from: right, delay: 1}]
    outputs: {w: 0.5}
    rating: 0
    activity: iota
  right:
    stimulation: 1
    inhibition: [left]
    outputs: {w: -0.5}
    rating: 0
    activity: iota
  fuse:
    fusion: maximum
    channels: [left, right]
    fuse: [w]
    stimulation: 1
outputs:
  w: {from: fuse.w}
