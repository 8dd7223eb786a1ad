# Box field: twelve 2 cm cardboard boxes spread over a straight path, so that the runtime issue's grid target (0.9
# of the 2 cm boxes detected in time at <= 1 % false-occupied cells) is measured as a rate over many boxes
# (doc/runtime.md, "Many boxes"; scripts/eval-grid). A 2 cm box is an obstacle for the Tetra-DS (its step limit is
# 1 cm). The robot, sensor, floor materials, noise, vibration and odometry are indoor_hall.yaml's; the walls, the
# floor split (PVC to x = 6.6 m, granite beyond), the path and the boxes are this scene's own. The boxes lie 0.9 m
# apart along the path (1.2 m across the seam), at lateral offsets from 0.5 m left to 0.45 m right of it (the
# footprint is 0.45 m wide; the grid evaluation scores objects up to 0.5 m beside it), six on each floor.
name: box_field
robot: ../robots/tetra_ds.yaml
materials:
  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: 0.6, roughness: 0.0003}
  - {name: granite, bias_offset: -0.003, bias_incidence: 0.004, intensity: 0.45, roughness: 0.0008}
  - {name: cardboard, bias_offset: 0.002, intensity: 0.5, roughness: 0.0005}
  - {name: painted_wall, intensity: 0.7}
floor:
  material: pvc
  regions:
    - {material: granite, x_min: 6.6, x_max: 14.0, y_min: -2.0, y_max: 2.0}
obstacles:
  - {type: wall, x: 6.5, y: 2.05, length: 15.0, width: 0.1, height: 2.0, material: painted_wall}
  - {type: wall, x: 6.5, y: -2.05, length: 15.0, width: 0.1, height: 2.0, material: painted_wall}
  - {type: box, x: 1.5, y: 0.00, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 2.4, y: 0.35, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 3.3, y: -0.30, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 4.2, y: 0.15, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 5.1, y: -0.45, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 6.0, y: 0.25, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 7.2, y: -0.10, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 8.1, y: 0.50, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 9.0, y: -0.20, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 9.9, y: 0.40, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 10.8, y: -0.35, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 11.7, y: 0.05, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
path:
  yaw_rate: 0.8
  waypoints:
    - {x: 0.0, y: 0.0, wait: 1.0}
    - {x: 12.8, y: 0.0, speed: 0.4}
vibration: {pitch_sigma: 0.002, roll_sigma: 0.0015, frequency: 9.0, imu_noise: 0.0005}
odometry: {scale_error: 0.01, yaw_drift: 0.004, noise: 0.002}
sensor:
  preset: urg04lx
  noise_sigma: 0.010  # datasheet figure, frozen
  serial: 4101
  mount: {x: 0.2, y: 0.0, z: 0.602, roll: 0.0052360, pitch: 1.2287118, yaw: 0.0}
