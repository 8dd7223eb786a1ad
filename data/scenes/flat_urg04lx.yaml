# Flat-floor calibration scene for the urg04lx: the robot stands still on one PVC floor for 30 s.
# The true mount differs from the nominal one in ../sensors/urg04lx.yaml by a few mm and tenths of a degree, as a
# hand-measured mount does; the calibration must recover it and the per-beam bias up to what a flat floor
# cannot tell apart (h / sin(tilt) against a common range offset, doc/calibration.md).
name: flat_urg04lx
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
  preset: urg04lx
  noise_sigma: 0.010  # datasheet figure, frozen
  serial: 4101
  mount: {x: 0.2, y: 0.0, z: 0.6020, roll: 0.0052360, pitch: 1.2287118, yaw: 0.0}
