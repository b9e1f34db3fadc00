# expect: clean
# warns: W410 at 12
# 1 / d divides by zero at d = 0, which the declared range allows (a warning, not an error).
ib2c: 1
network: division_hazard
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  near:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0.5 / d}
    rating: ramp(d, 1.0, 0.2)
    activity: iota * rating
outputs:
  v: {from: near.v}
