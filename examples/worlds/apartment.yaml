# An apartment of 8 m × 7 m: a hallway from the front door, a living room with a sofa, a table
# and an armchair, a kitchen with a counter and an island, a bedroom with a bed and a wardrobe
# and a small bathroom, every room behind a doorway 0.9–1.2 m wide. No goals: an explorer
# finds its own way (examples/19_explorer).
ib2c: 1
world: apartment
doc: Hallway, living room, kitchen, bedroom and bathroom behind 0.9-1.2 m doorways, with furniture; no goals.
walls:
  - {from: [0, 0], to: [8, 0]}
  - {from: [8, 0], to: [8, 7]}
  - {from: [8, 7], to: [0, 7]}
  - {from: [0, 7], to: [0, 0]}
  # hallway x 3.0 … 4.4, from the south wall to y = 4.0
  - {from: [3.0, 0], to: [3.0, 1.0]}      # west of the hallway: living room, doorway 1.0 … 2.2
  - {from: [3.0, 2.2], to: [3.0, 4.0]}
  - {from: [4.4, 0], to: [4.4, 0.6]}      # east of the hallway: kitchen, doorway 0.6 … 1.6
  - {from: [4.4, 1.6], to: [4.4, 4.0]}
  - {from: [0, 4.0], to: [3.3, 4.0]}      # north of the living room and the hallway, doorway
  - {from: [4.3, 4.0], to: [8, 4.0]}      #   3.3 … 4.3 into the bedroom
  # north part: bedroom (x 0 … 4.8), a landing east of it and the bathroom (x 6.0 … 8, y 5 … 7)
  - {from: [4.8, 4.0], to: [4.8, 4.9]}    # bedroom's east wall, doorway 4.9 … 6.0
  - {from: [4.8, 6.0], to: [4.8, 7]}
  - {from: [6.0, 5.0], to: [6.0, 7]}      # bathroom: doorway 6.2 … 7.1 in its south wall
  - {from: [6.0, 5.0], to: [6.2, 5.0]}
  - {from: [7.1, 5.0], to: [8, 5.0]}
doors:
  - {from: [3.0, 1.0], to: [3.0, 2.2], open: true}
  - {from: [4.4, 0.6], to: [4.4, 1.6], open: true}
  - {from: [3.3, 4.0], to: [4.3, 4.0], open: true}
  - {from: [4.8, 4.9], to: [4.8, 6.0], open: true}
  - {from: [6.2, 5.0], to: [7.1, 5.0], open: true}
boxes:
  - {center: [0.4, 2.0], size: [0.8, 2.0]}                # sofa
  - {center: [1.7, 2.1], size: [0.9, 0.6]}                 # coffee table
  - {center: [2.4, 3.5], size: [0.6, 0.6], angle: 0.6}     # armchair
  - {center: [6.2, 0.35], size: [3.0, 0.6]}                # kitchen counter
  - {center: [6.4, 2.3], size: [1.4, 0.8]}                 # kitchen island
  - {center: [1.5, 6.0], size: [1.6, 2.0]}                 # bed
  - {center: [3.2, 6.65], size: [1.0, 0.6]}                # wardrobe
  - {center: [7.6, 6.5], size: [0.7, 0.9]}                 # bath tub
cylinders:
  - {center: [1.2, 0.6], radius: 0.25}                     # a plant in the living room
  - {center: [7.5, 3.5], radius: 0.2}                      # a bin in the kitchen
start: [3.7, 0.7, 1.5708]
