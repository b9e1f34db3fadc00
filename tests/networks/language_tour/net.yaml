# expect: clean
# Groups used twice with different params, delayed stimulation, a single inhibition, a folded
# multi-line rating, a quoted select, derived activities as fusion channels, bounded state.
ib2c: 1
network: independent
dt: 0.05
inputs:
  d: {unit: m, range: [0, 2]}
  op: {kind: activity}
params:
  k: {value: 1.0, range: [0.5, 2.0]}
behaviours:
  left:
    group: g.yaml
    stimulation: op
    inputs: {x: d}
    params: {gain: 0.2}
  right:
    group: g.yaml
    stimulation: {from: left, delay: 1}
    inhibition: left
    inputs: {x: d}
  split:
    stimulation: 1
    inputs: {r: left.target_rating, dd: d}
    outputs: {u: "select(dd < 1 and r > 0.1, -k, k)"}
    rating: >
      min(1,
          r * 2)
    activity: iota * rating
    derived: {half: 0.5 * activity, quarter: activity / 4}
    state: {count: {init: 0, next: count + 1, range: [0, 1000000]}}
  f:
    fusion: weighted_sum
    channels: [left, right, split.derived.half]
    fuse: [u]
    stimulation: 1
outputs:
  u: {from: f.u}
  a: split.u
