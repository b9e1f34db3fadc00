# expect: clean
# The forward/backward degree of freedom of the book's figs. 8.15 and 8.17 (design guidelines
# of §8.3.5): the speed is split into a forward path (v ≥ 0) and a backward path (v ≤ 0), and
# one fusion joins them. On the forward path the slow-down behaviour would halt the robot
# before an obstacle; the forward tactile creep behaviour, active in the obstacle's proximity,
# inhibits it (and cruising) and stimulates "limit creep velocity", which keeps the robot
# creeping on until it touches. On the backward path a contact of the bumper makes the robot
# back off for a while and inhibits the forward path; then it creeps on again.
ib2c: 1
network: tactile_creep
doc: Cruises, slows down near an obstacle, creeps on until it touches, backs off, creeps on.
dt: 0.05

inputs:
  front: {unit: m, range: [0, 5]}
  bump:  {unit: "1", range: [0, 1]}

params:
  v_cruise: {value: 0.4, unit: m/s}
  v_creep: {value: 0.05, unit: m/s}   # the speed at which the robot may touch
  d_slow: {value: 1.2, unit: m}       # slowing down starts at this clearance
  d_stop: {value: 0.3, unit: m}       # ... and would halt the robot at this one
  d_creep: {value: 0.6, unit: m}      # the tactile creep takes over from this clearance

behaviours:
  fw_cruise:                 # the command from above: forward at cruise speed
    stimulation: 1
    inhibition: [fw_slow_down, fw_tactile_creep]
    outputs: {v: v_cruise}
    rating: 0
    activity: iota

  fw_slow_down:              # safety: slower the nearer an obstacle ahead, 0 at d_stop
    stimulation: 1
    inhibition: [fw_tactile_creep]
    inputs: {d: front}
    outputs: {v: "v_cruise * ramp(d, d_stop, d_slow)"}
    rating: ramp(d, d_slow, d_stop)
    activity: iota * rating

  fw_tactile_creep:          # an obstacle close ahead: do not halt, creep on to touch it
    stimulation: 1
    inputs: {d: front}
    rating: ramp(d, d_creep, d_stop)
    activity: iota * rating

  fw_limit_creep_vel:        # the creep speed, recruited by the tactile creep
    stimulation: fw_tactile_creep
    outputs: {v: v_creep}
    rating: 0
    activity: iota

  fw_fusion:
    fusion: weighted_average
    channels: [fw_cruise, fw_slow_down, fw_limit_creep_vel]
    fuse: [v]
    stimulation: 1
    inhibition: [bw_back_off]

  bw_back_off:               # a contact: back off for back_time after the bumper lets go
    stimulation: 1
    inputs: {b: bump}
    params:
      v_back: {value: 0.15, unit: m/s}
      back_time: {value: 1.0, unit: s}
    state:
      remaining:             # back-off time left [s], at most back_time
        init: 0
        range: [0, 1]
        next: select(b > 0.5, back_time, max(remaining - dt, 0))
    outputs: {v: -v_back}
    rating: select(b > 0.5 or remaining > 0, 1, 0)
    activity: iota * rating

  v_fusion:                  # the degree of freedom: backward before forward
    fusion: maximum
    channels: [bw_back_off, fw_fusion]
    fuse: [v]
    stimulation: 1

outputs:
  v: {from: v_fusion.v, unit: m/s}
