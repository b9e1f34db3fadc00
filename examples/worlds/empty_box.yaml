# A 6 m x 6 m box with nothing in it and no goal: room for behaviours that pick their own target.
ib2c: 1
world: empty_box
walls:
  - {from: [-3, -3], to: [3, -3]}
  - {from: [3, -3], to: [3, 3]}
  - {from: [3, 3], to: [-3, 3]}
  - {from: [-3, 3], to: [-3, -3]}
start: [0.0, 0.0, 0.0]
