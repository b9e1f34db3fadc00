# expect: P6 at 17
# The output v is a network input passed straight through: no activity or rating goes with it.
ib2c: 1
network: output_from_input
inputs:
  d: {unit: m, range: [0, 5]}
  manual: {unit: m/s}
behaviours:
  watch:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0}
    rating: ramp(d, 1.0, 0.2)
    activity: iota * rating
outputs:
  w: {from: watch.v}
  v: {from: manual}
