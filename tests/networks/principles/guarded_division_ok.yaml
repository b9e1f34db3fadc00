# expect: clean
# forbids: W410
# The division is only evaluated where d > 0.1 (select guards it): no hazard.
ib2c: 1
network: guarded_division_ok
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  near:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: "select(d > 0.1, 0.5 / d, 5)"}
    rating: ramp(d, 1.0, 0.2)
    activity: iota * rating
outputs:
  v: {from: near.v}
