# A building drawn by `ib2c world generate --seed 3`.
ib2c: 1
world: "building_3"
doc: "6 rooms on a grid, doorways between them, furniture (`ib2c world generate --seed 3`); no goals."
walls:
  - {from: [0.0, 0.0], to: [9.025, 0.0]}
  - {from: [9.025, 0.0], to: [9.025, 6.664]}
  - {from: [9.025, 6.664], to: [0.0, 6.664]}
  - {from: [0.0, 6.664], to: [0.0, 0.0]}
  - {from: [3.1, 0.0], to: [3.1, 1.672]}
  - {from: [3.1, 2.712], to: [3.1, 3.33]}
  - {from: [0.0, 3.33], to: [0.697, 3.33]}
  - {from: [1.745, 3.33], to: [3.1, 3.33]}
  - {from: [3.1, 3.33], to: [3.1, 5.006]}
  - {from: [3.1, 5.899], to: [3.1, 6.664]}
  - {from: [6.256, 0.0], to: [6.256, 1.729]}
  - {from: [6.256, 2.803], to: [6.256, 3.33]}
  - {from: [3.1, 3.33], to: [3.528, 3.33]}
  - {from: [4.55, 3.33], to: [6.256, 3.33]}
  - {from: [6.256, 3.33], to: [6.256, 6.664]}
  - {from: [6.256, 3.33], to: [7.617, 3.33]}
  - {from: [8.502, 3.33], to: [9.025, 3.33]}
doors:
  - {from: [3.1, 1.672], to: [3.1, 2.712], open: true}
  - {from: [0.697, 3.33], to: [1.745, 3.33], open: true}
  - {from: [3.1, 5.006], to: [3.1, 5.899], open: true}
  - {from: [6.256, 1.729], to: [6.256, 2.803], open: true}
  - {from: [3.528, 3.33], to: [4.55, 3.33], open: true}
  - {from: [7.617, 3.33], to: [8.502, 3.33], open: true}
boxes:
  - {center: [1.558, 5.141], size: [0.763, 0.763], angle: -0.66}
  - {center: [4.982, 4.863], size: [0.686, 0.686], angle: -0.747}
  - {center: [7.751, 0.238], size: [0.839, 0.377]}
  - {center: [6.457, 5.251], size: [0.302, 1.262]}
cylinders:
  - {center: [1.333, 1.183], radius: 0.244}
  - {center: [3.939, 1.099], radius: 0.02}
  - {center: [3.939, 1.676], radius: 0.02}
  - {center: [5.088, 1.099], radius: 0.02}
  - {center: [5.088, 1.676], radius: 0.02}
  - {center: [7.526, 1.458], radius: 0.199}
  - {center: [7.808, 5.509], radius: 0.17}
start: [7.27, 2.194, -0.067]
