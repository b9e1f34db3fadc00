# diff_small, bound to supervision: the wheel encoders give the measured motion the deadlock
# detector watches; the network commands the body velocity (v, omega).
ib2c: 1
robot: diff_small_supervision
doc: 36 cm round base, 2D laser in front, 8 sonars, bumper, encoders, gyro, accelerometer, compass.
drive: {kind: differential, track_width: 0.30, wheel_radius: 0.05}
body: {shape: circle, radius: 0.18, mass: 4.0, height: 0.15}
limits: {max_speed: 0.6, max_omega: 2.5, max_wheel_rate: 14.0, max_force: 60.0, max_torque: 6.0}
sensors:
  laser:   {type: laser, pose: [0.08, 0.0, 0.0], beams: 181, field_of_view: 3.1416,
            max_range: 8.0, sigma: 0.005, resolution: 0.01, rate: 10}
  sonar:   {type: sonar_ring, count: 8, radius: 0.18, rays: 5, sigma: 0.01, rate: 10}
  bumper:  {type: bumper, release_cycles: 5}
  wheels:  {type: encoders, ticks_per_revolution: 2048}
  gyro:    {type: gyro, bias: 0.002, bias_drift: 0.0005, noise: 0.002}
  imu:     {type: accelerometer, noise: 0.02}
  compass: {type: compass, field_noise: 2.0e-7}
bind:
  inputs: {left_ticks: wheels.left, right_ticks: wheels.right}
