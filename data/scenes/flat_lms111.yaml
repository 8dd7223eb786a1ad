# Flat-floor calibration scene for the lms111: the robot stands still on one PVC floor for 30 s.
# The true mount differs from the nominal one in ../sensors/lms111.yaml by a few mm and tenths of a degree, as a
# hand-measured mount does; the calibration must recover it and the per-beam bias up to what a flat floor
# cannot tell apart (h / sin(tilt) against a common range offset, doc/calibration.md).
name: flat_lms111
duration: 30
robot: ../robots/isr_m1.yaml
materials:
  - {name: pvc, bias_offset: 0.004, bias_incidence: 0.006, intensity: 0.6, roughness: 0.0}
floor: {material: pvc}
path:
  waypoints:
    - {x: 0, y: 0, wait: 30}
    - {x: 0, y: 0}
sensor:
  preset: lms111
  noise_sigma: 0.012  # datasheet figure, frozen
  serial: 1111
  mount: {x: 0.3, y: 0.0, z: 0.8030, roll: -0.0052360, pitch: 0.9704031, yaw: 0.0}
