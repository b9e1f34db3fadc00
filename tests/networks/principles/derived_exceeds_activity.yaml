# expect: P1 at 14
# The derived activity doubles the activity (capped at 1): a_k <= a fails whenever 0 < a < 1.
ib2c: 1
network: derived_exceeds_activity
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  lead:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0.2}
    rating: ramp(d, 2.0, 0.5)
    activity: iota * rating
    derived: {half: "min(1, 2 * activity)"}
outputs:
  v: {from: lead.v}
