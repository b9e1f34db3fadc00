# A building drawn by `ib2c world generate --seed 1`.
ib2c: 1
world: "building_1"
doc: "6 rooms on a grid, doorways between them, furniture (`ib2c world generate --seed 1`); no goals."
walls:
  - {from: [0.0, 0.0], to: [9.153, 0.0]}
  - {from: [9.153, 0.0], to: [9.153, 4.811]}
  - {from: [9.153, 4.811], to: [0.0, 4.811]}
  - {from: [0.0, 4.811], to: [0.0, 0.0]}
  - {from: [2.373, 0.0], to: [2.373, 0.556]}
  - {from: [2.373, 1.546], to: [2.373, 2.291]}
  - {from: [0.0, 2.291], to: [0.438, 2.291]}
  - {from: [1.375, 2.291], to: [2.373, 2.291]}
  - {from: [2.373, 2.291], to: [2.373, 4.811]}
  - {from: [5.809, 0.0], to: [5.809, 0.973]}
  - {from: [5.809, 1.834], to: [5.809, 2.291]}
  - {from: [2.373, 2.291], to: [4.127, 2.291]}
  - {from: [5.037, 2.291], to: [5.809, 2.291]}
  - {from: [5.809, 2.291], to: [5.809, 3.103]}
  - {from: [5.809, 4.095], to: [5.809, 4.811]}
  - {from: [5.809, 2.291], to: [9.153, 2.291]}
doors:
  - {from: [2.373, 0.556], to: [2.373, 1.546], open: true}
  - {from: [0.438, 2.291], to: [1.375, 2.291], open: true}
  - {from: [5.809, 0.973], to: [5.809, 1.834], open: true}
  - {from: [4.127, 2.291], to: [5.037, 2.291], open: true}
  - {from: [5.809, 3.103], to: [5.809, 4.095], open: true}
boxes:
  - {center: [7.765, 1.162], size: [0.738, 0.738], angle: -0.796}
cylinders:
  - {center: [0.957, 3.832], radius: 0.15}
  - {center: [4.139, 1.022], radius: 0.204}
  - {center: [3.872, 3.578], radius: 0.13}
  - {center: [7.215, 3.37], radius: 0.019}
  - {center: [7.215, 3.955], radius: 0.019}
  - {center: [8.341, 3.37], radius: 0.019}
  - {center: [8.341, 3.955], radius: 0.019}
start: [4.078, 1.727, -0.69]
