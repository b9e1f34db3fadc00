# A flat of 4 m × 3 m for the explorer's test: two rooms joined by a doorway 1 m wide, a box and
# a pillar; no goals.
ib2c: 1
world: flat
walls:
  - {from: [0, 0], to: [4, 0]}
  - {from: [4, 0], to: [4, 3]}
  - {from: [4, 3], to: [0, 3]}
  - {from: [0, 3], to: [0, 0]}
  - {from: [2.2, 0], to: [2.2, 1.0]}
  - {from: [2.2, 2.0], to: [2.2, 3]}
doors:
  - {from: [2.2, 1.0], to: [2.2, 2.0], open: true}
boxes:
  - {center: [3.6, 2.6], size: [0.6, 0.6]}
cylinders:
  - {center: [1.0, 2.2], radius: 0.2}
start: [0.6, 0.6, 0.0]
