# A street along x with a parking bay on its right: 0.60 m wide between its side walls, 1.20 m
# deep from its mouth (y = -0.6) to its end wall, between two parked cars. The goal is where
# the parked car's rear-axle midpoint belongs: on the bay's centre line, its front 0.15 m
# from the end wall for a car reaching 0.375 m ahead of its rear axle.
ib2c: 1
world: parking_bay
walls:
  - {from: [-0.6, 0.75], to: [5.0, 0.75]}       # far kerb
  - {from: [-0.6, -0.6], to: [-0.6, 0.75]}      # street closed behind the start
  - {from: [5.0, -0.6], to: [5.0, 0.75]}        # and ahead
  - {from: [-0.6, -0.6], to: [2.35, -0.6]}      # near kerb, west of the bays
  - {from: [4.25, -0.6], to: [5.0, -0.6]}       # near kerb, east of the bays
  - {from: [2.95, -0.6], to: [2.95, -1.85]}     # the bay's west side wall
  - {from: [3.65, -0.6], to: [3.65, -1.85]}     # the bay's east side wall
  - {from: [2.35, -1.85], to: [4.25, -1.85]}    # end wall of the bays
  - {from: [2.35, -0.6], to: [2.35, -1.85]}     # the neighbouring bays' outer walls
  - {from: [4.25, -0.6], to: [4.25, -1.85]}
boxes:
  - {center: [2.65, -1.35], size: [0.25, 0.45]}  # parked car, west neighbour
  - {center: [3.95, -1.35], size: [0.25, 0.45]}  # parked car, east neighbour
start: [0.0, 0.12, 0.1]
goals: [[3.3, -1.275]]
goal_tolerance: 0.05
