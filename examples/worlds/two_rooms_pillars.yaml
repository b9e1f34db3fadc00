# two_rooms (same walls, boxes, goals) with seven thin pillars more, near the walls and corners
# and clear of the paths between the goals: landmarks for a range-bearing sensor (cylinder k is
# landmark k), several of them within 4 m wherever the robot is.
ib2c: 1
world: two_rooms_pillars
walls:
  - {from: [0, 0], to: [8, 0]}
  - {from: [8, 0], to: [8, 6]}
  - {from: [8, 6], to: [0, 6]}
  - {from: [0, 6], to: [0, 0]}
  - {from: [4, 0], to: [4, 2.4]}        # middle wall, doorway 2.4 … 3.4
  - {from: [4, 3.4], to: [4, 6]}
  - {from: [4, 3], to: [5.8, 3]}        # right room split, doorway 5.8 … 6.8
  - {from: [6.8, 3], to: [8, 3]}
doors:
  - {from: [4, 2.4], to: [4, 3.4], open: true}
  - {from: [5.8, 3], to: [6.8, 3], open: true}
boxes:
  - {center: [2.0, 2.2], size: [0.8, 0.5], angle: 0.4}
  - {center: [6.0, 1.2], size: [0.5, 0.5]}
cylinders:
  - {center: [1.2, 4.2], radius: 0.25}
  - {center: [2.8, 4.6], radius: 0.3}
  - {center: [6.5, 4.6], radius: 0.3}
  - {center: [0.35, 2.5], radius: 0.12}
  - {center: [3.6, 0.4], radius: 0.12}
  - {center: [3.6, 5.6], radius: 0.12}
  - {center: [4.4, 0.4], radius: 0.12}
  - {center: [7.6, 0.4], radius: 0.12}
  - {center: [7.6, 3.4], radius: 0.12}
  - {center: [4.4, 5.6], radius: 0.12}
start: [1.0, 1.0, 0.0]
goals: [[3.3, 2.9], [4.7, 2.9], [5.2, 1.9], [6.3, 2.3], [6.3, 3.7], [7.2, 5.2], [5.0, 4.6],
        [6.3, 3.7], [6.3, 2.3], [4.7, 2.9], [3.3, 2.9], [1.0, 5.0], [1.0, 1.0]]
goal_tolerance: 0.45
