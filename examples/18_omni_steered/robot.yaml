# An omnidirectional base with three steered, driven standard wheels on a circle (CROMSCI,
# book §2.2.2) bound to omni_steered: the six wheel commands (three rolling directions, three
# spin rates) are the network's outputs.
ib2c: 1
robot: omni_steered_inspector
doc: 0.60 m round base, three steered wheels at 0.22 m from the centre, compass, wheel encoders, steering angle sensors.
drive: {kind: omni_steered, wheel_distance: 0.22, wheel_radius: 0.06}
body: {shape: circle, radius: 0.30, mass: 12.0, height: 0.2}
limits: {max_speed: 0.6, max_omega: 1.5, max_wheel_rate: 10.0, max_force: 120.0,
         max_torque: 12.0}
sensors:
  compass: {type: compass, field_noise: 2.0e-7}
  wheels:  {type: encoders, ticks_per_revolution: 2048}
  steering: {type: steering, resolution: 0.001}
