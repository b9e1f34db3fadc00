# expect: clean
# warns: W403 at 14
# blocker is constantly fully active and inhibits victim, which can therefore never act.
ib2c: 1
network: always_inhibited
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  blocker:
    stimulation: 1
    outputs: {v: 0}
    rating: 0
    activity: iota
  victim:
    stimulation: 1
    inhibition: [blocker]
    inputs: {d: d}
    outputs: {v: 0.3}
    rating: ramp(d, 1.0, 0.2)
    activity: iota * rating
  fuse:
    fusion: maximum
    channels: [blocker, victim]
    fuse: [v]
    stimulation: 1
outputs:
  v: {from: fuse.v}
