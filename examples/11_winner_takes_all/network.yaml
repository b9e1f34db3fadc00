# expect: clean
# Winner takes all (book §8.3.4): three behaviours each want to drive to their own target, and
# nothing but their activities decides between them: a maximum fusion forwards the command of
# the most active. The activity of each is its target's attraction, value·reach/(reach + d)
# with d the distance beyond arrival, so a near target of little worth can lose to a farther
# one of more.
ib2c: 1
network: winner_takes_all
doc: Drives to the most attractive of three targets.
dt: 0.05

inputs:
  x:     {unit: m, range: [-3, 3]}
  y:     {unit: m, range: [-3, 3]}
  theta: {unit: rad, range: [-3.1416, 3.1416]}

behaviours:
  to_south_east:
    group: groups/approach.yaml
    stimulation: 1
    inputs: {x: x, y: y, theta: theta}
    params: {target_x: 1.0, target_y: -1.0, value: 0.5}

  to_south_west:
    group: groups/approach.yaml
    stimulation: 1
    inputs: {x: x, y: y, theta: theta}
    params: {target_x: -2.0, target_y: -2.0, value: 1.0}

  to_north_west:
    group: groups/approach.yaml
    stimulation: 1
    inputs: {x: x, y: y, theta: theta}
    params: {target_x: -1.5, target_y: 2.0, value: 0.8}

  arbiter:
    fusion: maximum
    channels: [to_south_east, to_south_west, to_north_west]
    fuse: [v, omega]
    stimulation: 1

outputs:
  v:     {from: arbiter.v, unit: m/s}
  omega: {from: arbiter.omega, unit: rad/s}
