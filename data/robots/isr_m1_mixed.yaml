# The ISR-M1 of isr_m1.yaml with a rotating 3D lidar (a VLP-16) on the roof as well as the tilted LMS-111: the
# mixed-sensor robot of data/scenes/mixed_street_3d.yaml. Same platform, same name, same figures, so the
# boundaries of isr-m1 / lms111 apply to it unchanged. The 3D lidar's entry has a mount and no sensor file
# (doc/descriptions.md): `tread classify --cloud-sensor roof_lidar` places its clouds by this mount.
name: isr-m1
wheel_radius: 0.15
max_step_up: 0.04
max_step_down: 0.04
max_slope: 0.25
# Stopping (assumed, no datasheet at hand): the simulator's fastest leg (1.2 m/s), 1.5 m/s^2 braking of a
# 4-wheel outdoor base on pavement, one 10 Hz control cycle. s_stop at max_speed = 0.48 + 0.12 = 0.60 m.
max_speed: 1.2
max_decel: 1.5
reaction_time: 0.1
footprint: [[-0.35, -0.275], [0.35, -0.275], [0.35, 0.275], [-0.35, 0.275]]
sensors:
  - name: front_lidar
    sensor: ../sensors/lms111.yaml
    mount: {x: 0.3, y: 0.0, z: 0.8, roll: 0.0, pitch: 0.9599311, yaw: 0.0}
  # Nominal (hand-measured) mount of the VLP-16: the scene's true mount differs by 2 mm in height.
  - name: roof_lidar
    mount: {x: 0.0, y: 0.0, z: 1.0, roll: 0.0, pitch: 0.0, yaw: 0.0}
