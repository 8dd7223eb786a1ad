# Tetra-DS-like indoor service robot (SVDD paper, indoor test): cannot climb anything above 1 cm.
name: tetra-ds
wheel_radius: 0.075
max_step_up: 0.01
max_step_down: 0.01
max_slope: 0.10
footprint: [[-0.25, -0.225], [0.25, -0.225], [0.25, 0.225], [-0.25, 0.225]]
sensors:
  - name: front_lidar
    sensor: ../sensors/urg04lx.yaml
    mount: {x: 0.2, y: 0.0, z: 0.6, roll: 0.0, pitch: 1.2217305, yaw: 0.0}
