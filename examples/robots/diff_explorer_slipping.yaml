# The explorer base of diff_explorer.yaml with poor odometry: its encoders lose 5 % of their ticks
# (missed_tick_probability 0.05 against 0.001), so the wheel odometry reads every distance about
# 5 % short, a worn or badly calibrated drive. For measuring localization that must not rely on
# the odometry (examples/19_explorer README, "Localization").
ib2c: 1
robot: diff_explorer_slipping
doc: The explorer base with encoders that lose 5 % of their ticks (poor odometry).
drive: {kind: differential, track_width: 0.30, wheel_radius: 0.05}
body: {shape: circle, radius: 0.18, mass: 4.0, height: 0.15}
limits: {max_speed: 0.5, max_omega: 2.0, max_wheel_rate: 12.0, max_force: 60.0, max_torque: 6.0}
sensors:
  laser:   {type: laser, pose: [0.08, 0.0, 0.0], beams: 181, field_of_view: 3.1416,
            max_range: 6.0, sigma: 0.005, resolution: 0.01, rate: 10}
  sonar:   {type: sonar_ring, count: 12, radius: 0.18, rays: 5, sigma: 0.01,
            specular_angle: 0.5, rate: 10}
  bumper:  {type: bumper, release_cycles: 10}
  wheels:  {type: encoders, ticks_per_revolution: 2048, missed_tick_probability: 0.05}
  gyro:    {type: gyro, bias: 0.002, bias_drift: 0.0005, noise: 0.002}
  compass: {type: compass, field_noise: 2.0e-7}
bind:                          # network inputs named unlike the raw readings they read
  inputs: {field_x: compass.field_x, field_y: compass.field_y}
