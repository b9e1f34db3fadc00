# The robot of firmware.ino: a small differential drive with two wheel encoders, a bumper and
# one ultrasonic sensor looking ahead, connected to the host over USB serial.
ib2c: 1
robot: diff_serial
doc: 24 cm round base, two geared motors with quadrature encoders, front bumper, HC-SR04 sonar.
drive: {kind: differential, track_width: 0.20, wheel_radius: 0.035}
body: {shape: circle, radius: 0.12, mass: 1.5, height: 0.10}
limits: {max_speed: 0.4, max_omega: 3.0, max_wheel_rate: 12.0}
sensors:
  sonar:  {type: sonar, pose: [0.10, 0.0, 0.0], min_range: 0.02, max_range: 4.0}
  bumper: {type: bumper}
  wheels: {type: encoders, ticks_per_revolution: 360}
