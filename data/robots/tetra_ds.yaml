# Tetra-DS-like indoor service robot (SVDD paper, indoor test): cannot climb anything above 1 cm.
name: tetra-ds
wheel_radius: 0.075
max_step_up: 0.01
max_step_down: 0.01
max_slope: 0.10
# Stopping (assumed, no datasheet at hand): walking pace indoors (the fastest leg of the shipped indoor drives is
# 0.5 m/s), the braking of a small unloaded wheeled base (1 m/s^2, a tenth of g) and one 10 Hz control cycle
# from an occupied cell to the brakes acting. s_stop at max_speed = 0.125 + 0.05 = 0.175 m.
max_speed: 0.5
max_decel: 1.0
reaction_time: 0.1
footprint: [[-0.25, -0.225], [0.25, -0.225], [0.25, 0.225], [-0.25, 0.225]]
sensors:
  - name: front_lidar
    sensor: ../sensors/urg04lx.yaml
    mount: {x: 0.2, y: 0.0, z: 0.6, roll: 0.0, pitch: 1.2217305, yaw: 0.0}
