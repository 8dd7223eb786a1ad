# The scene fuzz_make_seeds simulates into the seed bags of scripts/test --fuzz (doc/fuzzing.md): a short
# drive past a box, a curb and a hole, so the seeds hold a few scans with obstacles, odometry, IMU and TF.
name: fuzz_seed
duration: 0.6
robot: ../../data/robots/tetra_ds.yaml
materials:
  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: 0.6, roughness: 0.0003}
  - {name: cardboard, bias_offset: 0.002, intensity: 0.5, roughness: 0.0005}
floor: {material: pvc}
obstacles:
  - {type: box, x: 0.9, y: -0.2, length: 0.1, width: 0.1, height: 0.02, material: cardboard}
  - {type: curb_up, x: 1.3, y: 0.0, length: 0.2, width: 3.0, height: 0.015, material: pvc}
  - {type: hole, x: 0.8, y: 0.3, length: 0.2, width: 0.2, depth: 0.05, material: pvc}
path:
  waypoints:
    - {x: 0.0, y: 0.0}
    - {x: 1.0, y: 0.0, speed: 0.5}
sensor:
  preset: xv11
  noise_sigma: 0.015
  serial: 1107
  mount: {x: 0.2, y: 0.0, z: 0.2980, roll: 0.0069813, pitch: 0.5148721, yaw: 0.0}
