# A car-like robot (book §2.3.3): rear axle fixed, front axle Ackermann-steered, origin at the
# rear-axle midpoint, bound to ackermann_parking. The network's outputs `steer` and `speed`
# are named like the drive's commands, so they drive it directly.
ib2c: 1
robot: ackermann_car
doc: 0.45 m × 0.25 m car, wheelbase 0.30 m, steering stop ±0.6 rad (turning radius 0.44 m), encoder, steering angle sensor.
drive: {kind: ackermann, wheelbase: 0.30, track_width: 0.20, wheel_radius: 0.05}
body: {shape: box, length: 0.45, width: 0.25, center: [0.15, 0.0], mass: 3.0, height: 0.12}
limits: {max_speed: 0.5, max_omega: 1.5, max_wheel_rate: 10.0, max_steer: 0.6, max_force: 40.0,
         max_torque: 4.0}
sensors:
  wheels: {type: encoders, ticks_per_revolution: 2048}
  steering: {type: steering, resolution: 0.001}
