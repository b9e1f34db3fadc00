# expect: clean
# State-based arbitration (book §8.3.4): a state-evaluation behaviour stimulates the action
# behaviour fit for the current state, and a maximum fusion forwards the active one's command.
# Here the state is the leg of an errand: out to the goal, then back to the start. The
# evaluation reads the outbound behaviour's target rating as feedback (book: "the activity and
# the target rating of the respective behaviours can be used").
ib2c: 1
network: state_arbitration
doc: Drives out to the goal, and once there back to where it started.
dt: 0.05

inputs:
  goal_x:        {unit: m, range: [-3, 3]}
  goal_y:        {unit: m, range: [-3, 3]}
  x:             {unit: m, range: [-3, 3]}
  y:             {unit: m, range: [-3, 3]}
  theta:         {unit: rad, range: [-3.1416, 3.1416]}
  start_x:       {unit: m, range: [-3, 3]}
  start_y:       {unit: m, range: [-3, 3]}

params:
  arrive: {value: 0.15, unit: m}     # a leg is done within this distance of its end
  stop: {value: 0.05, unit: m}       # the speed ramps down to 0 at this distance
  slow: {value: 0.6, unit: m}        # ... from full speed at this distance
  v_max: {value: 0.4, unit: m/s}
  omega_max: {value: 1.5, unit: rad/s}

behaviours:
  evaluate:                  # the state evaluation: which leg is being driven
    stimulation: 1
    inputs:
      # last cycle's rating: `outbound` is stimulated by this behaviour
      outbound_rating: {from: outbound.target_rating, delay: 1, init: 1}
    state:
      returning:             # 1 from the cycle after the outbound leg is done, for good
        init: 0
        range: [0, 1]
        next: "select(returning > 0.5 or outbound_rating <= 0, 1, 0)"
    derived:
      outbound: iota * (1 - returning)
      inbound: iota * returning
    rating: select(returning > 0.5, 0, outbound_rating)
    activity: iota

  outbound:                  # drive to the world's goal
    stimulation: evaluate.derived.outbound
    inputs: {px: x, py: y, heading: theta, gx: goal_x, gy: goal_y}
    outputs:
      v: v_max * ramp(hypot(gx - px, gy - py), stop, slow)
         * max(cos(wrap_angle(atan2(gy - py, gx - px) - heading)), 0)
      omega: clamp(2 * wrap_angle(atan2(gy - py, gx - px) - heading), -omega_max, omega_max)
    rating: ramp(hypot(gx - px, gy - py), arrive, slow)
    activity: iota

  inbound:                   # drive back to the start
    stimulation: evaluate.derived.inbound
    inputs: {px: x, py: y, heading: theta, hx: start_x, hy: start_y}
    outputs:
      v: v_max * ramp(hypot(hx - px, hy - py), stop, slow)
         * max(cos(wrap_angle(atan2(hy - py, hx - px) - heading)), 0)
      omega: clamp(2 * wrap_angle(atan2(hy - py, hx - px) - heading), -omega_max, omega_max)
    rating: ramp(hypot(hx - px, hy - py), arrive, slow)
    activity: iota

  arbiter:
    fusion: maximum
    channels: [outbound, inbound]
    fuse: [v, omega]
    stimulation: 1

outputs:
  v:     {from: arbiter.v, unit: m/s}
  omega: {from: arbiter.omega, unit: rad/s}
