# expect: P1 at 12
# The rating d - 1 leaves [0, 1] over d in [0, 5] (meta range, reported in the P1 family).
ib2c: 1
network: rating_out_of_range
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  watch:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0}
    rating: d - 1
    activity: iota * clamp(rating, 0, 1)
outputs:
  v: {from: watch.v}
