# ISR-M1-like outdoor robot (SVDD paper, campus test): climbs and drops 4 cm.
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
