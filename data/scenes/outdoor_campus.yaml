# Outdoor campus (SVDD paper, outdoor test): granite, wood, cement brick, asphalt and vegetation; curbs, drains,
# flower-bed stones, a bench and a wheelchair ramp. ISR-M1 with an LMS-111 tilted 55 deg.
name: outdoor_campus
robot: ../robots/isr_m1.yaml
materials:
  - {name: asphalt, bias_offset: 0.0, bias_incidence: 0.004, intensity: 0.15, roughness: 0.002, dropout: 0.005}
  - {name: granite, bias_offset: -0.003, bias_incidence: 0.004, intensity: 0.45, roughness: 0.0008}
  - {name: wood, bias_offset: 0.002, bias_incidence: 0.003, intensity: 0.5, roughness: 0.0015}
  - {name: cement_brick, bias_offset: -0.002, bias_incidence: 0.005, intensity: 0.4, roughness: 0.002}
  - {name: vegetation, intensity: 0.3, roughness: 0.003, dropout: 0.02, vegetation_height: 0.05, vegetation_cell: 0.03}
  - {name: concrete, bias_offset: 0.001, bias_incidence: 0.004, intensity: 0.5, roughness: 0.001}
  - {name: cast_iron, intensity: 0.1, dropout: 0.1, specular: 0.2}
floor:
  material: asphalt
  slope_x: 0.01
  regions:
    - {material: granite, x_min: 4.0, x_max: 9.0, y_min: -1.5, y_max: 1.5}
    - {material: wood, x_min: 9.0, x_max: 12.0, y_min: -1.5, y_max: 1.5}
    - {material: cement_brick, x_min: 12.0, x_max: 18.0, y_min: -1.5, y_max: 1.5}
    - {material: vegetation, x_min: 0.0, x_max: 18.0, y_min: 1.5, y_max: 4.0}
obstacles:
  - {type: curb_up, x: 9.0, y: -2.5, length: 18.0, width: 2.0, height: 0.12, material: concrete}
  - {type: curb_up, x: 3.0, y: 0.0, yaw: 0.0, length: 0.3, width: 3.0, height: 0.03, material: concrete}
  - {type: drain, x: 6.0, y: 0.45, length: 0.4, width: 0.3, depth: 0.06, material: cast_iron}
  - {type: drain, x: 14.0, y: -0.5, length: 0.4, width: 0.3, depth: 0.06, material: cast_iron}
  - {type: box, x: 7.5, y: 1.3, length: 0.3, width: 0.2, height: 0.15, material: granite}
  - {type: box, x: 8.0, y: 1.3, length: 0.3, width: 0.2, height: 0.15, material: granite}
  - {type: box, x: 8.5, y: 1.3, length: 0.3, width: 0.2, height: 0.15, material: granite}
  - {type: box, x: 10.5, y: -1.1, length: 1.5, width: 0.5, height: 0.45, material: wood}
  - {type: ramp, x: 15.5, y: 0.0, length: 1.2, width: 1.0, height: 0.08, material: concrete}
  - {type: box, x: 16.6, y: 0.0, length: 1.0, width: 1.0, height: 0.08, material: concrete}
  - {type: curb_down, x: 19.0, y: 0.0, length: 2.0, width: 3.0, depth: 0.10, material: asphalt}
  - {type: pole, x: 13.0, y: 0.9, radius: 0.05, height: 1.5, material: concrete}
path:
  yaw_rate: 1.0
  waypoints:
    - {x: 0.0, y: 0.0, wait: 1.0}
    - {x: 14.5, y: 0.0, speed: 1.0}
    - {x: 17.2, y: 0.0, speed: 0.6, wait: 0.5}
    - {x: 17.2, y: 2.5, speed: 0.8}
    - {x: 2.0, y: 2.5, speed: 1.2}
vibration: {pitch_sigma: 0.004, roll_sigma: 0.003, frequency: 7.0, imu_noise: 0.0008}
odometry: {scale_error: 0.02, yaw_drift: 0.006, noise: 0.003}
sensor:
  preset: lms111
  noise_sigma: 0.012  # datasheet figure, frozen
  serial: 1111
  mount: {x: 0.3, y: 0.0, z: 0.803, roll: -0.0052360, pitch: 0.9704031, yaw: 0.0}
