# An office floor of 9 m × 6 m: a corridor 1.2 m wide from end to end, three offices south of
# it and two north, each behind a doorway 1 m wide; desks, cabinets and a pillar in the rooms.
# No goals: an explorer finds its own way (examples/19_explorer).
ib2c: 1
world: office
doc: A corridor with five rooms off it behind 1 m doorways, desks, cabinets and pillars; no goals.
walls:
  - {from: [0, 0], to: [9, 0]}
  - {from: [9, 0], to: [9, 6]}
  - {from: [9, 6], to: [0, 6]}
  - {from: [0, 6], to: [0, 0]}
  # south side of the corridor (y = 2.4), doorways 1.0 … 2.0, 4.0 … 5.0, 7.0 … 8.0
  - {from: [0, 2.4], to: [1.0, 2.4]}
  - {from: [2.0, 2.4], to: [4.0, 2.4]}
  - {from: [5.0, 2.4], to: [7.0, 2.4]}
  - {from: [8.0, 2.4], to: [9, 2.4]}
  - {from: [3.0, 0], to: [3.0, 2.4]}      # between the southern offices
  - {from: [6.0, 0], to: [6.0, 2.4]}
  # north side of the corridor (y = 3.6), doorways 2.5 … 3.5 and 6.0 … 7.0
  - {from: [0, 3.6], to: [2.5, 3.6]}
  - {from: [3.5, 3.6], to: [6.0, 3.6]}
  - {from: [7.0, 3.6], to: [9, 3.6]}
  - {from: [4.5, 3.6], to: [4.5, 6]}      # between the northern offices
doors:
  - {from: [1.0, 2.4], to: [2.0, 2.4], open: true}
  - {from: [4.0, 2.4], to: [5.0, 2.4], open: true}
  - {from: [7.0, 2.4], to: [8.0, 2.4], open: true}
  - {from: [2.5, 3.6], to: [3.5, 3.6], open: true}
  - {from: [6.0, 3.6], to: [7.0, 3.6], open: true}
boxes:
  - {center: [0.4, 0.9], size: [0.7, 1.2]}                 # desks against the walls
  - {center: [2.4, 0.3], size: [0.8, 0.5]}
  - {center: [4.5, 0.35], size: [1.4, 0.6]}
  - {center: [8.65, 1.2], size: [0.6, 1.4]}
  - {center: [1.2, 5.65], size: [1.6, 0.6]}                # northern offices
  - {center: [3.3, 4.8], size: [0.8, 0.8], angle: 0.5}     # a table turned in the room
  - {center: [8.7, 4.8], size: [0.5, 1.6]}                # a cabinet
  - {center: [5.6, 5.7], size: [1.2, 0.5]}
cylinders:
  - {center: [7.0, 1.2], radius: 0.25}                     # pillars
  - {center: [6.0, 4.9], radius: 0.2}
  - {center: [1.7, 4.5], radius: 0.3}                      # a plant
start: [0.6, 3.0, 0.0]
