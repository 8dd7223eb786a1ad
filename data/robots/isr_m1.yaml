# ISR-M1-like outdoor robot (SVDD paper, campus test): climbs and drops 4 cm.
name: isr-m1
wheel_radius: 0.15
max_step_up: 0.04
max_step_down: 0.04
max_slope: 0.25
footprint: [[-0.35, -0.275], [0.35, -0.275], [0.35, 0.275], [-0.35, 0.275]]
sensors:
  - name: front_lidar
    sensor: ../sensors/lms111.yaml
    mount: {x: 0.3, y: 0.0, z: 0.8, roll: 0.0, pitch: 0.9599311, yaw: 0.0}
