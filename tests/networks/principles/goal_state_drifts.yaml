# expect: P2 at 13
# With r = 0 (d >= 1) the activity still follows d: goal-state activity (principle 2) refuted.
ib2c: 1
network: goal_state_drifts
inputs:
  d: {unit: m, range: [0, 5]}
behaviours:
  slow:
    stimulation: 1
    inputs: {d: d}
    outputs: {v: 0.2}
    rating: ramp(d, 1.0, 0.2)
    activity: iota * max(rating, d / 5)
outputs:
  v: {from: slow.v}
