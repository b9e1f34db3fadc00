# A building drawn by `ib2c world generate --seed 2`.
ib2c: 1
world: "building_2"
doc: "4 rooms on a grid, doorways between them, furniture (`ib2c world generate --seed 2`); no goals."
walls:
  - {from: [0.0, 0.0], to: [6.566, 0.0]}
  - {from: [6.566, 0.0], to: [6.566, 6.258]}
  - {from: [6.566, 6.258], to: [0.0, 6.258]}
  - {from: [0.0, 6.258], to: [0.0, 0.0]}
  - {from: [3.103, 0.0], to: [3.103, 1.346]}
  - {from: [3.103, 2.201], to: [3.103, 3.194]}
  - {from: [0.0, 3.194], to: [1.389, 3.194]}
  - {from: [2.312, 3.194], to: [3.103, 3.194]}
  - {from: [3.103, 3.194], to: [3.103, 3.604]}
  - {from: [3.103, 4.691], to: [3.103, 6.258]}
  - {from: [3.103, 3.194], to: [3.541, 3.194]}
  - {from: [4.49, 3.194], to: [6.566, 3.194]}
doors:
  - {from: [3.103, 1.346], to: [3.103, 2.201], open: true}
  - {from: [1.389, 3.194], to: [2.312, 3.194], open: true}
  - {from: [3.103, 3.604], to: [3.103, 4.691], open: true}
  - {from: [3.541, 3.194], to: [4.49, 3.194], open: true}
boxes:
  - {center: [5.241, 4.759], size: [0.515, 0.515], angle: -0.631}
cylinders:
  - {center: [0.922, 0.784], radius: 0.018}
  - {center: [0.922, 1.361], radius: 0.018}
  - {center: [1.925, 0.784], radius: 0.018}
  - {center: [1.925, 1.361], radius: 0.018}
  - {center: [1.752, 4.318], radius: 0.211}
  - {center: [4.073, 0.869], radius: 0.019}
  - {center: [4.073, 1.568], radius: 0.019}
  - {center: [5.37, 0.869], radius: 0.019}
  - {center: [5.37, 1.568], radius: 0.019}
start: [5.144, 2.187, -2.833]
