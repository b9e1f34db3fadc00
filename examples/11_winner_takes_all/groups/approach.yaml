# expect: clean
# Drive to a target point; the activity is the target's attraction, so that behaviours of this
# kind compete through their activities alone (book §8.3.4, winner takes all).
ib2c: 1
network: approach
dt: 0.05

inputs:
  x:     {unit: m, range: [-3, 3]}
  y:     {unit: m, range: [-3, 3]}
  theta: {unit: rad, range: [-3.1416, 3.1416]}

params:
  target_x: {value: 0, unit: m}
  target_y: {value: 0, unit: m}
  value: 1                             # the target's worth in [0, 1]: its attraction on arrival
  reach: {value: 1, unit: m}           # distance beyond arrival that halves the attraction
  arrive: {value: 0.1, unit: m}        # within this distance the target is reached
  stop: {value: 0.05, unit: m}         # the speed ramps down to 0 at this distance
  slow: {value: 0.6, unit: m}          # ... from full speed at this distance
  v_max: {value: 0.4, unit: m/s}
  omega_max: {value: 1.5, unit: rad/s}

behaviours:
  approach:
    stimulation: group
    inputs: {px: x, py: y, heading: theta}
    outputs:
      v: v_max * ramp(hypot(target_x - px, target_y - py), stop, slow)
         * max(cos(wrap_angle(atan2(target_y - py, target_x - px) - heading)), 0)
      omega: clamp(2 * wrap_angle(atan2(target_y - py, target_x - px) - heading),
                   -omega_max, omega_max)
    rating: ramp(hypot(target_x - px, target_y - py), arrive, arrive + reach)
    activity: iota * value * reach
              / (reach + max(hypot(target_x - px, target_y - py) - arrive, 0))

interface:
  characteristic: approach

outputs:
  v:     {from: approach.v, unit: m/s}
  omega: {from: approach.omega, unit: rad/s}
