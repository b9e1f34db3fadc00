# expect: clean
ib2c: 1
network: g
params: {gain: {value: 0.5, range: [0.1, 1.0]}}
inputs: {x: {unit: m, range: [0, 2]}}
behaviours:
  m:
    stimulation: group
    inputs: {x: x}
    outputs: {u: gain * x}
    rating: ramp(x, 0, 2)
    activity: iota * rating
interface: {characteristic: m}
outputs: {u: m.u}
