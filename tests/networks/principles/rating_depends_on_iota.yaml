# expect: P3 at 12
# The rating reads iota: target-rating independence (principle 3) is refuted.
ib2c: 1
network: rating_depends_on_iota
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  watch:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0}
    rating: iota * ramp(d, 1.0, 0.2)
    activity: iota * rating
outputs:
  v: {from: watch.v}
