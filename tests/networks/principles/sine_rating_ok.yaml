# expect: clean
# A rating through sin is proved in range by the function's enclosure, not by sampling.
ib2c: 1
network: sine_rating_ok
inputs:
  go: {kind: activity}
  x: {unit: rad}
behaviours:
  wave:
    stimulation: go
    inputs: {x: x}
    outputs: {v: 0.1}
    rating: 0.5 + 0.5 * sin(x)
    activity: iota * rating
  fuse:
    fusion: maximum
    channels: [wave]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
