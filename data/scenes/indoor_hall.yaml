# Indoor hall (SVDD paper, indoor test): PVC and granite floors, 1 cm boxes, a 0.5 cm stainless braille strip
# in front of stairs going down. Tetra-DS with a URG-04LX tilted 70 deg.
name: indoor_hall
robot: ../robots/tetra_ds.yaml
materials:
  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: 0.6, roughness: 0.0003}
  - {name: granite, bias_offset: -0.003, bias_incidence: 0.004, intensity: 0.45, roughness: 0.0008}
  - {name: stainless, bias_offset: 0.012, bias_incidence: 0.01, intensity: 0.9, specular: 0.3}
  - {name: cardboard, bias_offset: 0.002, intensity: 0.5, roughness: 0.0005}
  - {name: painted_wall, intensity: 0.7}
floor:
  material: pvc
  regions:
    - {material: granite, x_min: 4.0, x_max: 9.5, y_min: -2.0, y_max: 2.0}
obstacles:
  - {type: wall, x: 4.5, y: 2.05, length: 11.0, width: 0.1, height: 2.0, material: painted_wall}
  - {type: wall, x: 4.5, y: -2.05, length: 11.0, width: 0.1, height: 2.0, material: painted_wall}
  - {type: box, x: 1.5, y: 0.32, length: 0.10, width: 0.10, height: 0.01, material: cardboard}
  - {type: box, x: 2.5, y: -0.32, length: 0.10, width: 0.10, height: 0.01, material: cardboard}
  - {type: box, x: 3.5, y: 0.35, length: 0.10, width: 0.10, height: 0.02, material: cardboard}
  - {type: box, x: 5.0, y: -0.30, length: 0.10, width: 0.10, height: 0.01, material: cardboard}
  - {type: box, x: 6.0, y: 0.32, length: 0.15, width: 0.10, height: 0.04, material: cardboard}
  - {type: box, x: 4.2, y: 1.30, length: 0.30, width: 0.20, height: 0.10, material: cardboard}
  - {type: strip, x: 7.2, y: 0.0, length: 0.30, width: 0.6, height: 0.005, bar_width: 0.02, bar_pitch: 0.05, material: stainless}
  - {type: stairs_down, x: 8.4, y: 0.0, length: 1.2, width: 4.0, steps: 4, depth: 0.17, material: granite}
path:
  yaw_rate: 0.8
  waypoints:
    - {x: 0.0, y: 0.0, wait: 1.0}
    - {x: 7.4, y: 0.0, speed: 0.4, wait: 1.0}
    - {x: 7.4, y: 1.0, speed: 0.3}
    - {x: 1.0, y: 1.0, speed: 0.5}
vibration: {pitch_sigma: 0.002, roll_sigma: 0.0015, frequency: 9.0, imu_noise: 0.0005}
odometry: {scale_error: 0.01, yaw_drift: 0.004, noise: 0.002}
sensor:
  preset: urg04lx
  noise_sigma: 0.010  # datasheet figure, frozen
  serial: 4101
  mount: {x: 0.2, y: 0.0, z: 0.602, roll: 0.0052360, pitch: 1.2287118, yaw: 0.0}
