# A building drawn by `ib2c world generate --seed 1`.
ib2c: 1
world: "building_1"
doc: "4 rooms on a grid, doorways between them, furniture (`ib2c world generate --seed 1`); no goals."
walls:
  - {from: [0.0, 0.0], to: [5.907, 0.0]}
  - {from: [5.907, 0.0], to: [5.907, 6.128]}
  - {from: [5.907, 6.128], to: [0.0, 6.128]}
  - {from: [0.0, 6.128], to: [0.0, 0.0]}
  - {from: [2.983, 0.0], to: [2.983, 1.125]}
  - {from: [2.983, 2.08], to: [2.983, 2.598]}
  - {from: [0.0, 2.598], to: [0.627, 2.598]}
  - {from: [1.564, 2.598], to: [2.983, 2.598]}
  - {from: [2.983, 2.598], to: [2.983, 6.128]}
  - {from: [2.983, 2.598], to: [4.104, 2.598]}
  - {from: [5.203, 2.598], to: [5.907, 2.598]}
doors:
  - {from: [2.983, 1.125], to: [2.983, 2.08], open: true}
  - {from: [0.627, 2.598], to: [1.564, 2.598], open: true}
  - {from: [4.104, 2.598], to: [5.203, 2.598], open: true}
boxes:
  - {center: [1.518, 0.237], size: [1.32, 0.374]}
  - {center: [1.103, 4.992], size: [0.6, 0.6], angle: 0.591}
  - {center: [4.402, 4.964], size: [0.72, 0.72], angle: -0.798}
cylinders:
  - {center: [1.368, 1.509], radius: 0.155}
  - {center: [3.905, 0.817], radius: 0.017}
  - {center: [3.905, 1.485], radius: 0.017}
  - {center: [5.115, 0.817], radius: 0.017}
  - {center: [5.115, 1.485], radius: 0.017}
start: [1.552, 4.11, 2.817]
