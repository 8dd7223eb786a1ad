# mixed_street.yaml plus a rotating 3D lidar (a VLP-16) on the roof: the mixed-sensor drive of issue 12, with
# truth for both lidars. Everything but the name, the robot file and `lidar3d` is mixed_street.yaml's, so the
# 2D frames are the same bit for bit (test RotatingLidar.TheMixedStreet3dSceneKeepsTheMixedStreet2dFrames).
name: mixed_street_3d
robot: ../robots/isr_m1_mixed.yaml
materials:
  - {name: asphalt, bias_offset: 0.0, bias_incidence: 0.004, intensity: 0.15, roughness: 0.002, dropout: 0.005}
  - {name: grass, intensity: 0.3, roughness: 0.003, dropout: 0.02, vegetation_height: 0.06, vegetation_cell: 0.025}
  - {name: dirt, bias_offset: 0.001, bias_incidence: 0.006, intensity: 0.3, roughness: 0.005}
  - {name: battery_case, bias_offset: 0.003, intensity: 0.08, dropout: 0.05}
  - {name: concrete, bias_offset: 0.001, bias_incidence: 0.004, intensity: 0.5, roughness: 0.001}
floor:
  material: asphalt
  undulation_amplitude: 0.01
  undulation_wavelength: 3.0
  regions:
    - {material: grass, x_min: 4.0, x_max: 10.0, y_min: -3.0, y_max: 3.0}
    - {material: dirt, x_min: 10.0, x_max: 16.0, y_min: -3.0, y_max: 3.0}
obstacles:
  - {type: box, x: 7.0, y: 0.35, length: 0.24, width: 0.17, height: 0.19, material: battery_case}
  - {type: curb_up, x: 3.95, y: 0.0, length: 0.1, width: 6.0, height: 0.03, material: concrete}
  - {type: hole, x: 12.5, y: -0.4, length: 0.3, width: 0.3, depth: 0.15, material: dirt}
path:
  waypoints:
    - {x: 0.0, y: 0.0, wait: 1.0}
    - {x: 14.0, y: 0.0, speed: 0.8}
vibration: {pitch_sigma: 0.005, roll_sigma: 0.004, frequency: 6.0, imu_noise: 0.0008}
odometry: {scale_error: 0.02, yaw_drift: 0.006, noise: 0.003}
sensor:
  preset: lms111
  noise_sigma: 0.012  # datasheet figure, frozen
  serial: 1112
  mount: {x: 0.3, y: 0.0, z: 0.798, roll: 0.0034907, pitch: 0.9668124, yaw: 0.0}
lidar3d:
  preset: vlp16
  # The TRUE mount; the robot file's nominal one is 2 mm lower.
  mount: {x: 0.0, y: 0.0, z: 1.002, roll: 0.0, pitch: 0.0, yaw: 0.0}
  rate: 10.0
  topic: /points
  frame_id: velodyne
