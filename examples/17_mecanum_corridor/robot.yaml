# A Mecanum platform (PRIAMOS-like, book §2.2.3) bound to mecanum_corridor: the four wheel
# commands are the network's outputs, its heading comes from the compass and its clearances
# from a 360° laser (one beam a degree) on the centre of the body; `travel` is the clearance
# within ±5.7° of the direction of travel (+y).
ib2c: 1
robot: mecanum_corridor
doc: 0.50 m × 0.40 m Mecanum base (X rollers), 360° laser, compass, four wheel encoders.
drive: {kind: mecanum, half_length: 0.20, half_width: 0.17, wheel_radius: 0.05}
body: {shape: box, length: 0.50, width: 0.40, mass: 8.0, height: 0.15}
limits: {max_speed: 0.5, max_omega: 1.5, max_wheel_rate: 12.0, max_force: 80.0, max_torque: 8.0}
sensors:
  laser:   {type: laser, pose: [0.0, 0.0, 0.0], beams: 360, field_of_view: 6.2657,
            max_range: 8.0, sigma: 0.005, resolution: 0.01, rate: 10}
  compass: {type: compass, field_noise: 2.0e-7}
  wheels:  {type: encoders, ticks_per_revolution: 2048}
readings:                 # the built-in `left` (70°…110°) sees the corridor's walls, not its end
  travel: {sector: [1.4708, 1.6708]}
bind:
  inputs: {go: "1"}
