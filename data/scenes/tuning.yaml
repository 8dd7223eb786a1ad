# Tuning scene: never scored. The baseline's k is chosen here (boxes of 1, 2 and 4 cm, a curb, a ramp, grass).
name: tuning
robot: ../robots/tetra_ds.yaml
materials:
  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: 0.6, roughness: 0.0003}
  - {name: grass, intensity: 0.3, roughness: 0.003, dropout: 0.02, vegetation_height: 0.04, vegetation_cell: 0.025}
  - {name: cardboard, bias_offset: 0.002, intensity: 0.5, roughness: 0.0005}
floor:
  material: pvc
  regions:
    - {material: grass, x_min: 5.0, x_max: 7.0, y_min: -2.0, y_max: 2.0}
obstacles:
  - {type: box, x: 1.2, y: -0.3, length: 0.1, width: 0.1, height: 0.01, material: cardboard}
  - {type: box, x: 2.0, y: 0.3, length: 0.1, width: 0.1, height: 0.02, material: cardboard}
  - {type: box, x: 2.8, y: -0.3, length: 0.1, width: 0.1, height: 0.04, material: cardboard}
  - {type: curb_up, x: 4.0, y: 0.0, length: 0.2, width: 3.0, height: 0.015, material: pvc}
  - {type: ramp, x: 3.4, y: 0.0, length: 0.6, width: 3.0, height: 0.015, material: pvc}
path:
  waypoints:
    - {x: 0.0, y: 0.0, wait: 1.0}
    - {x: 6.5, y: 0.0, speed: 0.5}
sensor:
  preset: urg04lx
  noise_sigma: 0.010  # datasheet figure, frozen
  serial: 4102
  mount: {x: 0.2, y: 0.0, z: 0.601, roll: -0.0034907, pitch: 1.2252211, yaw: 0.0}
