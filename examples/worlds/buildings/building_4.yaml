# A building drawn by `ib2c world generate --seed 4`.
ib2c: 1
world: "building_4"
doc: "6 rooms on a grid, doorways between them, furniture (`ib2c world generate --seed 4`); no goals."
walls:
  - {from: [0.0, 0.0], to: [9.4, 0.0]}
  - {from: [9.4, 0.0], to: [9.4, 6.142]}
  - {from: [9.4, 6.142], to: [0.0, 6.142]}
  - {from: [0.0, 6.142], to: [0.0, 0.0]}
  - {from: [2.558, 0.0], to: [2.558, 0.452]}
  - {from: [2.558, 1.531], to: [2.558, 2.908]}
  - {from: [0.0, 2.908], to: [1.006, 2.908]}
  - {from: [1.909, 2.908], to: [2.558, 2.908]}
  - {from: [2.558, 2.908], to: [2.558, 3.959]}
  - {from: [2.558, 5.02], to: [2.558, 6.142]}
  - {from: [5.866, 0.0], to: [5.866, 2.908]}
  - {from: [2.558, 2.908], to: [3.954, 2.908]}
  - {from: [4.809, 2.908], to: [5.866, 2.908]}
  - {from: [5.866, 2.908], to: [5.866, 3.964]}
  - {from: [5.866, 5.049], to: [5.866, 6.142]}
  - {from: [5.866, 2.908], to: [7.751, 2.908]}
  - {from: [8.669, 2.908], to: [9.4, 2.908]}
doors:
  - {from: [2.558, 0.452], to: [2.558, 1.531], open: true}
  - {from: [1.006, 2.908], to: [1.909, 2.908], open: true}
  - {from: [2.558, 3.959], to: [2.558, 5.02], open: true}
  - {from: [3.954, 2.908], to: [4.809, 2.908], open: true}
  - {from: [5.866, 3.964], to: [5.866, 5.049], open: true}
  - {from: [7.751, 2.908], to: [8.669, 2.908], open: true}
boxes:
  - {center: [1.231, 4.245], size: [0.504, 0.504], angle: 0.115}
  - {center: [5.624, 1.68], size: [0.383, 0.842]}
  - {center: [3.997, 4.723], size: [0.556, 0.556], angle: -0.277}
  - {center: [7.465, 0.275], size: [1.29, 0.45]}
cylinders:
  - {center: [1.435, 1.675], radius: 0.14}
  - {center: [3.983, 1.713], radius: 0.211}
  - {center: [8.022, 1.487], radius: 0.147}
  - {center: [7.314, 4.512], radius: 0.017}
  - {center: [7.314, 5.349], radius: 0.017}
  - {center: [8.419, 4.512], radius: 0.017}
  - {center: [8.419, 5.349], radius: 0.017}
start: [4.985, 3.964, -0.019]
