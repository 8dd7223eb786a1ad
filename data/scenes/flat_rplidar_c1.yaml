# Flat-floor calibration scene for the rplidar_c1: the robot stands still on one PVC floor for 30 s.
# The true mount differs from the nominal one in ../sensors/rplidar_c1.yaml by a few mm and tenths of a degree, as a
# hand-measured mount does; the calibration must recover it and the per-beam bias up to what a flat floor
# cannot tell apart (h / sin(tilt) against a common range offset, doc/calibration.md).
name: flat_rplidar_c1
duration: 30
robot: ../robots/tetra_ds.yaml
materials:
  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: 0.6, roughness: 0.0}
floor: {material: pvc}
path:
  waypoints:
    - {x: 0, y: 0, wait: 30}
    - {x: 0, y: 0}
sensor:
  preset: rplidar_c1
  noise_sigma: 0.015  # datasheet figure, frozen
  serial: 3001
  mount: {x: 0.15, y: 0.0, z: 0.2490, roll: 0.0087266, pitch: 0.3577925, yaw: 0.0}
